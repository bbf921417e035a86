#include "curtain/app/state_file.hpp"

#include <cstdio>

#include "curtain/sim/metrics.hpp"
#include "curtain/util/json.hpp"
#include "curtain/util/safe_write.hpp"

namespace curtain::app {

namespace {

void per_dialect(util::JsonWriter& j, std::string_view name, const std::array<std::uint64_t, input::kDialectCount>& v) {
  j.key(name).begin_object();
  for (std::size_t d = 0; d < input::kDialectCount; ++d)
    j.field(input::dialect_name(static_cast<input::Dialect>(d)), v[d]);
  j.end_object();
}

// The cloth: time, counts, finiteness, the hash, the box and the strains.
void cloth_fields(util::JsonWriter& j, const RunState& s) {
  const sim::Simulation& sim = *s.sim;
  const sim::ClothMetrics m = sim::measure(sim.cloth());
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(sim::state_hash(sim.cloth())));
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
}

// Every datagram, and what became of it.
void osc_object(util::JsonWriter& j, const input::OscCounters& osc) {
  j.key("osc").begin_object();
  j.field("datagrams", osc.datagrams);
  j.field("messages", osc.messages);
  j.field("malformed", osc.malformed);
  j.field("unknown", osc.unknown);
  j.field("rejected", osc.rejected);
  j.field("oversized", osc.oversized);
  j.field("bundles", osc.bundles);
  j.field("invalid_coordinates", osc.invalid_coordinates);
  j.field("late_frames", osc.late_frames);
  j.field("orphaned", osc.orphaned);
  j.field("frame_overflow", osc.frame_overflow);
  j.field("queue_dropped", osc.queue_dropped);
  j.field("control", osc.control);
  j.field("out_of_range", osc.out_of_range);
  j.field("kernel_dropped", osc.kernel_dropped);
  per_dialect(j, "unknown_by_dialect", osc.unknown_by_dialect);
  j.end_object();
}

void sources_object(util::JsonWriter& j, const input::SourceCounters& sources) {
  j.key("sources").begin_object();
  j.field("seen", sources.seen);
  j.field("active", sources.active);
  per_dialect(j, "by_dialect", sources.by_dialect);
  j.field("appearances", sources.appearances);
  per_dialect(j, "appearances_by_dialect", sources.appearances_by_dialect);
  per_dialect(j, "active_by_dialect", sources.active_by_dialect);
  j.field("evicted", sources.evicted);
  j.end_object();
}

void summary_object(util::JsonWriter& j, std::string_view name, const LatencySummary& l) {
  j.key(name).begin_object();
  j.field("p50", l.p50_ms);
  j.field("p99", l.p99_ms);
  j.field("max", l.max_ms);
  j.field("count", l.count);
  j.end_object();
}

// The keys beyond the first contract (it welcomes them): the run's counters, what went out.
void run_fields(util::JsonWriter& j, const RunState& s) {
  const sim::Simulation& sim = *s.sim;
  j.field("mode", std::string_view(s.mode));
  j.field("tears_total", sim.counters().tears_total);
  j.field("sleeping_substeps", sim.counters().sleeping_substeps);
  j.field("asleep", sim.asleep());
  j.field("gravity_enabled", sim.def().step.gravity_enabled);
  j.field("samples_applied", sim.counters().samples_applied);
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
  summary_object(j, "frame_ms", s.frame_interval);
  summary_object(j, "frame_draw_ms", s.frame_draw);
  j.field("dropped_why", std::string_view(s.dropped_why));
}

void latency_object(util::JsonWriter& j, const LatencySummary& to_substep, const LatencySummary& to_frame) {
  j.key("latency").begin_object();
  summary_object(j, "arrival_to_substep_ms", to_substep);
  summary_object(j, "arrival_to_frame_ms", to_frame);
  j.end_object();
}

void replay_object(util::JsonWriter& j, const pcap::TimelineCounters& timeline, const pcap::CaptureSkips& skips) {
  j.key("replay").begin_object();
  j.field("gaps_shortened", timeline.gaps_shortened);
  j.field("shortened_s", static_cast<double>(timeline.shortened_ns) * 1e-9);
  j.field("backward_held", timeline.backward_held);
  j.field("skipped_other_ports", skips.other_ports);
  j.field("skipped_packets", skips.packets);
  j.field("truncated", skips.truncated);
  j.end_object();
}

}  // namespace

std::string state_json(const RunState& s) {
  util::JsonWriter j;
  j.begin_object();
  cloth_fields(j, s);
  osc_object(j, s.osc);
  sources_object(j, s.sources);
  j.field("resets", s.resets);
  run_fields(j, s);
  if (s.latency_to_substep && s.latency_to_frame) latency_object(j, *s.latency_to_substep, *s.latency_to_frame);
  if (s.timeline) replay_object(j, *s.timeline, s.skips);
  j.end_object();
  return j.str() + "\n";
}

bool write_state_file(const std::string& path, const RunState& state, std::string& error) {
  return util::write_file(path, state_json(state), error);
}

}  // namespace curtain::app
