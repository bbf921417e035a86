#include "curtain/app/recording.hpp"

#include <sys/stat.h>
#include <sys/statvfs.h>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace curtain::app {

namespace {

constexpr std::int64_t kFlushEveryNs = 500'000'000;  // a crash loses at most this
constexpr std::uint32_t kLoopback = 0x7f000001;
// Free space a paused recording waits for before it starts a new file.
constexpr std::uint64_t kRoomToResumeBytes = 1'000'000;

// Only regular files are rotated: a device, a FIFO or a socket (/dev/null, a pipe to
// tcpdump) is written in place, never renamed.
bool is_regular_file(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool exists(const std::string& path) {
  struct stat st {};
  return lstat(path.c_str(), &st) == 0;
}

std::string with_tag(const std::string& path, const std::string& tag) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash + 1);
  return has_extension ? path.substr(0, dot) + "." + tag + path.substr(dot) : path + "." + tag;
}

std::string move_error(const std::string& from, const std::string& to) {
  return "cannot move " + from + " to " + to + ": " + std::strerror(errno);
}

// Free bytes on the file system that holds `path`.
std::uint64_t free_bytes_beside(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  struct statvfs fs {};
  if (statvfs(dir.c_str(), &fs) != 0) return 0;
  return static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
}

}  // namespace

std::string rotated_name(const std::string& path, int index) {
  return index == 0 ? path : with_tag(path, std::to_string(index));
}

std::string rotating_name(const std::string& path) { return with_tag(path, "rotating"); }

std::string rotate_files(const std::string& path, int keep) {
  if (!is_regular_file(path)) return "";  // nothing to move, or a device written in place
  return shift_into_first(path, keep, path);
}

std::string shift_into_first(const std::string& path, int keep, const std::string& from) {
  int free_index = 1;
  while (free_index < keep - 1 && exists(rotated_name(path, free_index))) ++free_index;
  const std::string last = rotated_name(path, free_index);
  if (exists(last)) {
    if (!is_regular_file(last)) return "cannot delete " + last + ": not a regular file";
    if (std::remove(last.c_str()) != 0) return "cannot delete " + last + ": " + std::strerror(errno);
  }
  for (int i = free_index - 1; i >= 1; --i) {
    const std::string older = rotated_name(path, i), to = rotated_name(path, i + 1);
    if (std::rename(older.c_str(), to.c_str()) != 0) return move_error(older, to);
  }
  const std::string first = rotated_name(path, 1);
  if (std::rename(from.c_str(), first.c_str()) != 0) return move_error(from, first);
  return "";
}

// ---- FileShifter ------------------------------------------------------------------------

FileShifter::~FileShifter() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool FileShifter::idle() const {
  std::lock_guard lock(mutex_);
  return !busy_;
}

void FileShifter::start(const std::string& path, int keep, const std::string& from) {
  {
    std::lock_guard lock(mutex_);
    path_ = path;
    keep_ = keep;
    from_ = from;
    busy_ = true;
  }
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
  changed_.notify_all();
}

void FileShifter::wait() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return !busy_; });
}

std::string FileShifter::take_error() {
  std::lock_guard lock(mutex_);
  return std::exchange(error_, std::string());
}

void FileShifter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return busy_ || quit_; });
    if (!busy_) return;  // quit with nothing to do
    const std::string path = path_, from = from_;
    const int keep = keep_;
    lock.unlock();
    std::string problem = shift_into_first(path, keep, from);
    lock.lock();
    error_ = std::move(problem);
    busy_ = false;
    changed_.notify_all();
  }
}

// ---- Recording --------------------------------------------------------------------------

bool Recording::open(const std::string& path, const RecordLimits& limits, const std::string& listening,
                     std::int64_t start_realtime_ns, std::string& error) {
  path_ = path;
  listening_ = listening;
  limits_ = limits;
  // A file left by a run stopped during a rotation is that run's second newest.
  const std::string staged = rotating_name(path);
  if (is_regular_file(staged)) {
    if (const std::string problem = shift_into_first(path, limits.keep, staged); !problem.empty()) {
      error = problem + " (putting back a file a stopped rotation left)";
      return false;
    }
    log_.info("a recording a stopped rotation left as " + staged + " was put back as " + rotated_name(path, 1));
  }
  const bool had_file = is_regular_file(path);
  if (const std::string problem = rotate_files(path, limits.keep); !problem.empty()) {
    error = problem + " (an existing recording is never overwritten)";
    return false;
  }
  if (had_file) log_.info("an earlier recording was kept as " + rotated_name(path, 1));
  if (!writer_.open(path, error)) return false;
  writer_live_ = true;
  regular_ = is_regular_file(path);
  opened_ = true;
  file_start_ns_ = start_realtime_ns;
  files_ = 1;
  writer_.write(pcap::make_origin_marker(start_realtime_ns, kLoopback, listening_));
  writer_.flush();
  check_failure();
  next_flush_ns_ = start_realtime_ns + kFlushEveryNs;
  return true;
}

