// The step's inner loops, once per vector target (kernels-inl.hpp holds their one
// source; kernels.cpp compiles it for every x86 or Arm target through Highway's
// foreach_target, kernels_scalar.cpp for one lane). step.cpp calls them through the
// table of the target its StepConstants name.
//
// Every kernel does, lane by lane, exactly the IEEE operations of the scalar rule written
// beside it, in the same order: add, subtract, multiply, divide, square root, compares
// and selects. Never a fused multiply-add (the build passes -ffp-contract=off and the
// code calls no MulAdd), never an approximate reciprocal or root, no change to the FPU's
// denormal mode. Where a value must not change (a pinned end, a particle inside the
// walls), the kernel selects the old value or skips the store, so it keeps its bits.
// Lanes past a run's end are never stored, nor loaded: a run's remainder goes through the
// same code in narrower vectors (or SVE's predicated ones).
#pragma once

#include <cstdint>

#include "curtain/sim/cloth.hpp"
#include "curtain/sim/pointer.hpp"
#include "curtain/sim/sim_def.hpp"

namespace curtain::sim {

// A pointer's segment for this substep, as the distance test uses it: from a along e,
// 1/|e|² (0 for a still pointer), the displacement it gives, and its reach, a box outside
// of which no particle can be within its radius (step.cpp, reach_of: the radius plus a
// slack far above rounding), which lets a kernel skip a vector before the distance.
struct SegmentGeometry {
  float ax, ay, ex, ey, inv_len2, disp_x, disp_y;
  float lo_x, hi_x, lo_y, hi_y;
};
// The geometry of `s` for a pointer of `radius` (step.cpp).
SegmentGeometry segment_geometry(const PointerSegment& s, float radius);

// A link the relaxation kernel broke in this run, until the caller has recorded it: any
// value but 0 and 1 would do; it never leaves the caller (relax_set_rows in step.cpp).
inline constexpr LinkFlag kJustTorn = -1.0f;

// One run of n independent links a[i]–b[i] (no particle appears twice in a run). aw and
// bw are the ends' inverse masses, unused by the unweighted kernels.
struct LinkRun {
  float* ax;
  float* ay;
  const float* aw;
  float* bx;
  float* by;
  const float* bw;
  LinkFlag* alive;
  int n;
};

// For the approximate kernels (LinkSolve::approximate) rest and tear_distance hold the
// squares of the rest length and of the tear distance, rest·rest and t·t in float.
struct RelaxConstants {
  float rest, stiffness, tear_distance;
};

// The particle arrays a range kernel works on, storage order.
struct ParticleArrays {
  float* x;
  float* y;
  float* prev_x;
  float* prev_y;
  const float* inv_mass;
};

struct IntegrateConstants {
  float damping_factor, gravity_h2, sleep_motion;
};

struct Walls {
  float lo_x, hi_x, lo_y, hi_y;
};

struct Kernels {
  SimdTarget target;
  // Position Verlet over particles [begin, end); pinned ones (inverse mass 0) keep their
  // bits. Returns how many free ones moved more than sleep_motion on an axis in the
  // previous substep (NaN counts as moving).
  std::uint32_t (*integrate)(const ParticleArrays& p, int begin, int end, const IntegrateConstants& k);
  // Corrects every live link of the run towards the rest length, split by inverse mass
  // (weighted) or evenly (unweighted: both ends free). The tear variants first break each
  // live link longer than tear_distance (its flag becomes kJustTorn, and it is not
  // corrected) and return whether any broke; the others return false.
  bool (*relax)(const LinkRun& run, const RelaxConstants& k);
  bool (*relax_weighted)(const LinkRun& run, const RelaxConstants& k);
  bool (*relax_tear)(const LinkRun& run, const RelaxConstants& k);
  bool (*relax_tear_weighted)(const LinkRun& run, const RelaxConstants& k);
  // The same four with LinkSolve::approximate: no square root. With l² = dx² + dy² the
  // tear test is l² > t² and the factor (r² - l²) / ((l² + r²)·(wa + wb))·stiffness; a
  // link of length 0 is skipped as in the exact rule.
  bool (*relax_approximate)(const LinkRun& run, const RelaxConstants& k);
  bool (*relax_approximate_weighted)(const LinkRun& run, const RelaxConstants& k);
  bool (*relax_approximate_tear)(const LinkRun& run, const RelaxConstants& k);
  bool (*relax_approximate_tear_weighted)(const LinkRun& run, const RelaxConstants& k);
  // Reflects free particles of [begin, end) outside the walls back inside, then clamps;
  // stores only those that were outside.
  void (*bounds)(const ParticleArrays& p, int begin, int end, const Walls& walls);
  // The original profile: free particles with distance² < radius2 to the segment take
  // its displacement as their velocity (prev = position - displacement).
  void (*influence)(const ParticleArrays& p, int begin, int end, const SegmentGeometry& g, float radius2);
  // The smooth profile: velocity drawn towards the displacement by (1 - d²/r²)²·follow.
  void (*influence_smooth)(const ParticleArrays& p, int begin, int end, const SegmentGeometry& g, float radius2,
                           float follow);
  // hit[i] = 1 where distance² < radius2, else 0, for i in [begin, end).
  void (*mark_tear_hits)(const float* x, const float* y, std::uint8_t* hit, int begin, int end,
                         const SegmentGeometry& g, float radius2);
};

// The kernels of `target`, which must be a built target (not automatic).
const Kernels& kernels_for(SimdTarget target);
// True when this binary holds kernels for `target` (kernels.cpp knows which it compiled).
bool kernels_built(SimdTarget target);

// The one-lane table (kernels_scalar.cpp).
const Kernels& scalar_kernels();

}  // namespace curtain::sim
