// SIGINT and SIGTERM as a flag. A watcher thread waits on a signalfd, so the request is
// seen at once even while the main thread is inside a long substep: the sim reads the
// flag between relaxation passes (sim::StepContext::abandon).
#pragma once

#include <atomic>
#include <thread>

namespace curtain::app {

class SignalWatch {
 public:
  SignalWatch();
  ~SignalWatch();
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;

  // True once SIGINT or SIGTERM has arrived. Never blocks.
  bool stop_requested() const { return stop_.load(std::memory_order_relaxed); }
  // The same, as the flag the sim polls.
  const std::atomic<bool>& stop_flag() const { return stop_; }
  // The signal number that asked to stop, or 0.
  int signal() const { return signal_.load(std::memory_order_relaxed); }

 private:
  void watch();

  int signal_fd_ = -1;
  int wake_fd_ = -1;  // an eventfd that ends the watcher
  std::atomic<bool> stop_{false};
  std::atomic<int> signal_{0};
  std::thread watcher_;
};

}  // namespace curtain::app
