// The fixed-timestep accumulator (docs/architecture.md, Time), in integer nanoseconds so no time is ever
// lost to rounding: each frame's elapsed time is added, and floor(acc / h) substeps run.
// At most max_substeps run per frame; time beyond that is dropped and counted, so a long
// stall cannot start a spiral of death.
#pragma once

#include <cstdint>

namespace curtain::sim {

class FixedStepClock {
 public:
  FixedStepClock(std::int64_t timestep_ns, int max_substeps)
      : timestep_ns_(timestep_ns), max_substeps_(max_substeps) {}

  // Adds one frame's elapsed time and returns how many substeps to run now.
  int advance(std::int64_t frame_ns) {
    if (frame_ns > 0) accumulator_ns_ += frame_ns;
    std::int64_t due = accumulator_ns_ / timestep_ns_;
    accumulator_ns_ -= due * timestep_ns_;
    if (due > max_substeps_) {
      dropped_ns_ += (due - max_substeps_) * timestep_ns_;
      due = max_substeps_;
    }
    return static_cast<int>(due);
  }

  // Changing h keeps the leftover time: it is wall time not yet simulated.
  void set_timestep(std::int64_t timestep_ns) { timestep_ns_ = timestep_ns; }
  void set_max_substeps(int max_substeps) { max_substeps_ = max_substeps; }

  std::int64_t timestep_ns() const { return timestep_ns_; }
  std::int64_t leftover_ns() const { return accumulator_ns_; }
  std::int64_t dropped_ns() const { return dropped_ns_; }

 private:
  std::int64_t timestep_ns_;
  int max_substeps_;
  std::int64_t accumulator_ns_ = 0;
  std::int64_t dropped_ns_ = 0;
};

}  // namespace curtain::sim
