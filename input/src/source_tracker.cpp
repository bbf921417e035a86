#include "curtain/input/source_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "curtain/input/homography.hpp"
#include "curtain/input/net_address.hpp"

namespace curtain::input {

namespace {

constexpr std::size_t kMaxTorsos = 1024;
constexpr std::int64_t kTorsoFreshNs = 1'000'000'000;

std::size_t mapping_index(Dialect d) { return static_cast<std::size_t>(d); }

// What a joint of the mapping does: tear when it is one of tear_joints, else the action.
sim::PointerAction mapped_action(const MappingDef& m, std::string_view joint) {
  const bool tears = std::find(m.tear_joints.begin(), m.tear_joints.end(), joint) != m.tear_joints.end();
  return tears ? sim::PointerAction::tear : m.action;
}

}  // namespace

std::optional<WorldPoint> map_to_world(const MappingDef& m, const TrackerContext& context, float x, float y) {
  WorldPoint p;
  if (m.transform.size() == 9) {
    Homography h{};
    std::copy(m.transform.begin(), m.transform.end(), h.begin());
    const std::optional<PlanePoint> mapped = apply(h, x, y);
    if (!mapped) return std::nullopt;
    p = WorldPoint{static_cast<float>(mapped->x), static_cast<float>(mapped->y)};
  } else {
    p.x = (x - m.x_min) / (m.x_max - m.x_min) * context.world_width;
    p.y = (y - m.y_min) / (m.y_max - m.y_min) * context.world_height;
    if (m.mirror) p.x = context.world_width - p.x;
  }
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  return p;
}

SourceTracker::SourceTracker(const InputDef& def, const TrackerContext& context, SourceSink& sink,
                             OscCounters& counters)
    : def_(def),
      context_(context),
      sink_(sink),
      counters_(counters),
      slots_(static_cast<std::size_t>(def.max_sources)) {}

void SourceTracker::configure(const InputDef& def, const TrackerContext& context) {
  const bool resized = def.max_sources != def_.max_sources;
  def_ = def;
  context_ = context;
  if (resized) {
    // A new table size: every source re-enters as new.
    for (std::uint32_t i = 0; i < slots_.size(); ++i) end(slots_[i], i, slots_[i].last_ns, true);
    slots_.assign(static_cast<std::size_t>(def.max_sources), Source{});
    by_key_.clear();
    by_user_.clear();
  } else {
    for (Source& s : slots_) {
      if (s.key.empty()) continue;
      // A source belongs to its custom table by name: a reload may move the table, remove
      // it (the source keeps the defaults until it ends) or bring it back.
      if (s.dialect == Dialect::custom) s.custom = custom_index(s.table);
      const MappingDef& m = mapping_of(s.dialect, s.custom);
      reset_filter(s, m);
      s.timeout_ns = timeout_of(m);
    }
  }
}

std::int16_t SourceTracker::custom_index(const std::string& table) const {
  for (std::size_t i = 0; i < def_.custom.size(); ++i) {
    if (def_.custom[i].name == table) return static_cast<std::int16_t>(i);
  }
  return -1;
}

const MappingDef& SourceTracker::mapping_of(Dialect d, std::int16_t custom) const {
  static_assert(static_cast<std::size_t>(Dialect::custom) == kOscDialects.size());
  if (d == Dialect::custom) {
    // A source of a custom mapping a reload removed keeps the defaults until it ends.
    return custom >= 0 && static_cast<std::size_t>(custom) < def_.custom.size()
               ? def_.custom[static_cast<std::size_t>(custom)].mapping
               : removed_custom_;
  }
  return def_.mappings[mapping_index(d)];
}

std::string SourceTracker::identity(Dialect d, std::int16_t custom, const Sender& s, std::string_view user,
                                    std::string_view joint) const {
  std::string key = dialect_name(d);
  if (d == Dialect::custom && custom >= 0 && static_cast<std::size_t>(custom) < def_.custom.size()) {
    key += '.';
    key += def_.custom[static_cast<std::size_t>(custom)].name;
  }
  key += ':';
  key += format_ipv4(s.address);
  key += ':';
  key += std::to_string(s.port);
  key += ':';
  key += user;
  key += ':';
  key += joint;
  return key;
}

std::string_view SourceTracker::shown_id(const Source& s) {
  // The key ends in "user:" for a source without a joint (/curtain/pointer, Kinect2OSC,
  // a custom table without one): its identity stops at the user.
  const std::string_view key = s.key;
  return key.size() == s.user_length && !key.empty() ? key.substr(0, key.size() - 1) : key;
}

void SourceTracker::reset_filter(Source& s, const MappingDef& m) {
  s.filter_x = OneEuroFilter(m.filter_min_cutoff_hz, m.filter_beta, m.filter_d_cutoff_hz);
  s.filter_y = OneEuroFilter(m.filter_min_cutoff_hz, m.filter_beta, m.filter_d_cutoff_hz);
  s.emitted = false;
}

void SourceTracker::end(Source& s, std::uint32_t slot, std::int64_t time_ns, bool send_end_sample) {
  if (!s.active) return;
  s.active = false;
  if (send_end_sample) {
    sim::PointerSample end;
    end.source = slot;
    end.generation = s.generation;
    end.time_ns = time_ns;
    end.kind = sim::SampleKind::end;
    if (!sink_.sample(end)) ++counters_.queue_dropped;
  }
  sink_.source_event(SourceEvent{false, s.dialect, std::string(shown_id(s))});
}

void SourceTracker::forget_user_slot(const Source& s, std::uint32_t slot) {
  const auto it = by_user_.find(s.key.substr(0, s.user_length));
  if (it == by_user_.end()) return;
  std::vector<std::uint32_t>& slots = it->second;
  slots.erase(std::remove(slots.begin(), slots.end(), slot), slots.end());
  if (slots.empty()) by_user_.erase(it);
}

std::uint32_t SourceTracker::slot_for(const std::string& key, std::size_t user_length, Dialect d, std::int64_t now_ns) {
  if (auto it = by_key_.find(key); it != by_key_.end()) return it->second;
  // A free slot, else the longest-silent expired one, else evict the longest-silent.
  auto rank = [](const Source& s) { return std::pair{s.active ? 1 : 0, s.last_ns}; };
  std::uint32_t chosen = 0;
  for (std::uint32_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].key.empty()) {
      chosen = i;
      break;
    }
    if (rank(slots_[i]) < rank(slots_[chosen])) chosen = i;
  }
  Source& s = slots_[chosen];
  if (!s.key.empty()) {
    if (s.active) {
      ++source_counters_.evicted;
      if (listener_) listener_->evicted(shown_id(s));
      end(s, chosen, now_ns, true);
    }
    by_key_.erase(s.key);
    forget_user_slot(s, chosen);
  }
  const std::uint32_t generation = s.generation + 1;
  s = Source{};
  s.key = key;
  s.user_length = user_length;
  s.dialect = d;
  s.generation = generation;
  by_key_.emplace(key, chosen);
  std::vector<std::uint32_t>& user_slots = by_user_[key.substr(0, user_length)];
  user_slots.insert(std::lower_bound(user_slots.begin(), user_slots.end(), chosen), chosen);
  ++source_counters_.seen;
  ++source_counters_.by_dialect[mapping_index(d)];
  return chosen;
}

