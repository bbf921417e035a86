// The CPU rasteriser behind `--headless --screenshot`: the window's picture (background,
// letterboxed live links, pointer markers; no HUD text) without any GL. Deterministic:
// integer pixel stepping only, no anti-aliasing, no threads.
#pragma once

#include "curtain/render/png_file.hpp"
#include "curtain/sim/cloth_view.hpp"
#include "style.hpp"

namespace curtain::render {

// Draws `view` into a `width` × `height` image, framed as the window frames it. Lines are
// Bresenham lines (a square brush of round(line_width) px when wider than 1), clipped to
// the world box like the GL viewport clips them. Markers: 1 px rings and a dot.
// The "shaded" and "textured" styles fill cloth_mesh.hpp's triangles as GL does: pixel
// centres, the top-left rule, 8 bits of sub-pixel precision, the texture sampled bilinearly
// with clamped edges (GL_LINEAR). `texture` is used by "textured" (without it, the front
// color), `backdrop` (any style) is stretched over the world box behind the cloth.
RgbImage rasterise(const sim::ClothView& view, const Style& style, int width, int height,
                   const RgbImage* texture = nullptr, const RgbImage* backdrop = nullptr);

}  // namespace curtain::render
