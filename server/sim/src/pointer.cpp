#include "curtain/sim/pointer.hpp"

#include <algorithm>

namespace curtain::sim {

PointerSet::PointerSet(std::size_t capacity, std::int64_t timestep_ns, std::int64_t timeout_ns)
    : tracks_(capacity), timestep_ns_(timestep_ns), timeout_ns_(timeout_ns) {}

void PointerSet::set_timing(std::int64_t timestep_ns, std::int64_t timeout_ns) {
  timestep_ns_ = timestep_ns;
  timeout_ns_ = timeout_ns;
}

void PointerSet::set_profile(InfluenceProfile profile) {
  if (profile == profile_) return;
  clear();
  profile_ = profile;
}

void PointerSet::clear() {
  for (PointerTrack& t : tracks_) t = PointerTrack{};
  active_count_ = 0;
}

void PointerSet::set_capacity(std::size_t capacity) {
  clear();
  tracks_.resize(capacity);
}

bool PointerSet::apply(const PointerSample& s) {
  if (s.source >= tracks_.size()) return false;
  PointerTrack& t = tracks_[s.source];
  if (s.kind == SampleKind::end) {
    if (t.active && t.generation == s.generation) {
      t.active = false;
      --active_count_;
    }
    return true;
  }
  const bool reentry = !t.active || t.generation != s.generation || timed_out(t.last_time_ns, s.time_ns, timeout_of(t));
  if (reentry) {
    if (!t.active) ++active_count_;
    t = PointerTrack{};
    t.active = true;
    t.generation = s.generation;
    t.x = t.target_x = s.x;
    t.y = t.target_y = s.y;
    t.base_time_ns = s.time_ns;
  } else {
    // Spread the outstanding motion (e → q) over the time since the previous boundary's
    // newest sample, rounded to whole substeps, at least one.
    std::int64_t interval = std::max<std::int64_t>(0, s.time_ns - t.base_time_ns);
    if (s.spread_limit_ns > 0) interval = std::min(interval, s.spread_limit_ns);
    t.target_x = s.x;
    t.target_y = s.y;
    if (profile_ == InfluenceProfile::smooth) {
      // Exactly the interval (a zero one: the whole move in the next substep).
      t.start_x = t.x;
      t.start_y = t.y;
      t.spread_ns = std::max<std::int64_t>(1, interval);
      t.spread_done_ns = 0;
    } else {
      const std::int64_t n = std::max<std::int64_t>(1, (interval + timestep_ns_ / 2) / timestep_ns_);
      t.step_x = (s.x - t.x) / static_cast<float>(n);
      t.step_y = (s.y - t.y) / static_cast<float>(n);
      t.remaining = n;
    }
  }
  t.last_time_ns = s.time_ns;
  t.timeout_ns = s.timeout_ns;
  t.action = s.action;
  t.strength = s.strength;
  return true;
}

void PointerSet::advance(std::int64_t now_ns, std::vector<PointerSegment>& segments) {
  segments.clear();
  for (std::uint32_t i = 0; i < tracks_.size(); ++i) {
    PointerTrack& t = tracks_[i];
    if (!t.active) continue;
    if (timed_out(t.last_time_ns, now_ns, timeout_of(t))) {
      t.active = false;
      --active_count_;
      continue;
    }
    const float from_x = t.x, from_y = t.y;
    if (t.remaining > 0) {
      // The last substep lands exactly on the sample, so rounding never accumulates.
      t.x = t.remaining == 1 ? t.target_x : t.x + t.step_x;
      t.y = t.remaining == 1 ? t.target_y : t.y + t.step_y;
      --t.remaining;
    } else if (t.spread_done_ns < t.spread_ns) {
      // Smooth: where the constant-speed path is at the end of this substep, from its
      // start (no accumulated rounding), exactly on the sample once the spread is over.
      t.spread_done_ns = std::min(t.spread_ns, t.spread_done_ns + timestep_ns_);
      const double f = static_cast<double>(t.spread_done_ns) / static_cast<double>(t.spread_ns);
      const bool arrived = t.spread_done_ns == t.spread_ns;
      t.x = arrived ? t.target_x : static_cast<float>(t.start_x + (static_cast<double>(t.target_x) - t.start_x) * f);
      t.y = arrived ? t.target_y : static_cast<float>(t.start_y + (static_cast<double>(t.target_y) - t.start_y) * f);
    }
    t.base_time_ns = t.last_time_ns;
    if (t.action == PointerAction::none) continue;
    segments.push_back(PointerSegment{from_x, from_y, t.x, t.y, (t.x - from_x) * t.strength,
                                      (t.y - from_y) * t.strength, t.action, i});
  }
}

}  // namespace curtain::sim