void SourceTracker::observe_torso(Dialect dialect, const Sender& sender, std::string_view user, float depth_m,
                                  std::int64_t time_ns) {
  if (!std::isfinite(depth_m)) return;
  if (torsos_.size() >= kMaxTorsos) torsos_.clear();
  torsos_[identity(dialect, -1, sender, user, "")] = Torso{depth_m, time_ns};
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::accepted:
      return "accepted";
    case Verdict::gate:
      return "gate";
    case Verdict::no_torso:
      return "no_torso";
    case Verdict::no_depth:
      return "no_depth";
    case Verdict::disabled:
      return "disabled";
    case Verdict::invalid:
      return "invalid";
    case Verdict::out_of_range:
      return "out_of_range";
    case Verdict::queue_full:
      return "queue_full";
  }
  return "";
}

Verdict gate_verdict(const GateReading& gate) {
  if (gate.open) return Verdict::accepted;
  switch (gate.missing) {
    case GateReading::Missing::torso:
      return Verdict::no_torso;
    case GateReading::Missing::depth:
      return Verdict::no_depth;
    case GateReading::Missing::nothing:
      break;
  }
  return Verdict::gate;
}

GateReading SourceTracker::read_gate(const MappingDef& m, const Observation& o) const {
  switch (m.gate) {
    case GateMode::none:
      return {};
    case GateMode::depth:
      if (!o.has_depth) return GateReading{false, false, 0.0f, GateReading::Missing::depth};
      return GateReading{o.z >= m.gate_min_m && o.z <= m.gate_max_m, true, o.z};
    case GateMode::torso_distance: {
      if (!o.has_depth) return GateReading{false, false, 0.0f, GateReading::Missing::depth};
      const auto it = torsos_.find(identity(o.dialect, o.custom, o.sender, o.user, ""));
      if (it == torsos_.end() || std::llabs(o.time_ns - it->second.time_ns) > kTorsoFreshNs) {
        return GateReading{false, false, 0.0f, GateReading::Missing::torso};
      }
      const float in_front = it->second.depth_m - o.z;  // the hand is nearer the sensor
      return GateReading{in_front >= m.gate_min_m && in_front <= m.gate_max_m, true, in_front};
    }
  }
  return GateReading{false, false, 0.0f};
}

