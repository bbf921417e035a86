#include "service_notify.hpp"

#include <systemd/sd-daemon.h>
#include <cstdlib>

namespace curtain::app {

ServiceNotifier::ServiceNotifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && *socket != '\0';
  std::uint64_t usec = 0;
  // 0 unset = the variables stay for threads and children that look later.
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    watchdog_interval_ns_ = static_cast<std::int64_t>(usec) * 1000 / 2;
  }
}

void ServiceNotifier::send(const std::string& state) {
  if (enabled_) sd_notify(0, state.c_str());
}

void ServiceNotifier::ready(const std::string& status) {
  if (ready_sent_) return;
  ready_sent_ = true;
  send("READY=1\nSTATUS=" + status);
}

void ServiceNotifier::status(const std::string& status) { send("STATUS=" + status); }

void ServiceNotifier::extend_start(std::int64_t ns) { send("EXTEND_TIMEOUT_USEC=" + std::to_string(ns / 1000)); }

void ServiceNotifier::stopping() { send("STOPPING=1\nSTATUS=shutting down"); }

void ServiceNotifier::alive() {
  if (watchdog_enabled()) send("WATCHDOG=1");
}

void ServiceNotifier::frame(std::int64_t now_ns, std::int64_t frames, std::int64_t substeps) {
  if (!watchdog_enabled() || now_ns < next_ping_ns_) return;
  // A loop that still draws but whose sim is stuck (or the reverse) is hung too.
  if (frames == frames_at_ping_ || substeps == substeps_at_ping_) return;
  send("WATCHDOG=1");
  frames_at_ping_ = frames;
  substeps_at_ping_ = substeps;
  next_ping_ns_ = now_ns + watchdog_interval_ns_;
}

}  // namespace curtain::app
