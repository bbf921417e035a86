// What the step relies on and what a substep promises, as checkers that say what is
// wrong (empty when nothing). step.cpp runs them through CURTAIN_VALIDATE, so only builds
// with the sim's checks pay for them (assert.hpp); they are compiled into every build so
// the tests can hand them broken input directly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "curtain/sim/cloth.hpp"
#include "curtain/sim/executor.hpp"
#include "curtain/sim/pointer.hpp"
#include "curtain/sim/step.hpp"

namespace curtain::sim {

// What step() needs of its arguments: the particle and flag arrays as long as the grid
// says, the constants in the ranges the defs allow (K >= 1, a positive finite rest
// length, ...) and every segment a known action. O(segments).
std::string step_entry_problem(const Cloth& cloth, const StepContext& ctx);

// The segments PointerSet::advance wrote for a substep: finite (Simulation::push refuses
// samples that are not, and a caller's samples must be close enough for their motion to
// be a float: the input keeps them within a world size of the box), from a source slot
// below `capacity`, and acting (a gated-off pointer writes no segment). O(segments).
std::string segments_problem(std::span<const PointerSegment> segments, std::size_t capacity);

// What a substep is compared with, taken before it.
struct SubstepBefore {
  bool finite = false;             // every position, previous position and segment finite
  std::uint64_t pinned_state = 0;  // a hash of the bits of every pinned particle's four values

  static SubstepBefore of(const Cloth& cloth, std::span<const PointerSegment> segments);
};

// After a substep: the pinned particles kept their bits; and if everything was finite
// before, every position and previous position still is, and with bounds on every free
// particle lies inside the walls. O(particles).
std::string substep_problem(const SubstepBefore& before, const Cloth& cloth, const StepConstants& k);

// The run relax_set_rows solves for row r of `set` (row pair r of that parity for the
// vertical sets): links a0 + i to b0 + i with flags alive[i], i < n. Every index lies inside
// its array, the two ends' runs do not overlap, and the run starts at the set's first link
// of that row and holds all of them, in the layout Cloth::problem() checks. O(1).
std::string run_problem(const Cloth& cloth, LinkSet set, int r, std::size_t a0, std::size_t b0, const LinkFlag* alive,
                        int n);

// The parts split_range() gives `tasks` tasks cover [0, items) in order, each beginning
// where the one before ended. O(tasks).
std::string split_problem(int items, int tasks);

}  // namespace curtain::sim
