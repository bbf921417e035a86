// The whole configuration: the Def structs of every module, plus the app's own settings.
// One schema (schema.hpp) describes every key; loading, --set, validation, the printed
// defaults and the README's key table all come from it.
#pragma once

#include <string>
#include <vector>

#include "input/defs.hpp"
#include "render/defs.hpp"
#include "sim/defs.hpp"

namespace curtain::config {

struct RunDef {
  // Most substeps per frame; time beyond them is dropped and counted. Range [1, 1000].
  // Default 5 (the original's cap).
  int max_substeps = 5;
  // Threads stepping the cloth. Range [1, 64]. Default 1. Results are bit-identical for
  // any value.
  int threads = 1;
};

struct EventsDef {
  // "host:port" receivers of /curtain/tear, /curtain/pointer/enter|leave, /curtain/reset.
  // Default [] (no events).
  std::vector<std::string> targets;
};

struct ResetDef {
  // Restart after this long with no source while the cloth is torn, seconds. 0 turns
  // the rule off. Range [0, 1e6]. Default 120.
  double idle_s = 120.0;
  // Restart when more than this fraction of the links is torn. 0 turns the rule off.
  // Range [0, 1]. Default 0.5.
  double torn_fraction = 0.5;
};

struct LogDef {
  // One status line every this many seconds; 0 turns it off. Range [0, 1e6]. Default 60.
  double status_s = 60.0;
  // "debug", "info", "warn" or "error". Default "info".
  std::string level = "info";
};

struct Config {
  sim::SimDef sim;
  RunDef run;
  input::InputDef input;
  EventsDef events;
  ResetDef reset;
  LogDef log;
  render::RenderDef render;
};

}  // namespace curtain::config
