#include "curtain/util/line_writer.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <string>

namespace curtain::util {

LineWriter::LineWriter(int fd, std::size_t capacity) : fd_(fd), capacity_(capacity) {
  struct stat st {};
  if (fstat(fd, &st) != 0) return;
  if (S_ISSOCK(st.st_mode)) {
    mode_ = Mode::socket;
  } else if (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)) {
    own_fd_ = open(("/proc/self/fd/" + std::to_string(fd)).c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (own_fd_ >= 0) {
      fd_ = own_fd_;
    } else if (const int flags = fcntl(fd, F_GETFL); flags >= 0 && fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0) {
      old_flags_ = flags;  // no /proc: the shared description, put back at the end
    }
    mode_ = Mode::nonblocking;
  }
}

LineWriter::~LineWriter() {
  if (own_fd_ >= 0) close(own_fd_);
  if (old_flags_ >= 0) fcntl(fd_, F_SETFL, old_flags_);
}

long LineWriter::write_some(const char* data, std::size_t size) {
  for (;;) {
    const ssize_t n =
        mode_ == Mode::socket ? send(fd_, data, size, MSG_DONTWAIT | MSG_NOSIGNAL) : write(fd_, data, size);
    if (n >= 0) return static_cast<long>(n);
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    return -1;
  }
}

std::size_t LineWriter::waiting_lines() const {
  return static_cast<std::size_t>(
      std::count(buffer_.begin() + static_cast<std::ptrdiff_t>(head_), buffer_.end(), '\n'));
}

void LineWriter::pump() {
  while (!gone_ && head_ < buffer_.size()) {
    const long n = write_some(buffer_.data() + head_, buffer_.size() - head_);
    if (n < 0) {
      gone_ = true;  // the reader closed, or a write error: nothing more can go out
      dropped_ += waiting_lines();
      buffer_.clear();
      head_ = 0;
      return;
    }
    if (n == 0) break;
    head_ += static_cast<std::size_t>(n);
  }
  if (head_ == buffer_.size()) {
    buffer_.clear();
    head_ = 0;
  } else if (head_ > capacity_ / 2) {
    buffer_.erase(0, head_);
    head_ = 0;
  }
}

bool LineWriter::line(std::string_view text) {
  ++lines_;
  if (gone_ || buffer_.size() - head_ + text.size() + 1 > capacity_) {
    ++dropped_;
    pump();
    return false;
  }
  buffer_.append(text);
  buffer_.push_back('\n');
  pump();
  return true;
}

bool LineWriter::finish(std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    pump();
    if (gone_ || head_ == buffer_.size()) break;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd_, POLLOUT, 0};
    poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 50)));
  }
  const bool all = !gone_ && head_ == buffer_.size();
  if (!all) {
    dropped_ += waiting_lines();  // a line cut in the middle counts: it did not go out whole
    buffer_.clear();
    head_ = 0;
  }
  return all;
}

}  // namespace curtain::util
