#pragma once

#include <optional>
#include <string>
#include <vector>

#include "curtain/app/packet_source.hpp"
#include "curtain/util/logger.hpp"
#include "curtain/util/signals.hpp"

namespace curtain::app {

struct ReplayOptions {
  std::string capture_path;
  std::string config_path;
  std::vector<std::string> sets;
  std::string state_out;
  bool realtime = false;            // pace by the recorded times
  bool window = false;              // render it (implies realtime pacing)
  double tail_s = 1.0;              // run this long past the last packet
  std::optional<double> stop_at_s;  // or stop at exactly this sim time
  std::string screenshot;
  // Which recorded datagrams to decode, by port (--ports any|LIST; by default the
  // recording's own ports, else osc.ports).
  ReplayPorts ports;
};

// `curtain replay`: feeds a recording through the same decode entry as the live
// listener and returns the exit code.
int run_replay(const ReplayOptions& options, util::Logger& log, util::SignalWatch* signals);

}  // namespace curtain::app
