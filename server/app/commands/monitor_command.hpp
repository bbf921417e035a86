// `curtain monitor`: what curtain makes of the OSC arriving, one JSON object per line on
// stdout, for a technician at the venue. It listens like `run` (or reads a recording) (osc.bind, osc.ports,
// input.allow and the mappings of the config), decodes through the same entry, and runs
// no simulation. The lines are MonitorPrinter's (monitor_printer.hpp lists their kinds);
// this file is only the sockets and the run loop around it.
#pragma once

#include <string>
#include <vector>

namespace curtain::util {
class Logger;
class SignalWatch;
}  // namespace curtain::util

namespace curtain::app {

struct MonitorOptions {
  std::string config_path;
  std::vector<std::string> sets;
  double duration_s = 0.0;  // 0: until SIGINT or SIGTERM
  std::string session;      // a recording to read instead of the sockets
};

int run_monitor(const MonitorOptions& options, util::Logger& log, util::SignalWatch& signals);

}  // namespace curtain::app