void SourceTracker::report(const Observation& o, std::string_view source, std::optional<WorldPoint> world,
                           Verdict verdict, GateReading gate) const {
  if (listener_) listener_->observed(ObservationReport{o, source, world, verdict, gate});
}

void SourceTracker::observe(const Observation& o) {
  const MappingDef& m = mapping_of(o.dialect, o.custom);
  if (!m.enabled) {
    report(o, "", std::nullopt, Verdict::disabled);
    return;
  }
  const bool finite = std::isfinite(o.x) && std::isfinite(o.y) && (!o.has_depth || std::isfinite(o.z));
  const bool all_zero = o.x == 0.0f && o.y == 0.0f && (!o.has_depth || o.z == 0.0f);
  const std::optional<WorldPoint> world = finite && !all_zero ? map_to_world(m, context_, o.x, o.y) : std::nullopt;
  if (!world) {
    ++counters_.invalid_coordinates;
    report(o, "", std::nullopt, Verdict::invalid);
    return;
  }
  const float x = world->x, y = world->y;
  // A hand may reach a little past the calibrated range, never a world width beyond it:
  // such a sample is forged or broken, and must not reach the filter (it would throw the
  // filter's speed estimate for seconds) or create a source.
  if (x < -context_.world_width || x > 2.0f * context_.world_width || y < -context_.world_height ||
      y > 2.0f * context_.world_height) {
    ++counters_.out_of_range;
    report(o, "", world, Verdict::out_of_range);
    return;
  }

  std::string key = identity(o.dialect, o.custom, o.sender, o.user, "");
  const std::size_t user_length = key.size();
  key += o.joint;
  const std::uint32_t slot = slot_for(key, user_length, o.dialect, o.time_ns);
  Source& s = slots_[slot];
  s.custom = o.custom;
  // A new slot (a key names one table for its life): which table, for configure().
  if (s.table.empty() && o.dialect == Dialect::custom && o.custom >= 0 &&
      static_cast<std::size_t>(o.custom) < def_.custom.size()) {
    s.table = def_.custom[static_cast<std::size_t>(o.custom)].name;
  }
  const std::int64_t timeout = timeout_of(m);
  if (!s.active || sim::timed_out(s.last_ns, o.time_ns, s.timeout_ns > 0 ? s.timeout_ns : timeout)) {
    // (Re-)entry: the sim places the pointer without motion; start the filter afresh.
    s.active = true;
    reset_filter(s, m);
    ++source_counters_.appearances;
    ++source_counters_.appearances_by_dialect[mapping_index(o.dialect)];
    sink_.source_event(SourceEvent{true, o.dialect, std::string(shown_id(s))});
  }
  s.last_ns = o.time_ns;
  s.timeout_ns = timeout;

  float fx = s.filter_x.filter(x, o.time_ns);
  float fy = s.filter_y.filter(y, o.time_ns);
  if (s.emitted) {
    const float dx = fx - s.sent_x, dy = fy - s.sent_y;
    const float distance = std::sqrt(dx * dx + dy * dy);
    const float dt = static_cast<float>(std::max<std::int64_t>(o.time_ns - s.sent_ns, 1'000'000)) * 1e-9f;
    const float reach = m.max_speed_px_s * dt;
    if (distance > reach) {
      // A tracker glitch or a jump: move no faster than the speed limit.
      fx = s.sent_x + dx * (reach / distance);
      fy = s.sent_y + dy * (reach / distance);
    } else if (distance < m.dead_zone_px) {
      // Jitter of a still hand: hold the last position (and keep the source alive).
      fx = s.sent_x;
      fy = s.sent_y;
    }
  }
  s.emitted = true;
  s.sent_x = fx;
  s.sent_y = fy;
  s.sent_ns = o.time_ns;

  sim::PointerSample sample;
  sample.source = slot;
  sample.generation = s.generation;
  sample.time_ns = o.time_ns;
  sample.x = fx;
  sample.y = fy;
  sample.strength = context_.force_scale * m.force_scale;
  // The sim times the source out by the same timeout as the tracker does.
  sample.timeout_ns = m.timeout_ns;
  if (o.held_while_silent) sample.spread_limit_ns = kHeldSpreadLimitNs;
  const GateReading gate = read_gate(m, o);
  sample.action = gate.open ? (o.action_given ? o.action : mapped_action(m, o.joint)) : sim::PointerAction::none;
  s.last_sample = sample;
  const bool queued = sink_.sample(sample);
  if (!queued) ++counters_.queue_dropped;
  report(o, shown_id(s), world, !queued ? Verdict::queue_full : gate_verdict(gate), gate);
}

