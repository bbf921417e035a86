// SIGINT and SIGTERM without a global flag: the signals are blocked in every thread (the
// mask is inherited, so construct this before starting any thread) and read from a
// signalfd by the main loop.
#pragma once

namespace curtain::app {

class SignalWatch {
 public:
  SignalWatch();
  ~SignalWatch();
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;

  // True once SIGINT or SIGTERM has arrived. Never blocks.
  bool stop_requested();
  // The signal number that asked to stop, or 0.
  int signal() const { return signal_; }

 private:
  int fd_ = -1;
  int signal_ = 0;
};

}  // namespace curtain::app
