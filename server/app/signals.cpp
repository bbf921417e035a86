#include "server/app/signals.hpp"

#include <csignal>
#include <cstdint>
#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <unistd.h>

namespace curtain::app {

SignalWatch::SignalWatch() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  // Blocked before any other thread starts, so every thread inherits the mask and the
  // signals only ever arrive through the signalfd.
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  // A file-size limit (ulimit -f, systemd's LimitFSIZE) reached by the recording must fail
  // that write, which the recorder reports, not kill the server with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  signal_fd_ = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (signal_fd_ >= 0 && wake_fd_ >= 0) watcher_ = std::thread([this] { watch(); });
}

SignalWatch::~SignalWatch() {
  if (watcher_.joinable()) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = write(wake_fd_, &one, sizeof one);
    watcher_.join();
  }
  if (signal_fd_ >= 0) close(signal_fd_);
  if (wake_fd_ >= 0) close(wake_fd_);
}

void SignalWatch::watch() {
  for (;;) {
    pollfd fds[2] = {{signal_fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    if (poll(fds, 2, -1) < 0) continue;  // EINTR
    if (fds[1].revents != 0) return;
    signalfd_siginfo info{};
    if (read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      signal_.store(static_cast<int>(info.ssi_signo), std::memory_order_relaxed);
      stop_.store(true, std::memory_order_relaxed);
    }
  }
}

}  // namespace curtain::app
