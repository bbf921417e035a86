// The fixed-timestep accumulator (docs/architecture.md, Time), in integer nanoseconds so no time is ever
// lost to rounding: each frame's elapsed time is added, and the substeps now due run. It is
// fed times; it reads no clock.
//
// When a substep is due is the clock's contract, chosen by `Start`:
//  * Start::at_boundary (the live server): a substep is due as soon as the wall clock
//    reaches its start boundary, so the sim runs up to one substep h ahead of the wall.
//    A sample stamped t takes effect at the boundary b = ceil(t/h)·h, and the substep
//    starting at b runs when the wall reaches b, not b + h: arrival to substep is at most
//    h plus the loop's own delay, not up to 2h. Every sample stamped at or before b has
//    arrived by then (the network watermark needs only that the wall has passed b), so a
//    replay puts each sample on the same boundary. The accumulator starts one h full;
//    leftover_ns() is how far the wall is into the last substep run, which is what
//    interpolation wants (alpha = leftover / h shows the cloth at the wall's time, not one
//    substep behind it).
//  * Start::after_substep: a substep is due once the wall has passed its end (the sim
//    never ahead of the wall); leftover_ns() is wall time not yet simulated. The
//    stability tests model frame hitches with it.
// Either way at most max_substeps run per frame; time beyond that is dropped and counted,
// so a long stall cannot start a spiral of death.
#pragma once

#include <cstdint>

#include "curtain/sim/assert.hpp"

namespace curtain::sim {

class FixedStepClock {
 public:
  enum class Start { after_substep, at_boundary };

  FixedStepClock(std::int64_t timestep_ns, int max_substeps, Start start = Start::after_substep)
      : timestep_ns_(timestep_ns),
        max_substeps_(max_substeps),
        lead_(start == Start::at_boundary),
        accumulator_ns_(lead_ ? timestep_ns : 0) {
    CURTAIN_ASSERT(timestep_ns > 0, "h, the substep, must be positive");
    CURTAIN_ASSERT(max_substeps >= 1, "at least one substep per frame");
  }

  // Adds one frame's elapsed time and returns how many substeps to run now.
  int advance(std::int64_t frame_ns) {
    if (frame_ns > 0) accumulator_ns_ += frame_ns;
    // Negative only after h shrank under a leading clock: the sim is ahead, nothing due.
    std::int64_t due = accumulator_ns_ > 0 ? accumulator_ns_ / timestep_ns_ : 0;
    accumulator_ns_ -= due * timestep_ns_;
    // What leftover_ns() promises: less than h left, and none owed once a substep is due.
    CURTAIN_ASSERT(accumulator_ns_ < timestep_ns_ && (due == 0 || accumulator_ns_ >= 0),
                   "the accumulator must end in [0, h) once substeps are due");
    if (due > max_substeps_) {
      dropped_ns_ += (due - max_substeps_) * timestep_ns_;
      due = max_substeps_;
    }
    return static_cast<int>(due);
  }

  // Changing h keeps the leftover time: it is wall time not yet simulated. A leading
  // clock's lead is the new h from here on, so the next substep (of the new length) is
  // still due exactly when the wall reaches its start boundary.
  void set_timestep(std::int64_t timestep_ns) {
    CURTAIN_ASSERT(timestep_ns > 0, "h, the substep, must be positive");
    if (lead_) accumulator_ns_ += timestep_ns - timestep_ns_;
    timestep_ns_ = timestep_ns;
  }
  void set_max_substeps(int max_substeps) {
    CURTAIN_ASSERT(max_substeps >= 1, "at least one substep per frame");
    max_substeps_ = max_substeps;
  }

  // For a loop whose h changed while it ran the substeps one advance() dealt: the panel
  // before the first of them, or a /curtain/set that the substep applying it already ran
  // at the new h. Of the substeps dealt at `dealt_timestep_ns`, `not_started` have not
  // started and `ran_at_new_h` (0 or 1) ran at the current h instead. Their time is
  // settled at the h each really had, and the number due now, at the current h, is
  // returned. Without it the rest would run at the new h as dealt at the old one: when h
  // grows, a substep would start before the wall reaches its boundary, and a sample
  // arriving in between would miss the substep a replay puts it on.
  int redeal(std::int64_t dealt_timestep_ns, int not_started, int ran_at_new_h) {
    CURTAIN_ASSERT(dealt_timestep_ns > 0 && not_started >= 0 && (ran_at_new_h == 0 || ran_at_new_h == 1),
                   "redeal: the old h positive, substeps not started >= 0, and ran_at_new_h 0 or 1");
    accumulator_ns_ += (not_started + ran_at_new_h) * dealt_timestep_ns - ran_at_new_h * timestep_ns_;
    return advance(0);
  }

  std::int64_t timestep_ns() const { return timestep_ns_; }
  // In [0, h): after_substep, the wall time not simulated yet; at_boundary, how far the
  // wall is into the last substep run (0 while the sim is further ahead after h shrank).
  std::int64_t leftover_ns() const { return accumulator_ns_ > 0 ? accumulator_ns_ : 0; }
  std::int64_t dropped_ns() const { return dropped_ns_; }

 private:
  std::int64_t timestep_ns_;
  int max_substeps_;
  bool lead_;
  std::int64_t accumulator_ns_;
  std::int64_t dropped_ns_ = 0;
};

}  // namespace curtain::sim
