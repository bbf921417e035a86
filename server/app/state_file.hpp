// The state file of design.md §9: what a run ends in, for tests and technicians.
#pragma once

#include <cstdint>
#include <string>

#include "input/counters.hpp"
#include "sim/simulation.hpp"

namespace curtain::app {

struct RunState {
  const sim::Simulation* sim = nullptr;
  std::int64_t dropped_ns = 0;
  input::OscCounters osc;
  input::SourceCounters sources;
  std::int64_t resets = 0;          // automatic and requested restarts
  std::string mode = "run";         // "run" or "replay"
  double wall_time_s = 0.0;         // how long the run took
  std::int64_t frames = 0;
};

std::string state_json(const RunState& state);
// Writes atomically (temporary file, then rename), so a reader never sees half a file.
bool write_state_file(const std::string& path, const RunState& state, std::string& error);

}  // namespace curtain::app
