#include "software_raster.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "cloth_mesh.hpp"
#include "curtain/render/cloth_images.hpp"
#include "curtain/render/window.hpp"
#include "framing.hpp"
#include "link_segments.hpp"
#include "output_raster.hpp"

namespace curtain::render {
namespace {

// Pixel access clipped to a rectangle (the world box): the bars stay background.
class Canvas {
 public:
  Canvas(RgbImage& image, const Letterbox& clip) : image_(image), clip_(clip) {}

  void plot(int x, int y, Rgb8 color) {
    if (x < clip_.left || y < clip_.top || x >= clip_.left + clip_.width || y >= clip_.top + clip_.height) return;
    std::uint8_t* p = &image_.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image_.width) +
                                      static_cast<std::size_t>(x)) *
                                     3];
    p[0] = color.r;
    p[1] = color.g;
    p[2] = color.b;
  }

  // A brush of `size` × `size` px centred on (x, y), for lines wider than 1 px.
  void stamp(int x, int y, int size, Rgb8 color) {
    if (size <= 1) return plot(x, y, color);
    const int lo = -(size - 1) / 2;
    for (int dy = lo; dy < lo + size; ++dy)
      for (int dx = lo; dx < lo + size; ++dx) plot(x + dx, y + dy, color);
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
    if (p[i] < 0.0f)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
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
void draw_line(Canvas& canvas, float fx0, float fy0, float fx1, float fy1, int brush, Rgb8 color) {
  int x0 = static_cast<int>(std::floor(fx0)), y0 = static_cast<int>(std::floor(fy0));
  const int x1 = static_cast<int>(std::floor(fx1)), y1 = static_cast<int>(std::floor(fy1));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    canvas.stamp(x0, y0, brush, color);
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

void draw_marker(Canvas& canvas, float cx, float cy, float ring_px, Rgb8 color) {
  // Ring: one sample per pixel of circumference is enough for a 1 px outline.
  const int samples = std::max(8, static_cast<int>(std::ceil(2.0f * std::numbers::pi_v<float> * ring_px)));
  for (int i = 0; i < samples; ++i) {
    const float angle = 2.0f * std::numbers::pi_v<float> * static_cast<float>(i) / static_cast<float>(samples);
    canvas.plot(static_cast<int>(std::floor(cx + ring_px * std::cos(angle))),
                static_cast<int>(std::floor(cy + ring_px * std::sin(angle))), color);
  }
  // Dot: the pixels whose centres lie within the dot radius.
  const int reach = static_cast<int>(std::ceil(kMarkerDotRadiusPx));
  const int px = static_cast<int>(std::floor(cx)), py = static_cast<int>(std::floor(cy));
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const float ddx = static_cast<float>(px + dx) + 0.5f - cx, ddy = static_cast<float>(py + dy) + 0.5f - cy;
      if (ddx * ddx + ddy * ddy <= kMarkerDotRadiusPx * kMarkerDotRadiusPx) canvas.plot(px + dx, py + dy, color);
    }
  }
}

// Where GL_LINEAR with GL_CLAMP_TO_EDGE samples along one axis of `size` texels at
// texture coordinate t: the two texels and the weight of the second.
struct Tap {
  std::size_t i0 = 0, i1 = 0;
  float weight = 0.0f;
};
Tap tap(float t, int size) {
  const float texel = t * static_cast<float>(size) - 0.5f;
  const float f0 = std::floor(texel);
  auto clamp_to = [size](float f) {
    return static_cast<std::size_t>(std::clamp(f, 0.0f, static_cast<float>(size - 1)));
  };
  return Tap{clamp_to(f0), clamp_to(f0 + 1.0f), texel - f0};
}

Color sample_taps(const RgbImage& image, const Tap& x, const Tap& y) {
  const std::size_t w = static_cast<std::size_t>(image.width);
  const std::uint8_t* p00 = &image.pixels[(y.i0 * w + x.i0) * 3];
  const std::uint8_t* p10 = &image.pixels[(y.i0 * w + x.i1) * 3];
  const std::uint8_t* p01 = &image.pixels[(y.i1 * w + x.i0) * 3];
  const std::uint8_t* p11 = &image.pixels[(y.i1 * w + x.i1) * 3];
  float c[3];
  for (int k = 0; k < 3; ++k) {
    const float top = static_cast<float>(p00[k]) + (static_cast<float>(p10[k]) - static_cast<float>(p00[k])) * x.weight;
    const float bottom =
        static_cast<float>(p01[k]) + (static_cast<float>(p11[k]) - static_cast<float>(p01[k])) * x.weight;
    c[k] = (top + (bottom - top) * y.weight) / 255.0f;
  }
  return Color{c[0], c[1], c[2]};
}

// GL_LINEAR with GL_CLAMP_TO_EDGE at texture coordinates (u, v), 0..1 per channel.
Color sample_bilinear(const RgbImage& image, float u, float v) {
  return sample_taps(image, tap(u, image.width), tap(v, image.height));
}

