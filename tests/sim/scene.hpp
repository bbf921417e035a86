// Helpers shared by the sim tests: scenes, a scripted pointer timeline and a frame driver
// that feeds samples the way the live server does (only what has "arrived" by the end of
// each frame).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "curtain/sim/executor.hpp"
#include "curtain/sim/fixed_step.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/simulation.hpp"

namespace curtain::sim::testing {

inline constexpr std::int64_t kMs = 1'000'000;

// The original's curtain with sleeping off, so every substep really steps.
inline SimDef default_scene() {
  SimDef def;
  def.step.sleep = false;
  return def;
}

// A hand sweeping left to right across the middle of the cloth at `speed` px/s, sampled
// at 30 Hz like a Kinect bridge, from t0 for `duration`.
inline std::vector<PointerSample> sweep(std::uint32_t source, std::int64_t t0_ns, std::int64_t duration_ns, float y,
                                        float x0, float x1, PointerAction action = PointerAction::influence) {
  std::vector<PointerSample> out;
  const std::int64_t dt = 33'333'333;
  for (std::int64_t t = 0; t <= duration_ns; t += dt) {
    const float f = static_cast<float>(t) / static_cast<float>(duration_ns);
    PointerSample s;
    s.source = source;
    s.time_ns = t0_ns + t;
    s.x = x0 + (x1 - x0) * f;
    s.y = y;
    s.action = action;
    out.push_back(s);
  }
  return out;
}

// Runs `sim` until `target_substeps`, with frames of the lengths `frame_ns` returns, and
// pushes each sample only once its stamp lies within an elapsed frame.
inline void run_frames(Simulation& sim, Executor& executor, const std::vector<PointerSample>& timeline,
                       std::int64_t target_substeps, const std::function<std::int64_t()>& frame_ns,
                       int max_substeps = 1000) {
  FixedStepClock clock(sim.def().step.timestep_ns, max_substeps);
  std::size_t next = 0;
  std::int64_t wall = 0;
  // Bounded: a clock that never runs a substep (a broken leftover carry) must fail the
  // test, not hang it. No frame driver here needs more than a few frames per substep.
  const std::int64_t max_frames = 1000 * target_substeps + 1000;
  for (std::int64_t frames = 0; sim.counters().substeps < target_substeps; ++frames) {
    if (frames >= max_frames) {
      ADD_FAILURE() << "run_frames: " << frames << " frames ran only " << sim.counters().substeps << " of "
                    << target_substeps << " substeps";
      return;
    }
    const std::int64_t frame = frame_ns();
    wall += frame;
    while (next < timeline.size() && timeline[next].time_ns <= wall) sim.push(timeline[next++]);
    const int due = clock.advance(frame);
    for (int i = 0; i < due && sim.counters().substeps < target_substeps; ++i) sim.substep(executor);
  }
}

// An Executor that claims `parts` workers but runs every task inline: exercises the
// split code paths deterministically, without threads.
class SplitExecutor final : public Executor {
 public:
  explicit SplitExecutor(int parts) : parts_(parts) {}
  int concurrency() const override { return parts_; }
  void run(int count, TaskRef task) override {
    // Run in reverse, so an order dependence between tasks would show.
    for (int i = count - 1; i >= 0; --i) task(i);
  }

 private:
  int parts_;
};

}  // namespace curtain::sim::testing
