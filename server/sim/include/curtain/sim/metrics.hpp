// Read-only measurements of a cloth, all in logical row-major order and computed serially,
// so they are identical whatever layout, build type or thread count produced the state.
#pragma once

#include <array>
#include <cstdint>

#include "curtain/sim/cloth.hpp"

namespace curtain::sim {

// 64-bit hash of the state, bitwise: for every particle in row-major order its x, y,
// prev_x and prev_y as IEEE bits, then every link's alive flag (horizontal links
// row-major, then vertical links row-major).
std::uint64_t state_hash(const Cloth& cloth);

struct ClothMetrics {
  std::size_t particles = 0;
  std::size_t pinned = 0;
  std::size_t links_total = 0;
  std::size_t links_alive = 0;
  bool finite = true;              // every position and previous position is finite
  std::array<double, 4> bbox{};    // min x, min y, max x, max y of all particles, px
  double max_strain = 0.0;         // max |d - rest| / rest over live links
  double rms_strain = 0.0;         // sqrt(mean(strain²)) over live links
  double mean_displacement = 0.0;  // mean |position - rest position|, px
};

ClothMetrics measure(const Cloth& cloth);

}  // namespace curtain::sim
