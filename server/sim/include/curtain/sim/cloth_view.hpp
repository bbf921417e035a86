// A snapshot of what is on screen, copied from the sim once per frame. The renderer reads
// only this, never the live arrays, so it can run while the sim steps.
#pragma once

#include <cstdint>
#include <vector>

#include "curtain/sim/simulation.hpp"

namespace curtain::sim {

struct PointerMarker {
  std::uint32_t source;  // slot in the source table
  float x, y;            // where it acts now, px
  PointerAction action;
};

struct ClothView {
  int columns = 0;
  int rows = 0;
  float world_width = 0.0f, world_height = 0.0f;
  std::vector<float> positions;  // x, y per particle, row-major
  // Rest spacing between neighbouring columns and rows, px (the rest grid is regular), so
  // a renderer can compare a cell's area with its rest area. 0 when there is one column
  // or row.
  float rest_dx = 0.0f, rest_dy = 0.0f;
  // Positions one substep earlier (same layout), filled only when `want_previous` is
  // set; with `alpha` (leftover time / h) a renderer may interpolate between them.
  std::vector<float> previous;
  float alpha = 1.0f;
  std::vector<std::uint32_t> links;                   // pairs of row-major particle indices: live links only
  std::vector<PointerMarker> pointers;                // active sources
  float influence_radius = 0.0f, tear_radius = 0.0f;  // px, for the markers
  std::int64_t sim_time_ns = 0;
  std::size_t links_total = 0;
  bool asleep = false;
};

// Fills `view` from `sim`, reusing its buffers. Cost grows with particles and live links.
void capture(const Simulation& sim, ClothView& view, bool want_previous = false);

}  // namespace curtain::sim
