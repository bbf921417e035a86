#include "curtain/app/state_file.hpp"

#include <cstdio>

#include "curtain/sim/metrics.hpp"
#include "curtain/util/json.hpp"
#include "curtain/util/safe_write.hpp"

namespace curtain::app {

std::string state_json(const RunState& s) {
  const sim::Simulation& sim = *s.sim;
  const sim::ClothMetrics m = sim::measure(sim.cloth());
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(sim::state_hash(sim.cloth())));

  util::JsonWriter j;
  j.begin_object();
  j.field("version", 1);
  j.field("sim_time_s", static_cast<double>(sim.time_ns()) * 1e-9);
  j.field("substeps", sim.counters().substeps);
  j.field("dropped_time_s", static_cast<double>(s.dropped_ns) * 1e-9);
  j.field("particles", static_cast<std::uint64_t>(m.particles));
  j.field("pinned", static_cast<std::uint64_t>(m.pinned));
  j.field("links_total", static_cast<std::uint64_t>(m.links_total));
  j.field("links_alive", static_cast<std::uint64_t>(m.links_alive));
  j.field("links_torn", static_cast<std::uint64_t>(m.links_total - m.links_alive));
  j.field("finite", m.finite);
  j.field("state_hash", std::string_view(hash));
  j.key("bbox").begin_array();
  for (double v : m.bbox) j.value(v);
  j.end_array();
  j.field("max_strain", m.max_strain);
  j.field("rms_strain", m.rms_strain);
  j.field("mean_displacement", m.mean_displacement);

  j.key("osc").begin_object();
  j.field("datagrams", s.osc.datagrams);
  j.field("messages", s.osc.messages);
  j.field("malformed", s.osc.malformed);
  j.field("unknown", s.osc.unknown);
  j.field("rejected", s.osc.rejected);
  j.field("oversized", s.osc.oversized);
  j.field("bundles", s.osc.bundles);
  j.field("invalid_coordinates", s.osc.invalid_coordinates);
  j.field("late_frames", s.osc.late_frames);
  j.field("orphaned", s.osc.orphaned);
  j.field("frame_overflow", s.osc.frame_overflow);
  j.field("queue_dropped", s.osc.queue_dropped);
  j.field("control", s.osc.control);
  j.field("out_of_range", s.osc.out_of_range);
  j.field("kernel_dropped", s.osc.kernel_dropped);
  auto per_dialect = [&](std::string_view name, const std::array<std::uint64_t, input::kDialectCount>& v,
                         const std::uint64_t* control = nullptr) {
    j.key(name).begin_object();
    for (std::size_t d = 0; d < input::kDialectCount; ++d) {
      j.field(input::dialect_name(static_cast<input::Dialect>(d)), v[d]);
    }
    if (control) j.field("control", *control);  // curtain's own /curtain/ addresses
    j.end_object();
  };
  per_dialect("unknown_by_dialect", s.osc.unknown_by_dialect, &s.osc.unknown_control);
  j.end_object();

  j.key("sources").begin_object();
  j.field("seen", s.sources.seen);
  j.field("active", s.sources.active);
  per_dialect("by_dialect", s.sources.by_dialect);
  j.field("appearances", s.sources.appearances);
  per_dialect("appearances_by_dialect", s.sources.appearances_by_dialect);
  per_dialect("active_by_dialect", s.sources.active_by_dialect);
  j.field("evicted", s.sources.evicted);
  j.end_object();

  j.field("resets", s.resets);
  // Extra keys (the contract welcomes them).
  j.field("mode", std::string_view(s.mode));
  j.field("tears_total", sim.counters().tears_total);
  j.field("sleeping_substeps", sim.counters().sleeping_substeps);
  j.field("asleep", sim.asleep());
  j.field("gravity_enabled", sim.def().step.gravity_enabled);
  j.field("samples_applied", sim.counters().samples_applied);
  j.field("samples_ended", sim.counters().samples_ended);
  j.field("samples_rejected", sim.counters().samples_rejected);
  j.field("abandoned_substeps", sim.counters().abandoned_substeps);
  j.field("wall_time_s", s.wall_time_s);
  j.field("frames", s.frames);
  j.key("control").begin_object();
  j.field("replies", s.outbound.replies);
  j.field("replies_dropped", s.outbound.replies_dropped);
  j.end_object();
  j.key("events").begin_object();
  j.field("sent", s.outbound.events);
  j.field("dropped", s.outbound.events_dropped);
  j.end_object();
  if (s.latency_to_substep && s.latency_to_frame) {
    auto latency = [&](std::string_view name, const LatencySummary& l) {
      j.key(name).begin_object();
      j.field("p50", l.p50_ms);
      j.field("p99", l.p99_ms);
      j.field("max", l.max_ms);
      j.field("count", l.count);
      j.end_object();
    };
    j.key("latency").begin_object();
    latency("arrival_to_substep_ms", *s.latency_to_substep);
    latency("arrival_to_frame_ms", *s.latency_to_frame);
    j.end_object();
  }
  if (s.timeline) {
    j.key("replay").begin_object();
    j.field("gaps_shortened", s.timeline->gaps_shortened);
    j.field("shortened_s", static_cast<double>(s.timeline->shortened_ns) * 1e-9);
    j.field("backward_held", s.timeline->backward_held);
    j.field("skipped_other_ports", s.skips.other_ports);
    j.field("skipped_packets", s.skips.packets);
    j.field("truncated", s.skips.truncated);
    j.end_object();
  }
  j.end_object();
  return j.str() + "\n";
}

bool write_state_file(const std::string& path, const RunState& state, std::string& error) {
  return util::write_file(path, state_json(state), error);
}

}  // namespace curtain::app
