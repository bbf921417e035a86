// Pointers: what every input source (mouse, Kinect bridge, TUIO, /curtain/pointer) turns
// into, and how their timestamped samples become per-substep segments.
//
// The rule, for each source independently:
//  * A sample stamped t takes effect at the first substep boundary at or after t.
//  * When a new position q arrives, the motion from where the pointer acts now (e) to q is
//    spread evenly over n = round(Δt / h) substeps, Δt being the time since the previous
//    sample. So the cloth sees the hand's real speed whatever the sample rate, frame rate
//    or h, and the total displacement equals the hand's (the original spread the mouse
//    delta over the frame's substeps the same way).
//  * During each substep the pointer acts along the segment it covers in that substep,
//    and imparts that substep's displacement × strength as velocity. Once the motion is
//    delivered the segment is a point and the displacement 0: a still pointer holds the
//    cloth, as a held mouse did in the original.
//  * A source's first sample, and its first sample after a silence of timeout or more,
//    places it without motion: re-entry never throws the cloth. The timeout is
//    pointer.timeout_ms unless the sample brings its own (TUIO: the alive list says when a
//    cursor ends, so a cursor held still and silent must not time out).
//  * A sample may cap the interval its motion is spread over: a TUIO server sends nothing
//    for a cursor that holds still, so after a hold of seconds the move happened in the
//    last frame, not over the whole silence.
//  * With the smooth profile (pointer.profile, defs.hpp) the motion is spread over exactly
//    Δt of sim time instead of round(Δt / h) whole substeps: the pointer moves at the
//    constant speed |q - e| / Δt, and the substep in which it arrives takes only the
//    part of the motion left, so the path in time does not depend on h.
#pragma once

#include <cstdint>
#include <vector>

#include "curtain/sim/sim_def.hpp"

namespace curtain::sim {

// The timeout rule: a source whose newest sample is stamped `last_ns` has ended at `now_ns`
// when it was silent for `timeout_ns` or longer, and a sample it sends then re-enters. The
// sim's PointerSet and the input's SourceTracker both decide by this function, so the
// source counters and the enter/leave events tell exactly what the cloth saw.
constexpr bool timed_out(std::int64_t last_ns, std::int64_t now_ns, std::int64_t timeout_ns) {
  return now_ns - last_ns >= timeout_ns;
}

enum class PointerAction : std::uint8_t {
  none,       // tracked but gated off: shown, touches nothing
  influence,  // pushes the cloth (left mouse button, hands by default)
  tear,       // cuts links (right mouse button)
};

enum class SampleKind : std::uint8_t {
  move,  // a new position
  end,   // the source left (TUIO alive, OSCeleton lost_user, eviction, mouse release)
};

struct PointerSample {
  std::uint32_t source = 0;      // slot in the input's source table, < capacity
  std::uint32_t generation = 0;  // changes when the slot is given to a new source
  std::int64_t time_ns = 0;      // sim time of the sample
  float x = 0.0f;                // world px
  float y = 0.0f;
  float strength = 1.0f;  // displacement multiplier (global force_scale × the mapping's)
  PointerAction action = PointerAction::influence;
  SampleKind kind = SampleKind::move;
  // This source's silence timeout, ns; 0 uses pointer.timeout_ms. Default 0.
  std::int64_t timeout_ns = 0;
  // Longest interval the motion to this sample is spread over, ns; 0 is no limit (the
  // whole time since the previous sample). Default 0.
  std::int64_t spread_limit_ns = 0;
};

// One substep's worth of a pointer, consumed by the pointer stage.
struct PointerSegment {
  float from_x, from_y;  // where the pointer acts at the start of the substep
  float to_x, to_y;      // and at its end
  float disp_x, disp_y;  // velocity given to the particles it influences, px/substep
  PointerAction action;
  std::uint32_t source;
};

// Per-source state between substeps. Plain data so the app can show it (HUD markers).
struct PointerTrack {
  bool active = false;
  std::uint32_t generation = 0;
  PointerAction action = PointerAction::none;
  float strength = 1.0f;
  float x = 0.0f, y = 0.0f;                // where it acts now (e)
  float target_x = 0.0f, target_y = 0.0f;  // the newest sample (q)
  float step_x = 0.0f, step_y = 0.0f;      // displacement per substep still to deliver
  std::int64_t remaining = 0;              // substeps left to deliver it
  std::int64_t last_time_ns = 0;           // stamp of the newest sample
  // Stamp of the newest sample applied before the current boundary, so a burst of
  // samples between two boundaries spreads its motion over the time it really took.
  std::int64_t base_time_ns = 0;
  std::int64_t timeout_ns = 0;  // the newest sample's timeout_ns (0: the set's own)
  // The smooth profile's spread: from (start_x, start_y) to the target over spread_ns of
  // sim time, spread_done_ns of it delivered so far (done when they are equal).
  float start_x = 0.0f, start_y = 0.0f;
  std::int64_t spread_ns = 0;
  std::int64_t spread_done_ns = 0;
};

// All sources' tracks. Samples are applied in the order given; the caller hands over, at
// each boundary, every sample stamped at or before it.
class PointerSet {
 public:
  PointerSet(std::size_t capacity, std::int64_t timestep_ns, std::int64_t timeout_ns);

  // Applies one sample at the boundary the caller has reached (>= sample.time_ns).
  // Returns false when the source is out of range (counted by the caller).
  bool apply(const PointerSample& sample);
  // Ends sources silent for the timeout or longer at `now_ns`, then writes the segments of
  // the substep that starts at `now_ns` and advances the tracks by one substep.
  void advance(std::int64_t now_ns, std::vector<PointerSegment>& segments);
  void clear();
  // A new number of slots (input.max_sources changed). Every pointer ends, as the
  // input's source table ends every source when it is resized; each re-enters at its
  // next sample, placed without motion.
  void set_capacity(std::size_t capacity);
  std::size_t capacity() const { return tracks_.size(); }

  void set_timing(std::int64_t timestep_ns, std::int64_t timeout_ns);
  // A new profile ends every pointer (the tracks' spreads are the old profile's); each
  // re-enters at its next sample. The same profile again changes nothing.
  void set_profile(InfluenceProfile profile);
  InfluenceProfile profile() const { return profile_; }
  std::size_t active_count() const { return active_count_; }
  const std::vector<PointerTrack>& tracks() const { return tracks_; }

 private:
  std::int64_t timeout_of(const PointerTrack& t) const { return t.timeout_ns > 0 ? t.timeout_ns : timeout_ns_; }

  std::vector<PointerTrack> tracks_;
  std::int64_t timestep_ns_;
  std::int64_t timeout_ns_;
  std::size_t active_count_ = 0;
  InfluenceProfile profile_ = InfluenceProfile::original;
};

}  // namespace curtain::sim
