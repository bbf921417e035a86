#pragma once

#include <optional>
#include <string>
#include <vector>

#include "curtain/util/logger.hpp"
#include "curtain/util/signals.hpp"

namespace curtain::app {

struct RunOptions {
  std::string config_path;
  std::vector<std::string> sets;
  bool headless = false;
  double duration_s = 0.0;          // wall-clock seconds; 0 = until signalled
  std::optional<double> stop_at_s;  // stop at exactly this sim time
  std::string record_path;
  std::string state_out;
  std::string screenshot;
};

// `curtain run`: the live server. Returns the exit code.
int run_live(const RunOptions& options, util::Logger& log, util::SignalWatch& signals);

}  // namespace curtain::app