bool Recording::rotation_due(std::int64_t now_realtime_ns) const {
  if (!regular_ || rotation_off_) return false;
  const std::int64_t age = now_realtime_ns - file_start_ns_;
  if (age < kMinFileAgeNs) return false;
  if (limits_.rotate_ns > 0 && age >= limits_.rotate_ns) return true;
  return !paused_ && limits_.rotate_bytes > 0 && writer_.bytes() >= limits_.rotate_bytes;
}

void Recording::stop_rotating(const std::string& why) {
  rotation_off_ = true;
  log_.error("recording: " + why + "; no more new files this run, " + path_ + " goes on growing");
}

// The current file (or the failed one a pause left) steps aside in one rename; the
// older files move on the shifter's thread.
bool Recording::rotate(std::int64_t now_realtime_ns) {
  if (!shifter_.idle()) return false;  // the last rotation's files are still moving: later
  if (const std::string problem = shifter_.take_error(); !problem.empty()) {
    stop_rotating(problem);
    return false;
  }
  const std::string staged = rotating_name(path_);
  if (exists(staged)) {
    stop_rotating(staged + " is in the way");
    return false;
  }
  // A failed file that kept nothing but its marker is not worth a place among the kept.
  const bool empty_failure = paused_ && writer_.records() <= 1;
  const bool present = is_regular_file(path_);
  if (present && empty_failure) {
    std::remove(path_.c_str());
  } else if (present && std::rename(path_.c_str(), staged.c_str()) != 0) {
    stop_rotating(move_error(path_, staged));
    return false;
  }
  retire_writer();
  if (!start_file(now_realtime_ns)) return false;
  if (present && !empty_failure) shifter_.start(path_, limits_.keep, staged);
  log_.info("recording: started a new " + path_ + " (the previous one is now " + rotated_name(path_, 1) + ")");
  return true;
}

void Recording::retire_writer() {
  writer_.close();
  if (!std::exchange(writer_live_, false)) return;
  records_before_ += writer_.records();
  oversize_before_ += writer_.skipped_oversize();
  lost_before_ += writer_.not_written();
}

bool Recording::start_file(std::int64_t start_realtime_ns) {
  file_start_ns_ = start_realtime_ns;
  std::string error;
  if (!writer_.open(path_, error)) {
    // Most likely the disk is still full: wait for the next rotation by age.
    if (!told_failure_) log_.error("recording paused: " + error);
    told_failure_ = true;
    paused_ = true;
    return false;
  }
  writer_live_ = true;
  paused_ = false;
  ++files_;
  writer_.write(pcap::make_origin_marker(start_realtime_ns, kLoopback, listening_));
  check_failure();
  return !paused_;
}

void Recording::write(const pcap::UdpDatagram& d) {
  if (!opened_) return;
  if (!paused_ && rotation_due(d.time_ns)) rotate(d.time_ns);
  if (paused_) {
    ++paused_datagrams_;
    return;
  }
  writer_.write(d);
  check_failure();
}

void Recording::tick(std::int64_t now_realtime_ns) {
  if (!opened_) return;
  if (paused_ && rotation_due(now_realtime_ns)) {
    // Only when the disk has room again: a new file that fails at once would cost the
    // oldest recording its place for nothing.
    if (free_bytes_beside(path_) >= kRoomToResumeBytes) {
      rotate(now_realtime_ns);
    } else {
      file_start_ns_ = now_realtime_ns;  // look again one rotate_s later
    }
    return;
  }
  if (paused_) return;
  if (rotation_due(now_realtime_ns) && rotate(now_realtime_ns)) return;
  if (now_realtime_ns >= next_flush_ns_) {
    writer_.flush();
    check_failure();
    next_flush_ns_ = now_realtime_ns + kFlushEveryNs;
  }
}

// A write error makes the writer cut its file at the last whole record and stop: the
// recording pauses, and says so once a run (a full disk fails every file after it).
void Recording::check_failure() {
  if (!writer_.failed() || paused_) return;
  paused_ = true;
  if (told_failure_) return;
  told_failure_ = true;
  log_.error(
      "recording to " + path_ + " failed: " + writer_.error() + "; it keeps its " + std::to_string(writer_.records()) +
      " whole records, and datagrams from here on are counted, not recorded, " +
      (regular_ && limits_.rotate_ns > 0 ? "until a rotation by age finds room again" : "for the rest of the run") +
      " (later failures are not logged; the closing line counts them)");
}

void Recording::close() {
  if (!opened_) return;
  writer_.flush();
  check_failure();
  retire_writer();
  shifter_.wait();
  if (const std::string problem = shifter_.take_error(); !problem.empty()) log_.error("recording: " + problem);
  opened_ = false;
  const std::uint64_t lost = not_recorded();  // the writer's are in lost_before_ now
  std::string where = files_ == 1 ? "in " + path_ : "in " + std::to_string(files_) + " files, the newest " + path_;
  std::string line = "recording closed: " + std::to_string(records_before_) + " records " + where;
  if (oversize_before_ > 0)
    line += " (" + std::to_string(oversize_before_) + " datagrams over 65507 bytes not written)";
  if (lost > 0) line += "; " + std::to_string(lost) + " datagrams not recorded: writing failed (see above)";
  log_.info(line);
}

}  // namespace curtain::app
