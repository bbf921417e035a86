// Log lines for technicians: one line per event, UTC timestamp, level, message, on stderr.
// The app owns one Logger and passes it to whatever logs; there is no global logger.
// Every message is written as printable ASCII (util::printable: a newline is \n, ESC
// \x1b, UTF-8 \xNN...), so text from outside (an OSC address or id, a TUIO source, a
// capture's marker, a file name) can neither split a line nor reach the terminal as a
// control sequence, whoever forgets to escape it. The newline the Logger adds is the only
// raw control byte it writes; curtain's own messages are ASCII.
#pragma once

#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

namespace curtain::util {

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

}  // namespace curtain::util
