#include "curtain/util/logger.hpp"

#include <sys/stat.h>
#include <chrono>
#include <cstdlib>
#include <ctime>

#include "curtain/util/printable.hpp"

namespace curtain::util {

LogLevel parse_log_level(std::string_view name) {
  if (name == "debug") return LogLevel::debug;
  if (name == "warn") return LogLevel::warn;
  if (name == "error") return LogLevel::error;
  return LogLevel::info;
}

LogFormat log_format_for(std::FILE* out) {
  const char* stream = std::getenv("JOURNAL_STREAM");
  if (stream == nullptr || out == nullptr) return LogFormat::timestamped;
  unsigned long long device = 0, inode = 0;
  if (std::sscanf(stream, "%llu:%llu", &device, &inode) != 2) return LogFormat::timestamped;
  struct stat st {};
  if (::fstat(fileno(out), &st) != 0) return LogFormat::timestamped;
  // A child whose stderr was redirected inherits the variable but not the journal.
  const bool same =
      static_cast<unsigned long long>(st.st_dev) == device && static_cast<unsigned long long>(st.st_ino) == inode;
  return same ? LogFormat::journal : LogFormat::timestamped;
}

void Logger::write(LogLevel level, std::string_view message) {
  if (level < level_) return;
  static constexpr const char* kNames[] = {"debug", "info ", "warn ", "error"};
  static constexpr int kPriorities[] = {7, 6, 4, 3};  // syslog's debug, info, warning, err
  static constexpr const char* kWords[] = {"debug", "info", "warn", "error"};
  if (format_ == LogFormat::journal) {
    const std::string text = util::printable(message);
    std::lock_guard lock(mutex_);
    std::fprintf(out_, "<%d>%s %s\n", kPriorities[static_cast<int>(level)], kWords[static_cast<int>(level)],
                 text.c_str());
    std::fflush(out_);
    return;
  }
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &utc);
  const std::string text = util::printable(message);
  std::lock_guard lock(mutex_);
  std::fprintf(out_, "%s.%03dZ %s curtain: %s\n", stamp, static_cast<int>(ms), kNames[static_cast<int>(level)],
               text.c_str());
  std::fflush(out_);
}

}  // namespace curtain::util
