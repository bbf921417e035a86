#include "curtain/util/signals.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>

namespace curtain::util {

namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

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
    quit_.store(true);
    wake();
    watcher_.join();
  }
  if (signal_fd_ >= 0) close(signal_fd_);
  if (wake_fd_ >= 0) close(wake_fd_);
}

void SignalWatch::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = write(wake_fd_, &one, sizeof one);
}

void SignalWatch::stop_after(double seconds) {
  if (!(seconds > 0.0)) return;
  constexpr double kCenturyS = 100.0 * 365.25 * 86400.0;
  const auto after_ns = static_cast<std::int64_t>(std::min(seconds, kCenturyS) * 1e9);
  deadline_ns_.store(steady_now_ns() + std::max<std::int64_t>(after_ns, 1));
  if (watcher_.joinable()) wake();
}

const char* SignalWatch::reason() const {
  if (!stop_requested()) return "";
  switch (signal()) {
    case SIGINT:
      return "signal 2 (SIGINT)";
    case SIGTERM:
      return "signal 15 (SIGTERM)";
    default:
      return "--duration passed";
  }
}

void SignalWatch::watch() {
  for (;;) {
    // Sleep until a signal, a new deadline, the end, or the deadline itself (rounded up
    // to whole ms, so it is never seen early).
    int timeout_ms = -1;
    if (const std::int64_t deadline = deadline_ns_.load(); deadline > 0 && !stop_requested()) {
      const std::int64_t left = deadline - steady_now_ns();
      if (left <= 0) {
        deadline_passed_.store(true, std::memory_order_relaxed);
        stop_.store(true, std::memory_order_relaxed);
        continue;
      }
      timeout_ms = static_cast<int>(std::min<std::int64_t>((left + 999'999) / 1'000'000, 1'000'000));
    }
    pollfd fds[2] = {{signal_fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    if (poll(fds, 2, timeout_ms) < 0) continue;  // EINTR
    if (fds[1].revents != 0) {
      std::uint64_t count = 0;
      [[maybe_unused]] const ssize_t n = read(wake_fd_, &count, sizeof count);
      if (quit_.load()) return;
    }
    signalfd_siginfo info{};
    if (fds[0].revents != 0 && read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      signal_.store(static_cast<int>(info.ssi_signo), std::memory_order_relaxed);
      stop_.store(true, std::memory_order_relaxed);
    }
  }
}

}  // namespace curtain::util
