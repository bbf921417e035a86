#include "server/app/recording.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>

namespace curtain::app {

namespace {

constexpr std::int64_t kFlushEveryNs = 500'000'000;  // a crash loses at most this
constexpr std::uint32_t kLoopback = 0x7f000001;

// Only regular files are rotated: a device, a FIFO or a socket (/dev/null, a pipe to
// tcpdump) is written in place, never renamed.
bool is_regular_file(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

std::string rotated_name(const std::string& path, int index) {
  if (index == 0) return path;
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash + 1);
  const std::string n = "." + std::to_string(index);
  return has_extension ? path.substr(0, dot) + n + path.substr(dot) : path + n;
}

std::string rotate_files(const std::string& path, int keep) {
  const std::string oldest = rotated_name(path, keep - 1);
  if (is_regular_file(oldest) && std::remove(oldest.c_str()) != 0) {
    return "cannot delete " + oldest + ": " + std::strerror(errno);
  }
  for (int i = keep - 2; i >= 0; --i) {
    const std::string from = rotated_name(path, i), to = rotated_name(path, i + 1);
    if (!is_regular_file(from)) continue;
    if (std::rename(from.c_str(), to.c_str()) != 0) {
      return "cannot move " + from + " to " + to + ": " + std::strerror(errno);
    }
  }
  return "";
}

bool Recording::open(const std::string& path, const RecordLimits& limits, const std::string& listening,
                     std::int64_t start_realtime_ns, std::string& error) {
  path_ = path;
  listening_ = listening;
  limits_ = limits;
  const bool had_file = is_regular_file(path);
  if (const std::string problem = rotate_files(path, limits.keep); !problem.empty()) {
    error = problem + " (an existing recording is never overwritten)";
    return false;
  }
  if (had_file) log_.info("an earlier recording was kept as " + rotated_name(path, 1));
  if (!writer_.open(path, error)) return false;
  file_start_ns_ = start_realtime_ns;
  files_ = 1;
  writer_.write(pcap::make_origin_marker(start_realtime_ns, kLoopback, listening_));
  writer_.flush();
  check_error();
  next_flush_ns_ = start_realtime_ns + kFlushEveryNs;
  return true;
}

bool Recording::start(std::int64_t start_realtime_ns) {
  records_before_ += writer_.records();
  oversize_before_ += writer_.skipped_oversize();
  writer_.close();
  check_error();
  if (const std::string problem = rotate_files(path_, limits_.keep); !problem.empty()) {
    log_.error("recording stopped: " + problem);
    return false;
  }
  std::string error;
  if (!writer_.open(path_, error)) {
    log_.error("recording stopped: " + error);
    return false;
  }
  told_error_ = false;
  ++files_;
  file_start_ns_ = start_realtime_ns;
  writer_.write(pcap::make_origin_marker(start_realtime_ns, kLoopback, listening_));
  log_.info("recording: started a new " + path_ + " (the previous one is now " + rotated_name(path_, 1) + ")");
  return true;
}

void Recording::write(const pcap::UdpDatagram& d) {
  if (!writer_.is_open()) return;
  if (limits_.rotate_bytes > 0 && writer_.bytes() >= limits_.rotate_bytes && !start(d.time_ns)) return;
  writer_.write(d);
}

void Recording::tick(std::int64_t now_realtime_ns) {
  if (!writer_.is_open()) return;
  if (limits_.rotate_ns > 0 && now_realtime_ns - file_start_ns_ >= limits_.rotate_ns && !start(now_realtime_ns)) return;
  if (now_realtime_ns >= next_flush_ns_) {
    writer_.flush();
    check_error();
    next_flush_ns_ = now_realtime_ns + kFlushEveryNs;
  }
}

void Recording::check_error() {
  if (told_error_ || writer_.error().empty()) return;
  told_error_ = true;
  log_.error("recording to " + path_ + " failed: " + writer_.error() + "; what was flushed before stays readable");
}

void Recording::close() {
  if (!writer_.is_open()) return;
  writer_.flush();
  const std::uint64_t oversize = oversize_before_ + writer_.skipped_oversize();
  const std::uint64_t in_all = records();
  writer_.close();
  check_error();
  std::string where = files_ == 1 ? "in " + path_ : "in " + std::to_string(files_) + " files, the newest " + path_;
  if (told_error_) where = "handed to " + path_ + ", which stopped at the error above";
  log_.info("recording closed: " + std::to_string(in_all) + " records " + where +
            (oversize > 0 ? " (" + std::to_string(oversize) + " datagrams over 65507 bytes not written)" : ""));
}

}  // namespace curtain::app
