// The CPU rasteriser behind `--headless --screenshot`: the window's picture (background,
// letterboxed live links, pointer markers; no HUD text) without any GL. Deterministic:
// integer pixel stepping only, no anti-aliasing, no threads.
#pragma once

#include "render/png_file.hpp"
#include "render/style.hpp"
#include "server/sim/cloth_view.hpp"

namespace curtain::render {

// Draws `view` into a `width` × `height` image, framed as the window frames it. Lines are
// Bresenham lines (a square brush of round(line_width) px when wider than 1), clipped to
// the world box like the GL viewport clips them. Markers: 1 px rings and a dot.
RgbImage rasterise(const sim::ClothView& view, const Style& style, int width, int height);

}  // namespace curtain::render
