// The cloth with its pointers, counters and sleep state: everything the app drives one
// substep at a time. Time comes in only as the substep index; there is no clock here.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "curtain/sim/cloth.hpp"
#include "curtain/sim/executor.hpp"
#include "curtain/sim/pointer.hpp"
#include "curtain/sim/sim_def.hpp"
#include "curtain/sim/step.hpp"

namespace curtain::sim {

struct SimCounters {
  std::int64_t substeps = 0;            // substeps run since start (restarts do not reset it)
  std::int64_t sleeping_substeps = 0;   // of which the cloth slept
  std::uint64_t tears_total = 0;        // links torn since start, over all restarts
  std::int64_t restarts = 0;            // restart() calls
  std::uint64_t samples_applied = 0;    // positions (SampleKind::move) applied
  std::uint64_t samples_ended = 0;      // end samples applied: a source that left explicitly
  std::uint64_t samples_rejected = 0;   // source out of range or non-finite coordinates
  std::int64_t abandoned_substeps = 0;  // cut short by the abandon flag (a shutdown)
};

// Tears of one or more substeps, for events and the HUD.
struct TearTally {
  std::uint64_t count = 0;
  double sum_x = 0.0, sum_y = 0.0;
  void add(const StepOutput& o) {
    count += o.links_torn;
    sum_x += o.torn_sum_x;
    sum_y += o.torn_sum_y;
  }
  void add(const TearTally& t) {
    count += t.count;
    sum_x += t.sum_x;
    sum_y += t.sum_y;
  }
};

// True when going from `from` to `to` needs a new cloth (grid, spacing, pins, placement,
// or the world width the grid is centred in); every other change applies from the next
// substep on. The one rule: Simulation::set_def follows it, and the config schema's
// "changing it rebuilds the cloth" notes are derived from it.
bool rebuilds_cloth(const SimDef& from, const SimDef& to);

class Simulation {
 public:
  // `pointer_capacity` is the number of source slots the input may use.
  Simulation(const SimDef& def, std::size_t pointer_capacity);

  // Applies a new def. Returns true when the cloth had to be rebuilt (grid, spacing, pins
  // or placement changed); other changes apply from the next substep on.
  bool set_def(const SimDef& def);
  const SimDef& def() const { return def_; }
  // The vector target the step's kernels run on: def().step.simd resolved (simd.hpp).
  SimdTarget simd_target() const { return constants_.simd; }

  // A new number of source slots. Sim time, the cloth and the queued samples carry on;
  // every pointer ends and re-enters at its next sample (PointerSet::set_capacity).
  void set_pointer_capacity(std::size_t capacity);

  // Rebuilds the cloth at rest with the same def (the 'r' key, /curtain/reset).
  void restart();
  // Puts the cloth into `state`'s positions, previous positions and link flags (a cloth of
  // the same grid, e.g. another run's at this sim time: curtain sweep --horizon restarts
  // each setting from the reference). Its Verlet velocities, x - x_prev per substep of
  // `state_timestep_ns`, are rescaled to this sim's h. Sim time, pointers and queued
  // samples carry on. Returns false, changing nothing, when the grids differ.
  bool load_cloth_state(const Cloth& state, std::uint64_t state_links_torn, std::int64_t state_timestep_ns);
  // A new h, K and link solve from the next substep on (a level of adaptive quality): the
  // cloth carries over, its Verlet velocities (x - x_prev per substep) rescaled from the
  // old h to the new one as load_cloth_state rescales them, so it moves on at the same
  // speed. Sim time, sleep, pointers and queued samples carry on. Unlike set_def, which
  // keeps x - x_prev as it is (a change of sim.timestep_ms, bit for bit as before).
  void set_step(std::int64_t timestep_ns, int iterations, LinkSolve link_solve);
  void set_gravity_enabled(bool on);

  // Queues a sample; it takes effect at the first substep boundary at or after its time.
  // Non-finite coordinates are rejected here too, so nothing can reach the arrays.
  void push(const PointerSample& sample);
  // Runs one substep from time() to time() + h.
  void substep(Executor& executor);
  // A flag that, once true, cuts the current substep's relaxation short (StepContext::
  // abandon). The app points it at its stop request; null (the default) never abandons.
  void set_abandon_flag(const std::atomic<bool>* flag) { abandon_ = flag; }
  // Told as each part of every substep ends (StepContext::observer); null (the default)
  // tells nobody. The app times the stages with it (curtain sweep's stage costs).
  void set_stage_observer(StageObserver* observer) { observer_ = observer; }

  // Sim time of the next boundary, ns: the sum of the substeps run so far.
  std::int64_t time_ns() const { return time_ns_; }
  const Cloth& cloth() const { return cloth_; }
  // Links of the current cloth torn so far (exact; reset by restart and rebuilds).
  std::uint64_t links_torn() const { return links_torn_; }
  const PointerSet& pointers() const { return pointers_; }
  const SimCounters& counters() const { return counters_; }
  bool asleep() const { return asleep_; }
  // Tears since the last call (the app aggregates them per frame).
  TearTally take_tears();
  // Wakes a sleeping cloth (also done by pointers, restart and gravity).
  void wake();

 private:
  void apply_due_samples();

  SimDef def_;
  StepConstants constants_;
  Cloth cloth_;
  StepScratch scratch_;  // fitted to cloth_ whenever it is built
  PointerSet pointers_;
  std::deque<PointerSample> pending_;
  std::vector<PointerSegment> segments_;
  SimCounters counters_;
  TearTally tears_;
  std::int64_t time_ns_ = 0;
  std::uint64_t links_torn_ = 0;
  std::int64_t quiet_ns_ = 0;  // how long the cloth has been still
  bool asleep_ = false;
  const std::atomic<bool>* abandon_ = nullptr;
  StageObserver* observer_ = nullptr;
};

}  // namespace curtain::sim
