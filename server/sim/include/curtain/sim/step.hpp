// One substep of the cloth. The stages and their order are listed in step.cpp.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "curtain/sim/cloth.hpp"
#include "curtain/sim/executor.hpp"
#include "curtain/sim/pointer.hpp"
#include "curtain/sim/sim_def.hpp"

namespace curtain::sim {

struct Kernels;  // kernels.hpp

// Per-substep constants derived from the def once, at setup, not in the hot loop.
struct StepConstants {
  int iterations;
  float damping_factor;  // exp(-damping·h): velocity kept per substep
  float gravity_h2;      // gravity gain per substep, px (g·h² undamped), 0 when gravity is off
  float rest;            // link rest length, px
  float stiffness;
  bool tear;             // tear test enabled
  float tear_distance;   // px
  LinkSolve link_solve;  // sim.link_solve
  float rest2;           // rest·rest, px², for the approximate solve
  float tear_distance2;  // tear_distance·tear_distance, px² (inf when that overflows)
  bool bounds;
  float lo_x, hi_x, lo_y, hi_y;  // reflecting walls, px
  float influence_radius2;       // px²
  float tear_radius2;            // px²
  float influence_radius;        // px, for the pointer stage's row bound
  float tear_radius;             // px
  bool smooth_influence;         // pointer.profile is smooth
  float smooth_follow;           // 1 - exp(-h/τ): the smooth profile's fraction on the path
  float sleep_motion;            // px per substep under which a particle counts as still
  SimdTarget simd;               // the target the kernels run on: def.step.simd resolved
  const Kernels* kernels;        // that target's kernels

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

// What the step keeps from one substep to the next so the pointer stage visits only what
// a pointer can reach: bounding boxes of the particles as the last stage left them (the
// pointer stage runs first and moves no position, so they hold exactly the positions it
// tests), and a per-particle scratch mask for tearing pointers. Owned by the caller with
// the cloth (Simulation keeps one); the step sizes nothing and allocates nothing.
// Whoever writes positions outside step() must call invalidate(); a stale scratch is
// measured again, and one fitted to another cloth is not used (the full scan runs).
//
// Boxes come in two levels. A cell is kBandRows rows × 2·kCellSlots columns: kCellSlots
// even-column slots of each row and the odd-column slots beside them, so a cell is a
// compact patch of cloth even when rows wave or fold. A band is a row of cells (kBandRows
// rows), with the union of their boxes, tested first.
struct StepScratch {
  static constexpr int kBandRows = 4;
  static constexpr int kCellSlots = 16;
  // Holds every particle of its cell (a row's last cell may also hold a few of the cell
  // before), px. NaN positions are left out, so a box of only NaN has min > max and
  // meets no pointer.
  struct Box {
    float min_x, max_x, min_y, max_y;
  };

  static int bands_of(const Cloth& cloth) { return (cloth.rows() + kBandRows - 1) / kBandRows; }
  // Cells per band: the even slots (the larger half) in runs of kCellSlots.
  static int cells_per_band(const Cloth& cloth) { return (cloth.even_count() + kCellSlots - 1) / kCellSlots; }

  // Sizes the scratch for `cloth` and marks the boxes stale.
  void fit(const Cloth& cloth);
  void invalidate() { boxes_valid = false; }
  bool fits(const Cloth& cloth) const {
    return bands.size() == static_cast<std::size_t>(bands_of(cloth)) &&
           cells.size() == bands.size() * static_cast<std::size_t>(cells_per_band(cloth)) &&
           hit.size() == cloth.particle_count();
  }

  std::vector<Box> bands;  // per band
  std::vector<Box> cells;  // band-major: cell g of band b at b · cells_per_band + g
  bool boxes_valid = false;
  // Set by a pointer stage that had pointers: the bounds stage then keeps the boxes for
  // the next substep (hands stay a while). Without pointers it keeps none, so an idle
  // cloth pays nothing and the first substep with a pointer measures them.
  bool pointers_seen = false;
  // 1 where the tearing pointer being applied hit; all 0 between pointers.
  std::vector<std::uint8_t> hit;
};

// The parts of a substep a per-stage cost is reported for. The tear test has no stage
// of its own: it is done in the first relaxation pass, so that pass is marked apart.
enum class StageMark : std::uint8_t {
  begin,  // the step starts (before it: the caller's input handling, sample queues)
  pointers,
  integrate,
  first_pass,    // relaxation pass 1, with the tear test when tearing is on
  other_passes,  // relaxation passes 2..K
  bounds,
};
inline constexpr int kStageMarks = 6;

// Told when each part of a substep ends, so a caller with a clock can time them (the sim
// has none). Costs a virtual call per part; normal runs pass none.
class StageObserver {
 public:
  virtual ~StageObserver() = default;
  virtual void stage_done(StageMark mark) = 0;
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
  // Null: every pointer tests every particle (the reference the bounded stage is tested
  // against bit for bit). Set: the pointer stage tests only the cells whose box meets a
  // pointer's reach, and the bounds stage keeps the boxes. Same bits either way.
  StepScratch* scratch = nullptr;
  // When set, told as each part of the substep ends (per-stage timing: curtain sweep).
  StageObserver* observer = nullptr;
};

// Runs every stage of one substep on `cloth`, in order (see step.cpp).
StepOutput step(Cloth& cloth, const StepContext& context);

// The stages one by one, for benchmarks and tests; step() is exactly these in order.
namespace stages {
void pointers(Cloth& cloth, const StepContext& context, StepOutput& out);
void integrate(Cloth& cloth, const StepContext& context, StepOutput& out);
void relax(Cloth& cloth, const StepContext& context, StepOutput& out);
// Also refreshes context.scratch's boxes when there is one and this substep had
// pointers (else marks them stale: the next pointer stage measures them itself).
void bounds(Cloth& cloth, const StepContext& context);
}  // namespace stages

}  // namespace curtain::sim