void put(RgbImage& image, int x, int y, Color c) {
  std::uint8_t* p =
      &image
           .pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) *
                   3];
  const Rgb8 bytes = to_rgb8(c);
  p[0] = bytes.r;
  p[1] = bytes.g;
  p[2] = bytes.b;
}

// The backdrop stretched over the world box, sampled at pixel centres like GL's quad.
// Every pixel of a column samples at the same u (and of a row at the same v), so the taps
// are worked out once per column.
void draw_backdrop(RgbImage& image, const Letterbox& box, const RgbImage& backdrop) {
  std::vector<Tap> columns(static_cast<std::size_t>(box.width));
  for (int x = 0; x < box.width; ++x) {
    columns[static_cast<std::size_t>(x)] =
        tap((static_cast<float>(x) + 0.5f) / static_cast<float>(box.width), backdrop.width);
  }
  for (int y = 0; y < box.height; ++y) {
    const Tap row = tap((static_cast<float>(y) + 0.5f) / static_cast<float>(box.height), backdrop.height);
    for (int x = 0; x < box.width; ++x) {
      put(image, box.left + x, box.top + y, sample_taps(backdrop, columns[static_cast<std::size_t>(x)], row));
    }
  }
}

// Fixed point with 8 fractional bits, as GL rasterisers snap vertices.
constexpr float kSubpixel = 256.0f;
// A vertex further out than this (px) leaves its triangle undrawn: the fixed-point sums
// would overflow, and the window never sees such a cloth (bounds keep it in the box).
constexpr float kFarPx = 1048576.0f;

struct ScreenVertex {
  std::int64_t x = 0, y = 0;  // 1/256 px
  float u = 0.0f, v = 0.0f;
};

// The edge a → b's function at p, positive inside a triangle of positive area.
std::int64_t edge(const ScreenVertex& a, const ScreenVertex& b, std::int64_t px, std::int64_t py) {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}
// The top-left rule: a pixel centre exactly on an edge belongs to the triangle whose top or
// left edge it is, so neighbouring triangles neither overlap nor leave a gap.
bool top_left(const ScreenVertex& a, const ScreenVertex& b) {
  const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
  return (dy == 0 && dx > 0) || dy < 0;
}

void fill_triangle(RgbImage& image, const Letterbox& box, ScreenVertex v0, ScreenVertex v1, ScreenVertex v2,
                   float shade, const Style& style, const RgbImage* texture) {
  std::int64_t area = edge(v0, v1, v2.x, v2.y);
  if (area == 0) return;
  if (area < 0) {
    std::swap(v1, v2);
    area = -area;
  }
  const auto sub = static_cast<std::int64_t>(kSubpixel);
  const std::int64_t lo_x = std::min({v0.x, v1.x, v2.x}), hi_x = std::max({v0.x, v1.x, v2.x});
  const std::int64_t lo_y = std::min({v0.y, v1.y, v2.y}), hi_y = std::max({v0.y, v1.y, v2.y});
  // Pixels whose centres (i + 0.5) may lie inside, clipped to the world box.
  const int x_begin = static_cast<int>(std::max<std::int64_t>(box.left, (lo_x - sub / 2 + sub - 1) / sub - 1));
  const int x_end = static_cast<int>(std::min<std::int64_t>(box.left + box.width, hi_x / sub + 1));
  const int y_begin = static_cast<int>(std::max<std::int64_t>(box.top, (lo_y - sub / 2 + sub - 1) / sub - 1));
  const int y_end = static_cast<int>(std::min<std::int64_t>(box.top + box.height, hi_y / sub + 1));
  if (x_begin >= x_end || y_begin >= y_end) return;

  const bool tl12 = top_left(v1, v2), tl20 = top_left(v2, v0), tl01 = top_left(v0, v1);
  const Color flat = shade_color(style, style.front, shade);
  const double inv_area = 1.0 / static_cast<double>(area);
  for (int y = y_begin; y < y_end; ++y) {
    const std::int64_t py = static_cast<std::int64_t>(y) * sub + sub / 2;
    const std::int64_t px0 = static_cast<std::int64_t>(x_begin) * sub + sub / 2;
    std::int64_t e12 = edge(v1, v2, px0, py), e20 = edge(v2, v0, px0, py), e01 = edge(v0, v1, px0, py);
    // One pixel to the right changes each edge function by -(dy) · 256.
    const std::int64_t s12 = -(v2.y - v1.y) * sub, s20 = -(v0.y - v2.y) * sub, s01 = -(v1.y - v0.y) * sub;
    for (int x = x_begin; x < x_end; ++x, e12 += s12, e20 += s20, e01 += s01) {
      if (!(e12 > 0 || (e12 == 0 && tl12))) continue;
      if (!(e20 > 0 || (e20 == 0 && tl20))) continue;
      if (!(e01 > 0 || (e01 == 0 && tl01))) continue;
      if (texture == nullptr) {
        put(image, x, y, flat);
        continue;
      }
      const double w0 = static_cast<double>(e12) * inv_area, w1 = static_cast<double>(e20) * inv_area;
      const double w2 = 1.0 - w0 - w1;
      const auto u = static_cast<float>(w0 * v0.u + w1 * v1.u + w2 * v2.u);
      const auto v = static_cast<float>(w0 * v0.v + w1 * v1.v + w2 * v2.v);
      put(image, x, y, shade_color(style, sample_bilinear(*texture, u, v), shade));
    }
  }
}

