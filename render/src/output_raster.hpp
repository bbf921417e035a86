// The outputs of a projection-mapped curtain on the CPU, for `--headless --screenshot`:
// each output's part of the world drawn by the same rasteriser as the letterboxed picture
// into an image of the output's size, then resampled through the warp's mesh (warp.hpp)
// with the edge blend, gain and black lift applied, as the window's GL pass does.
#pragma once

#include <span>
#include <string>

#include "curtain/render/image_file.hpp"
#include "curtain/render/png_file.hpp"
#include "curtain/render/render_def.hpp"
#include "curtain/render/warp.hpp"
#include "curtain/sim/cloth_view.hpp"

namespace curtain::render {

// `view` with the world rectangle `world` stretched over a `width` × `height` world, so the
// letterboxing rasteriser draws exactly that rectangle edge to edge.
sim::ClothView output_view(const sim::ClothView& view, const Rect2& world, int width, int height);
// The part of `backdrop` under `world` (of a world_w × world_h box), resampled bilinearly
// to `width` × `height`, as GL samples the backdrop's texture under that rectangle.
RgbImage crop_backdrop(const RgbImage& backdrop, const Rect2& world, double world_w, double world_h, int width,
                       int height);
// `picture` (the output's world rectangle, the output's size) resampled through the mesh
// onto black, each pixel sampled at its centre (GL_LINEAR, clamped) and blended.
RgbImage warp_picture(const RgbImage& picture, const Warp& warp, const WarpMesh& mesh, const EdgeBlend& blend);
// "shot.png" for one output; "shot.0.png", "shot.1.png", ... for several.
std::string output_png_path(const std::string& path, std::size_t index, std::size_t count);
// Every output of `def` as PNG files named by output_png_path.
bool write_output_pngs(const sim::ClothView& view, const RenderDef& def, const std::string& png_path,
                       std::string& error, std::span<const DecodedImage> ready);

}  // namespace curtain::render
