// The one place that turns a ClothView into what gets drawn: a line segment per live link,
// in world px. Both the GL renderer (as its VBO) and the CPU rasteriser draw exactly this.
#pragma once

#include <vector>

#include "curtain/sim/cloth_view.hpp"

namespace curtain::render {

// Replaces `out` with x0, y0, x1, y1 per live link of `view` (4 floats per link), so the
// cost grows with live links only. With `interpolate` and `view.previous` filled, each
// end is drawn at previous + (positions - previous) * alpha. Only reads the view.
// Links naming a particle outside the view are skipped rather than read out of bounds.
void build_link_segments(const sim::ClothView& view, bool interpolate, std::vector<float>& out);

}  // namespace curtain::render
