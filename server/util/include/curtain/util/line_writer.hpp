// Lines to an output that may stop reading (a pipe nobody drains, a paused terminal)
// without ever blocking the caller: a bounded buffer in front of a non-blocking
// descriptor. A line that does not fit is dropped whole and counted, so a stalled reader
// costs lines, never the process (curtain monitor's JSON lines, calibrate's result).
//
// Non-blocking without touching the caller's file description (shared with the shell or
// the other end's siblings): a pipe or a terminal is opened again through /proc/self/fd
// with O_NONBLOCK; a socket is sent to with MSG_DONTWAIT; a regular file is written as it
// is (it never waits for a reader). One thread at a time.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace curtain::util {

class LineWriter {
 public:
  static constexpr std::size_t kDefaultCapacity = 1 << 20;  // bytes waiting at most

  explicit LineWriter(int fd, std::size_t capacity = kDefaultCapacity);
  ~LineWriter();
  LineWriter(const LineWriter&) = delete;
  LineWriter& operator=(const LineWriter&) = delete;

  // Queues `text` and a newline, then writes what the output takes now. False when the
  // line was dropped (no room, or the output is gone).
  bool line(std::string_view text);
  // Writes what the output takes now (call it now and then: a reader that resumes gets
  // the waiting lines even when no new one comes).
  void pump();
  // Writes the rest, waiting for the output until `deadline` at most; what is still
  // waiting then counts as dropped. True when everything went out.
  bool finish(std::chrono::steady_clock::time_point deadline);

  std::uint64_t lines() const { return lines_; }      // handed to line()
  std::uint64_t dropped() const { return dropped_; }  // of those, not written whole

 private:
  enum class Mode { nonblocking, socket, plain };
  // Bytes the output took, 0 when it would block; -1 once it is gone.
  long write_some(const char* data, std::size_t size);
  std::size_t waiting_lines() const;

  int fd_ = -1;
  int own_fd_ = -1;     // the non-blocking reopening, closed at the end
  int old_flags_ = -1;  // fd's flags when O_NONBLOCK had to be set on it (restored)
  Mode mode_ = Mode::plain;
  std::size_t capacity_;
  std::string buffer_;
  std::size_t head_ = 0;  // bytes of buffer_ already written
  bool gone_ = false;
  std::uint64_t lines_ = 0, dropped_ = 0;
};

}  // namespace curtain::util
