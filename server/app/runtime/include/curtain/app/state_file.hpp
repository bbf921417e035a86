// The state file (docs/architecture.md, The state file, lists its fields): what a run
// ends in, for tests and technicians.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "curtain/app/latency.hpp"
#include "curtain/input/counters.hpp"
#include "curtain/pcap/recorded_timeline.hpp"
#include "curtain/sim/simulation.hpp"

namespace curtain::app {

// What curtain sent, and what its rate limits held back (control.max_replies_per_s,
// events.max_per_s).
struct OutboundCounters {
  std::uint64_t replies = 0;          // /curtain/status replies sent
  std::uint64_t replies_dropped = 0;  // status requests over the rate, not answered
  std::uint64_t events = 0;           // events sent (per target)
  std::uint64_t events_dropped = 0;   // enter/leave events over the rate (per target)
};

struct RunState {
  const sim::Simulation* sim = nullptr;
  std::int64_t dropped_ns = 0;
  input::OscCounters osc;
  input::SourceCounters sources;
  std::int64_t resets = 0;   // automatic and requested restarts
  std::string mode = "run";  // "run" or "replay"
  double wall_time_s = 0.0;  // how long the run took
  std::int64_t frames = 0;
  OutboundCounters outbound;
  std::optional<pcap::TimelineCounters> timeline;  // replay only
  // run only: from a datagram's arrival at the socket to its substep and to its frame
  // (count 0 and zeros when nothing was measured, e.g. no frame headless).
  std::optional<LatencySummary> latency_to_substep;
  std::optional<LatencySummary> latency_to_frame;
  // The loop's frames: from one frame's start to the next, and the drawing in each (the
  // GL calls and the swap; count 0 headless); what the last frame that dropped time spent
  // it on ("" when none did).
  LatencySummary frame_interval;
  LatencySummary frame_draw;
  std::string dropped_why;
  pcap::CaptureSkips skips;  // replay only
};

std::string state_json(const RunState& state);
// Writes through util::write_file: a reader never sees half a file, and a link planted
// beside it is never followed.
bool write_state_file(const std::string& path, const RunState& state, std::string& error);

}  // namespace curtain::app
