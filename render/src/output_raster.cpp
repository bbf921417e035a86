#include "output_raster.hpp"

#include <algorithm>
#include <cmath>

#include "curtain/render/cloth_images.hpp"
#include "software_raster.hpp"
#include "style.hpp"

namespace curtain::render {
namespace {

// GL_LINEAR with GL_CLAMP_TO_EDGE at texel coordinates (x, y) (texel centres at k + 0.5).
void sample(const RgbImage& image, double x, double y, double out[3]) {
  const double tx = x - 0.5, ty = y - 0.5;
  const double fx = std::floor(tx), fy = std::floor(ty);
  const double wx = tx - fx, wy = ty - fy;
  auto clamp_to = [](double f, int size) { return static_cast<std::size_t>(std::clamp(f, 0.0, size - 1.0)); };
  const std::size_t x0 = clamp_to(fx, image.width), x1 = clamp_to(fx + 1, image.width);
  const std::size_t y0 = clamp_to(fy, image.height), y1 = clamp_to(fy + 1, image.height);
  const auto w = static_cast<std::size_t>(image.width);
  const std::uint8_t* p00 = &image.pixels[(y0 * w + x0) * 3];
  const std::uint8_t* p10 = &image.pixels[(y0 * w + x1) * 3];
  const std::uint8_t* p01 = &image.pixels[(y1 * w + x0) * 3];
  const std::uint8_t* p11 = &image.pixels[(y1 * w + x1) * 3];
  for (int k = 0; k < 3; ++k) {
    const double top = p00[k] + (p10[k] - p00[k]) * wx, bottom = p01[k] + (p11[k] - p01[k]) * wx;
    out[k] = (top + (bottom - top) * wy) / 255.0;
  }
}

struct MeshVertex {
  double x, y, u, v;
};

// Fills one triangle: every pixel whose centre is inside or on an edge (so neighbouring
// triangles leave no gap; a pixel on a shared edge is written twice with the same value).
void fill(RgbImage& out, const RgbImage& picture, const EdgeBlend& blend, const MeshVertex& a, const MeshVertex& b,
          const MeshVertex& c) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (!(std::fabs(area) > 1e-12)) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
  const int x1 = std::min(out.width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
  const int y1 = std::min(out.height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
  constexpr double kOnEdge = -1e-9;
  const bool blended = blend.changes_color();
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      const double wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
      const double wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
      const double wc = 1.0 - wa - wb;
      if (wa < kOnEdge || wb < kOnEdge || wc < kOnEdge) continue;
      const double u = wa * a.u + wb * b.u + wc * c.u, v = wa * a.v + wb * b.v + wc * c.v;
      double rgb[3];
      sample(picture, u * picture.width, v * picture.height, rgb);
      std::uint8_t* p = &out.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) +
                                     static_cast<std::size_t>(x)) *
                                    3];
      const double f = blended ? blend.factor(u, v) : 1.0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double value = blended ? blend.apply_factor(rgb[k], k, f) : rgb[k];
        p[k] = static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 1.0) * 255.0));
      }
    }
  }
}

}  // namespace

sim::ClothView output_view(const sim::ClothView& view, const Rect2& world, int width, int height) {
  sim::ClothView out = view;
  const auto sx = static_cast<float>(width / world.w), sy = static_cast<float>(height / world.h);
  const auto ox = static_cast<float>(world.x), oy = static_cast<float>(world.y);
  auto move = [&](std::vector<float>& xy) {
    for (std::size_t i = 0; i + 1 < xy.size(); i += 2) {
      xy[i] = (xy[i] - ox) * sx;
      xy[i + 1] = (xy[i + 1] - oy) * sy;
    }
  };
  move(out.positions);
  move(out.previous);
  for (sim::PointerMarker& m : out.pointers) {
    m.x = (m.x - ox) * sx;
    m.y = (m.y - oy) * sy;
  }
  out.world_width = static_cast<float>(width);
  out.world_height = static_cast<float>(height);
  out.rest_dx *= sx;
  out.rest_dy *= sy;
  out.influence_radius *= sx;
  out.tear_radius *= sx;
  return out;
}

RgbImage crop_backdrop(const RgbImage& backdrop, const Rect2& world, double world_w, double world_h, int width,
                       int height) {
  RgbImage out;
  out.width = width;
  out.height = height;
  out.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  const double texels_x = backdrop.width / world_w, texels_y = backdrop.height / world_h;
  for (int y = 0; y < height; ++y) {
    const double ty = (world.y + (y + 0.5) * world.h / height) * texels_y;
    for (int x = 0; x < width; ++x) {
      const double tx = (world.x + (x + 0.5) * world.w / width) * texels_x;
      double rgb[3];
      sample(backdrop, tx, ty, rgb);
      std::uint8_t* p =
          &out.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                      3];
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(rgb[k] * 255.0));
    }
  }
  return out;
}

RgbImage warp_picture(const RgbImage& picture, const Warp& warp, const WarpMesh& mesh, const EdgeBlend& blend) {
  RgbImage out;
  out.width = warp.width;
  out.height = warp.height;
  out.pixels.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3, 0);
  const std::vector<float>& v = mesh.vertices;
  auto vertex = [&](std::size_t i) { return MeshVertex{v[i], v[i + 1], v[i + 2], v[i + 3]}; };
  for (std::size_t t = 0; t + 12 <= v.size(); t += 12)
    fill(out, picture, blend, vertex(t), vertex(t + 4), vertex(t + 8));
  return out;
}

std::string output_png_path(const std::string& path, std::size_t index, std::size_t count) {
  if (count <= 1) return path;
  std::string n = std::to_string(index);
  n.insert(n.begin(), '.');
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + n;
  return path.substr(0, dot) + n + path.substr(dot);
}

bool write_output_pngs(const sim::ClothView& view, const RenderDef& def, const std::string& png_path,
                       std::string& error, std::span<const DecodedImage> ready) {
  ClothImages images;
  if (!images.load(def, ImageLimits::of(def), error, ready)) return false;
  const Style style = resolve_style(def);
  const std::vector<EdgeBlend> blends = edge_blends(def.outputs, view.world_width, view.world_height);
  for (std::size_t i = 0; i < def.outputs.size(); ++i) {
    const OutputDef& output = def.outputs[i];
    const int w = static_cast<int>(output.size[0]), h = static_cast<int>(output.size[1]);
    const std::optional<Warp> warp = resolve_warp(output, view.world_width, view.world_height, w, h, error);
    if (!warp) {
      error = "render.output." + std::to_string(i) + ": " + error;
      return false;
    }
    RgbImage backdrop;
    if (const RgbImage* b = images.backdrop.image()) {
      backdrop = crop_backdrop(*b, warp->world, view.world_width, view.world_height, w, h);
    }
    const RgbImage picture = rasterise(output_view(view, warp->world, w, h), style, w, h, images.texture.image(),
                                       backdrop.width > 0 ? &backdrop : nullptr);
    const RgbImage warped = warp_picture(picture, *warp, build_warp_mesh(*warp), blends[i]);
    if (!write_png(warped, output_png_path(png_path, i, def.outputs.size()), error)) return false;
  }
  return true;
}

}  // namespace curtain::render
