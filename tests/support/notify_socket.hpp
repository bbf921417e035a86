// The service manager's end of systemd's notify protocol, for tests of curtain run as a
// Type=notify unit: a bound AF_UNIX datagram socket whose path goes in NOTIFY_SOCKET, and
// the messages curtain sends there (READY=1, STATUS=..., WATCHDOG=1, STOPPING=1).
#pragma once

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "tests/support/process.hpp"

namespace curtain::testing {

class NotifySocket {
 public:
  NotifySocket() : path_(unique_path("notify", "sock")) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path_.c_str(), sizeof(addr.sun_path) - 1);
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~NotifySocket() {
    if (fd_ >= 0) ::close(fd_);
    ::unlink(path_.c_str());
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;
  bool bound() const { return bound_; }
  const std::string& path() const { return path_; }

  // The next message, or "" when none comes within `timeout`.
  std::string receive(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return "";
    char buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof(buffer), 0);
    return n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : "";
  }
  // Every message already waiting, in the order sent.
  std::vector<std::string> take_waiting() {
    std::vector<std::string> out;
    for (std::string m = receive(std::chrono::milliseconds(0)); !m.empty(); m = receive(std::chrono::milliseconds(0))) {
      out.push_back(m);
    }
    return out;
  }
  // Waits until a message containing `text` comes (up to `timeout`); every message read
  // meanwhile is appended to `seen`.
  bool wait_for(const std::string& text, std::chrono::milliseconds timeout, std::vector<std::string>& seen) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      std::string m = receive(left);
      if (m.empty()) continue;
      seen.push_back(m);
      if (m.find(text) != std::string::npos) return true;
    }
    return false;
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
};

// The messages as one line, each in brackets, for a failure message.
inline std::string joined(const std::vector<std::string>& messages) {
  std::string all;
  for (const auto& m : messages) all += "[" + m + "] ";
  return all;
}

}  // namespace curtain::testing
