#include "render/software_raster.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "render/framing.hpp"
#include "render/link_segments.hpp"
#include "render/window.hpp"

namespace curtain::render {
namespace {

// Pixel access clipped to a rectangle (the world box): the bars stay background.
class Canvas {
 public:
  Canvas(RgbImage& image, const Letterbox& clip) : image_(image), clip_(clip) {}

  void plot(int x, int y, Rgb colour) {
    if (x < clip_.left || y < clip_.top || x >= clip_.left + clip_.width || y >= clip_.top + clip_.height) return;
    std::uint8_t* p = &image_.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image_.width) +
                                      static_cast<std::size_t>(x)) * 3];
    p[0] = colour.r;
    p[1] = colour.g;
    p[2] = colour.b;
  }

  // A brush of `size` × `size` px centred on (x, y), for lines wider than 1 px.
  void stamp(int x, int y, int size, Rgb colour) {
    if (size <= 1) return plot(x, y, colour);
    const int lo = -(size - 1) / 2;
    for (int dy = lo; dy < lo + size; ++dy)
      for (int dx = lo; dx < lo + size; ++dx) plot(x + dx, y + dy, colour);
  }

 private:
  RgbImage& image_;
  Letterbox clip_;
};

// Liang–Barsky: clips the segment to [x_min, x_max] × [y_min, y_max] in place. Returns
// false when nothing is left. Clipping first keeps a particle far outside the box (bounds
// off, a cloth falling for minutes) from costing a million Bresenham steps.
bool clip_segment(float& x0, float& y0, float& x1, float& y1, float x_min, float y_min, float x_max, float y_max) {
  const float dx = x1 - x0, dy = y1 - y0;
  float t0 = 0.0f, t1 = 1.0f;
  const float p[4] = {-dx, dx, -dy, dy};
  const float q[4] = {x0 - x_min, x_max - x0, y0 - y_min, y_max - y0};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0f) {
      if (q[i] < 0.0f) return false;  // parallel to this edge and outside it
      continue;
    }
    const float t = q[i] / p[i];
    if (p[i] < 0.0f) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const float ox = x0, oy = y0;
  x0 = ox + t0 * dx;
  y0 = oy + t0 * dy;
  x1 = ox + t1 * dx;
  y1 = oy + t1 * dy;
  return true;
}

// Bresenham between the pixels containing the two ends (both ends drawn).
void draw_line(Canvas& canvas, float fx0, float fy0, float fx1, float fy1, int brush, Rgb colour) {
  int x0 = static_cast<int>(std::floor(fx0)), y0 = static_cast<int>(std::floor(fy0));
  const int x1 = static_cast<int>(std::floor(fx1)), y1 = static_cast<int>(std::floor(fy1));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    canvas.stamp(x0, y0, brush, colour);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void draw_marker(Canvas& canvas, float cx, float cy, float ring_px, Rgb colour) {
  // Ring: one sample per pixel of circumference is enough for a 1 px outline.
  const int samples = std::max(8, static_cast<int>(std::ceil(2.0f * std::numbers::pi_v<float> * ring_px)));
  for (int i = 0; i < samples; ++i) {
    const float angle = 2.0f * std::numbers::pi_v<float> * static_cast<float>(i) / static_cast<float>(samples);
    canvas.plot(static_cast<int>(std::floor(cx + ring_px * std::cos(angle))),
                static_cast<int>(std::floor(cy + ring_px * std::sin(angle))), colour);
  }
  // Dot: the pixels whose centres lie within the dot radius.
  const int reach = static_cast<int>(std::ceil(kMarkerDotRadiusPx));
  const int px = static_cast<int>(std::floor(cx)), py = static_cast<int>(std::floor(cy));
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const float ddx = static_cast<float>(px + dx) + 0.5f - cx, ddy = static_cast<float>(py + dy) + 0.5f - cy;
      if (ddx * ddx + ddy * ddy <= kMarkerDotRadiusPx * kMarkerDotRadiusPx) canvas.plot(px + dx, py + dy, colour);
    }
  }
}

}  // namespace

RgbImage rasterise(const sim::ClothView& view, const Style& style, int width, int height) {
  RgbImage image;
  image.width = std::max(width, 0);
  image.height = std::max(height, 0);
  image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  for (std::size_t i = 0; i < image.pixels.size(); i += 3) {
    image.pixels[i] = style.background.r;
    image.pixels[i + 1] = style.background.g;
    image.pixels[i + 2] = style.background.b;
  }

  const Letterbox box = Letterbox::fit(view.world_width, view.world_height, image.width, image.height);
  if (box.empty()) return image;
  Canvas canvas(image, box);

  std::vector<float> segments;
  build_link_segments(view, style.interpolate, segments);
  const int brush = std::max(1, static_cast<int>(std::lround(style.line_width)));
  // Clip a little outside the box so a brush centred just outside still paints its edge.
  const float pad = static_cast<float>(brush);
  const float x_min = static_cast<float>(box.left) - pad, y_min = static_cast<float>(box.top) - pad;
  const float x_max = static_cast<float>(box.left + box.width) + pad;
  const float y_max = static_cast<float>(box.top + box.height) + pad;
  for (std::size_t i = 0; i + 3 < segments.size(); i += 4) {
    float x0 = box.to_pixel_x(segments[i]), y0 = box.to_pixel_y(segments[i + 1]);
    float x1 = box.to_pixel_x(segments[i + 2]), y1 = box.to_pixel_y(segments[i + 3]);
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) continue;
    if (!clip_segment(x0, y0, x1, y1, x_min, y_min, x_max, y_max)) continue;
    draw_line(canvas, x0, y0, x1, y1, brush, style.line);
  }

  if (style.markers) {
    const float diagonal = std::hypot(static_cast<float>(image.width), static_cast<float>(image.height));
    for (const sim::PointerMarker& marker : view.pointers) {
      const MarkerLook look = marker_look(marker.action, view.influence_radius, view.tear_radius);
      const float cx = box.to_pixel_x(marker.x), cy = box.to_pixel_y(marker.y);
      if (!std::isfinite(cx) || !std::isfinite(cy)) continue;
      // A ring larger than the whole image would be invisible anyway; bound the work.
      const float ring = std::clamp(look.radius_world * box.scale_x(), kMarkerMinRingPx, diagonal);
      draw_marker(canvas, cx, cy, ring, look.colour);
    }
  }
  return image;
}

bool write_headless_png(const sim::ClothView& view, const RenderDef& def, int width, int height,
                        const std::string& png_path, std::string& error) {
  if (width <= 0 || height <= 0) {
    error = "headless screenshot size must be positive, got " + std::to_string(width) + "x" + std::to_string(height);
    return false;
  }
  return write_png(rasterise(view, resolve_style(def), width, height), png_path, error);
}

}  // namespace curtain::render
