// What `curtain run` tells systemd (sd_notify, libsystemd) when it runs as a Type=notify
// unit: READY=1 once it listens and its first frame is drawn, STATUS= lines, STOPPING=1,
// and WATCHDOG=1 from the main loop while frames and substeps advance, at half of
// WatchdogSec=, so a loop that hangs is killed and restarted. Without NOTIFY_SOCKET (not
// under systemd, or not Type=notify) every call does nothing.
#pragma once

#include <cstdint>
#include <string>

namespace curtain::app {

class ServiceNotifier {
 public:
  ServiceNotifier();

  bool watchdog_enabled() const { return watchdog_interval_ns_ > 0; }
  // READY=1 with a status line, once.
  void ready(const std::string& status);
  void status(const std::string& status);
  // A wait that may outlast TimeoutStartSec= (the display, before the first frame): the
  // start may take `ns` more from now.
  void extend_start(std::int64_t ns);
  void stopping();
  // WATCHDOG=1 now, from a wait that is not frames (the display's, before the first frame).
  void alive();
  // From the main loop, each frame, at steady time `now_ns`, with the frames and substeps
  // run so far: WATCHDOG=1 when both moved since the last ping and a ping is due.
  void frame(std::int64_t now_ns, std::int64_t frames, std::int64_t substeps);

 private:
  void send(const std::string& state);

  bool enabled_ = false;
  bool ready_sent_ = false;
  std::int64_t watchdog_interval_ns_ = 0;  // half of WatchdogSec=; 0 without a watchdog
  std::int64_t next_ping_ns_ = 0;
  std::int64_t frames_at_ping_ = -1;
  std::int64_t substeps_at_ping_ = -1;
};

}  // namespace curtain::app