void draw_mesh(RgbImage& image, const Letterbox& box, const sim::ClothView& view, const Style& style,
               const RgbImage* texture) {
  ClothMesh mesh;
  mesh.build(view, style.interpolate, style.fold_shading);
  const std::vector<float>& v = mesh.vertices();
  constexpr std::size_t kTriangle = 3 * kMeshFloatsPerVertex;
  for (std::size_t t = 0; t + kTriangle <= v.size(); t += kTriangle) {
    ScreenVertex corner[3];
    bool near = true;
    for (int k = 0; k < 3; ++k) {
      const float* f = &v[t + static_cast<std::size_t>(k) * kMeshFloatsPerVertex];
      const float px = box.to_pixel_x(f[0]), py = box.to_pixel_y(f[1]);
      if (!(std::fabs(px) < kFarPx && std::fabs(py) < kFarPx)) near = false;
      corner[k] = ScreenVertex{std::llround(px * kSubpixel), std::llround(py * kSubpixel), f[2], f[3]};
      if (!near) break;
    }
    if (!near) continue;
    fill_triangle(image, box, corner[0], corner[1], corner[2], v[t + 4], style, texture);
  }
}

void draw_links(Canvas& canvas, const Letterbox& box, const sim::ClothView& view, const Style& style) {
  std::vector<float> segments;
  build_link_segments(view, style.interpolate, segments);
  const int brush = std::max(1, static_cast<int>(std::lround(style.line_width)));
  const Rgb8 line = to_rgb8(style.line);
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
    draw_line(canvas, x0, y0, x1, y1, brush, line);
  }
}

void draw_markers(Canvas& canvas, const Letterbox& box, const sim::ClothView& view, const Style& style, int width,
                  int height) {
  if (style.markers) {
    const float diagonal = std::hypot(static_cast<float>(width), static_cast<float>(height));
    for (const sim::PointerMarker& marker : view.pointers) {
      const MarkerLook look = marker_look(marker.action, view.influence_radius, view.tear_radius);
      const float cx = box.to_pixel_x(marker.x), cy = box.to_pixel_y(marker.y);
      if (!std::isfinite(cx) || !std::isfinite(cy)) continue;
      // A ring larger than the whole image would be invisible anyway; bound the work.
      const float ring = std::clamp(look.radius_world * box.scale_x(), kMarkerMinRingPx, diagonal);
      draw_marker(canvas, cx, cy, ring, to_rgb8(look.color));
    }
  }
}

}  // namespace

RgbImage rasterise(const sim::ClothView& view, const Style& style, int width, int height, const RgbImage* texture,
                   const RgbImage* backdrop) {
  RgbImage image;
  image.width = std::max(width, 0);
  image.height = std::max(height, 0);
  image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  // The bars in render.letterbox_color, the world box in the background color.
  const Letterbox box = Letterbox::fit(view.world_width, view.world_height, image.width, image.height);
  const Rgb8 background = to_rgb8(style.background), letterbox = to_rgb8(style.letterbox);
  for (int y = 0; y < image.height; ++y) {
    const bool row_in_box = y >= box.top && y < box.top + box.height;
    for (int x = 0; x < image.width; ++x) {
      const bool in_box = row_in_box && x >= box.left && x < box.left + box.width;
      const Rgb8 color = in_box ? background : letterbox;
      std::uint8_t* p = &image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                                       static_cast<std::size_t>(x)) *
                                      3];
      p[0] = color.r;
      p[1] = color.g;
      p[2] = color.b;
    }
  }
  if (box.empty()) return image;
  Canvas canvas(image, box);
  if (backdrop != nullptr && backdrop->width > 0) draw_backdrop(image, box, *backdrop);

  if (style.cloth != ClothStyle::lines) {
    draw_mesh(image, box, view, style, style.cloth == ClothStyle::textured ? texture : nullptr);
  } else {
    draw_links(canvas, box, view, style);
  }
  draw_markers(canvas, box, view, style, image.width, image.height);
  return image;
}

bool write_headless_png(const sim::ClothView& view, const RenderDef& def, int width, int height,
                        const std::string& png_path, std::string& error, std::span<const DecodedImage> ready) {
  if (width <= 0 || height <= 0) {
    error = "headless screenshot size must be positive, got " + std::to_string(width) + "x" + std::to_string(height);
    return false;
  }
  // With [[render.output]] tables, one picture per output, warped and blended.
  if (!def.outputs.empty()) return write_output_pngs(view, def, png_path, error, ready);
  // Headless runs read the images when the screenshot is taken (the window reads them at
  // start and on reload); a file that cannot be read fails the screenshot with its key.
  ClothImages images;
  if (!images.load(def, ImageLimits::of(def), error, ready)) return false;
  return write_png(rasterise(view, resolve_style(def), width, height, images.texture.image(), images.backdrop.image()),
                   png_path, error);
}

}  // namespace curtain::render
