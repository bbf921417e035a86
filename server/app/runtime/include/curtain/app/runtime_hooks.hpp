// What the runtime and its sim controller tell the command that owns them. One struct for
// both: the controller calls status, config_changed and restarted as substep boundaries
// apply them; the runtime adds saved, and calls config_changed after its own parts (input,
// clock, frontend) took the change. Called on the main thread; any may be empty.
#pragma once

#include <functional>
#include <string>

#include "curtain/config/config.hpp"
#include "curtain/input/osc_decoder.hpp"

namespace curtain::app {

struct RuntimeHooks {
  // A /curtain/status request reached its boundary (live: reply to its sender).
  std::function<void(const input::ControlRequest&)> status;
  // The config changed (a /curtain/set, the panel, a reload).
  std::function<void(const config::Config&)> config_changed;
  // The cloth was restarted (for the /curtain/reset event).
  std::function<void(const char* reason)> restarted;
  // 's' wrote the config to `path` (so a reload check does not take it for an edit).
  std::function<void(const std::string& path)> saved;
};

}  // namespace curtain::app
