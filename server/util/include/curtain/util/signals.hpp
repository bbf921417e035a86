// SIGINT and SIGTERM as a flag. A watcher thread waits on a signalfd, so the request is
// seen at once even while the main thread is inside a long substep: the sim reads the
// flag between relaxation passes (sim::StepContext::abandon). A command's --duration
// raises the same flag from the same thread when its time is up, so a long substep,
// a blocked output or a wait ends on --duration exactly as it does on SIGTERM.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

namespace curtain::util {

class SignalWatch {
 public:
  SignalWatch();
  ~SignalWatch();
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;

  // True once SIGINT or SIGTERM has arrived, or the deadline has passed. Never blocks.
  bool stop_requested() const { return stop_.load(std::memory_order_relaxed); }
  // The same, as the flag the sim polls.
  const std::atomic<bool>& stop_flag() const { return stop_; }
  // The signal number that asked to stop, or 0 (none, or the deadline).
  int signal() const { return signal_.load(std::memory_order_relaxed); }
  // Raises the stop flag `seconds` from now (--duration S). Zero or less: never; more
  // than a century is taken as a century (so no S overflows the clock).
  void stop_after(double seconds);
  // True when the stop came from stop_after's deadline, not a signal.
  bool deadline_passed() const { return deadline_passed_.load(std::memory_order_relaxed); }
  // "signal 15 (SIGTERM)", "--duration passed", or "" when no stop was requested.
  const char* reason() const;

 private:
  void watch();
  void wake();

  int signal_fd_ = -1;
  int wake_fd_ = -1;  // an eventfd: the deadline changed, or the watcher must end
  std::atomic<bool> stop_{false};
  std::atomic<int> signal_{0};
  std::atomic<bool> deadline_passed_{false};
  std::atomic<bool> quit_{false};
  std::atomic<std::int64_t> deadline_ns_{0};  // steady clock; 0: none
  std::thread watcher_;
};

}  // namespace curtain::util
