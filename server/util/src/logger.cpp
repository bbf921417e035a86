#include "curtain/util/logger.hpp"

#include <chrono>
#include <ctime>

#include "curtain/util/printable.hpp"

namespace curtain::util {

LogLevel parse_log_level(std::string_view name) {
  if (name == "debug") return LogLevel::debug;
  if (name == "warn") return LogLevel::warn;
  if (name == "error") return LogLevel::error;
  return LogLevel::info;
}

void Logger::write(LogLevel level, std::string_view message) {
  if (level < level_) return;
  static constexpr const char* kNames[] = {"debug", "info ", "warn ", "error"};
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
