// One substep of the cloth. The stages and their order are listed in step.cpp.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "server/sim/cloth.hpp"
#include "server/sim/defs.hpp"
#include "server/sim/executor.hpp"
#include "server/sim/pointer.hpp"

namespace curtain::sim {

// Per-substep constants derived from the def once, at setup, not in the hot loop.
struct StepConstants {
  int iterations;
  float damping_factor;  // exp(-damping·h): velocity kept per substep
  float gravity_h2;      // gravity gain per substep, px (g·h² undamped), 0 when gravity is off
  float rest;            // link rest length, px
  float stiffness;
  bool tear;              // tear test enabled
  float tear_distance;    // px
  bool bounds;
  float lo_x, hi_x, lo_y, hi_y;  // reflecting walls, px
  float influence_radius2;       // px²
  float tear_radius2;            // px²
  float sleep_motion;            // px per substep under which a particle counts as still

  static StepConstants from(const SimDef& def);
};

// What a substep did. Summed over tasks in integers, so it is exact for any thread count.
struct StepOutput {
  std::uint64_t links_torn = 0;  // by stretching or by a tearing pointer
  double torn_sum_x = 0.0;       // sum of the torn links' midpoints (for tear events)
  double torn_sum_y = 0.0;
  // Free particles that moved more than sleep_motion on an axis over the previous
  // substep (NaN counts as moving). 0 means the cloth was still.
  std::uint64_t moving_particles = 0;
  // The abandon flag was seen: some relaxation passes were skipped (see StepContext).
  bool abandoned = false;
};

struct StepContext {
  const StepConstants& constants;
  std::span<const PointerSegment> pointers;
  Executor& executor;
  // When set and true, the relaxation passes still to come are skipped; bounds still
  // run, so the cloth stays finite and inside the box. The app sets it on SIGTERM: one
  // substep of a 4096×4096 cloth at K = 1000 takes about 30 s, a pass about 30 ms.
  // Read only between passes, so the passes that do run give the usual bits.
  const std::atomic<bool>* abandon = nullptr;
};

// Runs every stage of one substep on `cloth`, in order (see step.cpp).
StepOutput step(Cloth& cloth, const StepContext& context);

// The stages one by one, for benchmarks and tests; step() is exactly these in order.
namespace stages {
void pointers(Cloth& cloth, const StepContext& context, StepOutput& out);
void integrate(Cloth& cloth, const StepContext& context, StepOutput& out);
void relax(Cloth& cloth, const StepContext& context, StepOutput& out);
void bounds(Cloth& cloth, const StepContext& context);
}  // namespace stages

}  // namespace curtain::sim