void SourceTracker::remove(Dialect dialect, const Sender& sender, std::string_view user, std::string_view joint,
                           std::int64_t time_ns, std::int16_t custom) {
  const auto it = by_key_.find(identity(dialect, custom, sender, user, joint));
  if (it != by_key_.end()) end(slots_[it->second], it->second, time_ns, true);
}

void SourceTracker::hold(Dialect dialect, const Sender& sender, std::string_view user, std::string_view joint,
                         std::int64_t time_ns) {
  const auto it = by_key_.find(identity(dialect, -1, sender, user, joint));
  if (it == by_key_.end()) return;
  Source& s = slots_[it->second];
  const std::int64_t timeout = s.timeout_ns > 0 ? s.timeout_ns : context_.timeout_ns;
  if (!s.active || !s.emitted || sim::timed_out(s.last_ns, time_ns, timeout)) return;
  if (time_ns - s.last_ns < timeout / 2) return;
  sim::PointerSample again = s.last_sample;
  again.time_ns = time_ns;
  s.last_ns = time_ns;
  s.last_sample = again;
  if (!sink_.sample(again)) ++counters_.queue_dropped;
}

void SourceTracker::remove_user(Dialect dialect, const Sender& sender, std::string_view user, std::int64_t time_ns,
                                std::int16_t custom) {
  const auto it = by_user_.find(identity(dialect, custom, sender, user, ""));
  if (it == by_user_.end()) return;
  for (const std::uint32_t i : it->second) end(slots_[i], i, time_ns, true);
}

void SourceTracker::expire(std::int64_t now_ns) {
  for (std::uint32_t i = 0; i < slots_.size(); ++i) {
    Source& s = slots_[i];
    if (s.active && sim::timed_out(s.last_ns, now_ns, s.timeout_ns > 0 ? s.timeout_ns : context_.timeout_ns)) {
      end(s, i, now_ns, false);
    }
  }
}

SourceCounters SourceTracker::counters() const {
  SourceCounters c = source_counters_;
  c.active = 0;
  c.active_by_dialect = {};
  for (const Source& s : slots_) {
    if (!s.active) continue;
    ++c.active;
    ++c.active_by_dialect[mapping_index(s.dialect)];
  }
  return c;
}

Dialect SourceTracker::dialect_of_slot(std::uint32_t slot) const {
  if (slot >= slots_.size()) return Dialect::mouse;
  return slots_[slot].dialect;
}

}  // namespace curtain::input
