#include "app/sweep_command.hpp"

namespace curtain::app {

int run_sweep(const SweepOptions&, Logger& log) {
  log.error("curtain sweep is not built yet");
  return 1;
}

}  // namespace curtain::app
