// Log lines for technicians: one line per event, UTC timestamp, level, message, on stderr.
// Under systemd, when stderr is the journal (JOURNAL_STREAM names it), a line starts with
// its syslog priority instead (<3> error, <4> warn, <6> info, <7> debug) and has no
// timestamp: the journal stamps every line itself and files it by that priority.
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

// How a line starts: a UTC timestamp, or the journal's priority prefix.
enum class LogFormat { timestamped, journal };
// journal when `out` is the stream JOURNAL_STREAM ("DEVICE:INODE") names, as systemd
// sets it for a unit whose stderr goes to the journal; timestamped otherwise.
LogFormat log_format_for(std::FILE* out);

class Logger {
 public:
  explicit Logger(LogLevel level = LogLevel::info, std::FILE* out = stderr, LogFormat format = LogFormat::timestamped)
      : level_(level), out_(out), format_(format) {}
  void set_level(LogLevel level) { level_ = level; }

  void debug(std::string_view message) { write(LogLevel::debug, message); }
  void info(std::string_view message) { write(LogLevel::info, message); }
  void warn(std::string_view message) { write(LogLevel::warn, message); }
  void error(std::string_view message) { write(LogLevel::error, message); }
  void write(LogLevel level, std::string_view message);

 private:
  LogLevel level_;
  std::FILE* out_;
  LogFormat format_;
  std::mutex mutex_;
};

}  // namespace curtain::util
