// Log lines for technicians: one line per event, UTC timestamp, level, message, on stderr.
// The app owns one Logger and passes it to whatever logs; there is no global logger.
#pragma once

#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

namespace curtain::app {

enum class LogLevel { debug, info, warn, error };

LogLevel parse_log_level(std::string_view name);

class Logger {
 public:
  explicit Logger(LogLevel level = LogLevel::info, std::FILE* out = stderr) : level_(level), out_(out) {}
  void set_level(LogLevel level) { level_ = level; }

  void debug(std::string_view message) { write(LogLevel::debug, message); }
  void info(std::string_view message) { write(LogLevel::info, message); }
  void warn(std::string_view message) { write(LogLevel::warn, message); }
  void error(std::string_view message) { write(LogLevel::error, message); }
  void write(LogLevel level, std::string_view message);

 private:
  LogLevel level_;
  std::FILE* out_;
  std::mutex mutex_;
};

}  // namespace curtain::app
