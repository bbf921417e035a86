#include "curtain/render/warp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace curtain::render {
namespace {

double cross(Point2 a, Point2 b, Point2 c) { return (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x); }

bool finite(Point2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

Point2 lerp(Point2 a, Point2 b, double t) { return Point2{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; }

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// One value for every edge, or four (left, top, right, bottom).
std::array<double, 4> per_edge(const std::vector<double>& values, double fallback) {
  if (values.size() == 4) return {values[0], values[1], values[2], values[3]};
  const double v = values.empty() ? fallback : values[0];
  return {v, v, v, v};
}

// One value for every channel, or three (red, green, blue).
std::array<double, 3> per_channel(const std::vector<double>& values, double fallback) {
  if (values.size() == 3) return {values[0], values[1], values[2]};
  const double v = values.empty() ? fallback : values[0];
  return {v, v, v};
}

std::optional<Rect2> rect_of(const std::vector<double>& v) {
  if (v.size() != 4) return std::nullopt;
  return Rect2{v[0], v[1], v[2], v[3]};
}

Rect2 intersect(const Rect2& a, const Rect2& b) {
  const double x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const double x1 = std::min(a.right(), b.right()), y1 = std::min(a.bottom(), b.bottom());
  return Rect2{x0, y0, x1 - x0, y1 - y0};
}

// The ramp's curve at a (0..1 across the band from the edge), Cinder-Warping's.
double blend_curve(double a, double exponent, double luminance) {
  if (a < 0.5) return luminance * std::pow(2.0 * a, exponent);
  return 1.0 - (1.0 - luminance) * std::pow(2.0 * (1.0 - a), exponent);
}

}  // namespace

Point2 Homography::apply(Point2 p) const {
  const double w = depth(p);
  return Point2{(m[0] * p.x + m[1] * p.y + m[2]) / w, (m[3] * p.x + m[4] * p.y + m[5]) / w};
}

std::optional<Homography> Homography::inverse() const {
  const auto& a = m;
  const double c0 = a[4] * a[8] - a[5] * a[7], c1 = a[5] * a[6] - a[3] * a[8], c2 = a[3] * a[7] - a[4] * a[6];
  const double det = a[0] * c0 + a[1] * c1 + a[2] * c2;
  if (!(std::fabs(det) > 1e-300) || !std::isfinite(det)) return std::nullopt;
  Homography inv;
  inv.m = {c0 / det, (a[2] * a[7] - a[1] * a[8]) / det, (a[1] * a[5] - a[2] * a[4]) / det,
           c1 / det, (a[0] * a[8] - a[2] * a[6]) / det, (a[2] * a[3] - a[0] * a[5]) / det,
           c2 / det, (a[1] * a[6] - a[0] * a[7]) / det, (a[0] * a[4] - a[1] * a[3]) / det};
  return inv;
}

std::optional<Homography> Homography::square_to_quad(const std::array<Point2, 4>& q) {
  // Heckbert's closed form for the square-to-quadrilateral map.
  const double dx1 = q[1].x - q[2].x, dx2 = q[3].x - q[2].x, dx3 = q[0].x - q[1].x + q[2].x - q[3].x;
  const double dy1 = q[1].y - q[2].y, dy2 = q[3].y - q[2].y, dy3 = q[0].y - q[1].y + q[2].y - q[3].y;
  const double den = dx1 * dy2 - dx2 * dy1;
  if (!(std::fabs(den) > 1e-12) || !std::isfinite(den)) return std::nullopt;
  const double g = (dx3 * dy2 - dx2 * dy3) / den, h = (dx1 * dy3 - dx3 * dy1) / den;
  Homography hm;
  hm.m = {q[1].x - q[0].x + g * q[1].x,
          q[3].x - q[0].x + h * q[3].x,
          q[0].x,
          q[1].y - q[0].y + g * q[1].y,
          q[3].y - q[0].y + h * q[3].y,
          q[0].y,
          g,
          h,
          1.0};
  return hm;
}

std::string corner_pin_problem(const std::array<Point2, 4>& c) {
  for (const Point2& p : c) {
    if (!finite(p)) return "the corners must be finite numbers";
  }
  int positive = 0, negative = 0;
  for (int k = 0; k < 4; ++k) {
    const double z = cross(c[static_cast<std::size_t>(k)], c[static_cast<std::size_t>((k + 1) % 4)],
                           c[static_cast<std::size_t>((k + 2) % 4)]);
    if (z > 1e-9) ++positive;
    if (z < -1e-9) ++negative;
  }
  if (positive == 4 || negative == 4) return "";
  return "the corner pin folds over: the corners (top-left, top-right, bottom-right, bottom-left) must make a convex "
         "quadrilateral, in order around it";
}

Point2 Warp::map(Point2 uv) const {
  const double fu = uv.x * (columns - 1), fv = uv.y * (rows - 1);
  const int i = std::clamp(static_cast<int>(std::floor(fu)), 0, columns - 2);
  const int j = std::clamp(static_cast<int>(std::floor(fv)), 0, rows - 2);
  const double s = fu - i, t = fv - j;
  auto at = [&](int ci, int cj) { return content[static_cast<std::size_t>(cj * columns + ci)]; };
  const Point2 top = lerp(at(i, j), at(i + 1, j), s), bottom = lerp(at(i, j + 1), at(i + 1, j + 1), s);
  return pin.apply(lerp(top, bottom, t));
}

Point2 Warp::world_to_output(Point2 world_px) const {
  return map(Point2{(world_px.x - world.x) / world.w, (world_px.y - world.y) / world.h});
}

std::optional<Point2> Warp::unmap(Point2 px) const {
  const std::optional<Homography> inv = pin.inverse();
  if (!inv || !(inv->depth(px) != 0.0)) return std::nullopt;
  Point2 uv = inv->apply(px);
  if (!finite(uv)) return std::nullopt;
  constexpr double kStep = 1e-6;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Point2 f = map(uv);
    const double ex = f.x - px.x, ey = f.y - px.y;
    if (std::fabs(ex) < 1e-4 && std::fabs(ey) < 1e-4) return uv;
    const Point2 fu = map(Point2{uv.x + kStep, uv.y}), fv = map(Point2{uv.x, uv.y + kStep});
    const double a = (fu.x - f.x) / kStep, b = (fv.x - f.x) / kStep;
    const double c = (fu.y - f.y) / kStep, d = (fv.y - f.y) / kStep;
    const double det = a * d - b * c;
    if (!(std::fabs(det) > 1e-12)) return std::nullopt;
    uv.x -= (d * ex - b * ey) / det;
    uv.y -= (a * ey - c * ex) / det;
    if (!finite(uv) || std::fabs(uv.x) > 1e3 || std::fabs(uv.y) > 1e3) return std::nullopt;
  }
  return std::nullopt;
}

std::vector<double> Warp::grid_offsets(double scale_x, double scale_y) const {
  std::vector<double> out;
  out.reserve(content.size() * 2);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const Point2 rest =
          pin.apply(Point2{static_cast<double>(i) / (columns - 1), static_cast<double>(j) / (rows - 1)});
      const Point2 now = grid_point(i, j);
      out.push_back((now.x - rest.x) / scale_x);
      out.push_back((now.y - rest.y) / scale_y);
    }
  }
  return out;
}

Rect2 output_world_rect(const OutputDef& def, double world_w, double world_h) {
  if (const std::optional<Rect2> r = rect_of(def.world_rect)) return *r;
  return Rect2{0.0, 0.0, world_w, world_h};
}

std::array<Point2, 4> letterboxed_corners(const Rect2& world, double width, double height) {
  const double scale = std::min(width / world.w, height / world.h);
  const double w = std::round(world.w * scale), h = std::round(world.h * scale);
  const double left = std::floor((width - w) / 2.0), top = std::floor((height - h) / 2.0);
  return {Point2{left, top}, Point2{left + w, top}, Point2{left + w, top + h}, Point2{left, top + h}};
}

std::optional<Warp> resolve_warp(const OutputDef& def, double world_w, double world_h, int width, int height,
                                 std::string& error) {
  Warp warp;
  warp.width = width;
  warp.height = height;
  warp.world = output_world_rect(def, world_w, world_h);
  if (!(warp.world.w > 0 && warp.world.h > 0) || width <= 0 || height <= 0) {
    error = "the output and its world rectangle must have a positive size";
    return std::nullopt;
  }
  const double size_w = def.size.size() == 2 ? static_cast<double>(def.size[0]) : width;
  const double size_h = def.size.size() == 2 ? static_cast<double>(def.size[1]) : height;
  const double sx = width / size_w, sy = height / size_h;
  if (def.corners.size() == 8) {
    for (std::size_t k = 0; k < 4; ++k) warp.corners[k] = Point2{def.corners[2 * k] * sx, def.corners[2 * k + 1] * sy};
  } else {
    warp.corners = letterboxed_corners(warp.world, width, height);
  }
  if (error = corner_pin_problem(warp.corners); !error.empty()) return std::nullopt;
  const std::optional<Homography> pin = Homography::square_to_quad(warp.corners);
  const std::optional<Homography> inverse = pin ? pin->inverse() : std::nullopt;
  if (!inverse) {
    error = "the corner pin is degenerate";
    return std::nullopt;
  }
  warp.pin = *pin;
  if (def.grid_size.size() == 2) {
    warp.columns = static_cast<int>(def.grid_size[0]);
    warp.rows = static_cast<int>(def.grid_size[1]);
  }
  const bool offsets = def.grid.size() == static_cast<std::size_t>(2 * warp.columns * warp.rows);
  for (int j = 0; j < warp.rows; ++j) {
    for (int i = 0; i < warp.columns; ++i) {
      const Point2 rest{static_cast<double>(i) / (warp.columns - 1), static_cast<double>(j) / (warp.rows - 1)};
      if (!offsets) {
        warp.content.push_back(rest);
        continue;
      }
      const std::size_t k = static_cast<std::size_t>(2 * (j * warp.columns + i));
      const Point2 at = warp.pin.apply(rest);
      const Point2 moved{at.x + def.grid[k] * sx, at.y + def.grid[k + 1] * sy};
      const Point2 content = inverse->apply(moved);
      if (!finite(content) || !(warp.pin.depth(content) > 0)) {
        error =
            "grid point (" + std::to_string(i) + ", " + std::to_string(j) + ") lies beyond the corner pin's horizon";
        return std::nullopt;
      }
      warp.content.push_back(content);
    }
  }
  return warp;
}

WarpMesh build_warp_mesh(const Warp& warp, double tolerance_px) {
  constexpr int kMostQuads = 1 << 16;
  const int cells = (warp.columns - 1) * (warp.rows - 1);
  auto cell_uv = [&](int cell_i, int cell_j, int k, int a, int b) {
    return Point2{(cell_i + static_cast<double>(a) / k) / (warp.columns - 1),
                  (cell_j + static_cast<double>(b) / k) / (warp.rows - 1)};
  };
  // The largest distance between the exact map and the mesh's straight edges and diagonals.
  auto error_at = [&](int k) {
    double worst = 0.0;
    auto deviation = [&](Point2 a, Point2 b) {
      const Point2 exact = warp.map(lerp(a, b, 0.5));
      const Point2 pa = warp.map(a), pb = warp.map(b);
      return std::hypot(exact.x - 0.5 * (pa.x + pb.x), exact.y - 0.5 * (pa.y + pb.y));
    };
    for (int cj = 0; cj < warp.rows - 1; ++cj) {
      for (int ci = 0; ci < warp.columns - 1; ++ci) {
        for (int b = 0; b < k; ++b) {
          for (int a = 0; a < k; ++a) {
            const Point2 p00 = cell_uv(ci, cj, k, a, b), p10 = cell_uv(ci, cj, k, a + 1, b);
            const Point2 p01 = cell_uv(ci, cj, k, a, b + 1), p11 = cell_uv(ci, cj, k, a + 1, b + 1);
            worst = std::max({worst, deviation(p00, p10), deviation(p00, p01), deviation(p00, p11), deviation(p10, p11),
                              deviation(p01, p11)});
          }
        }
      }
    }
    return worst;
  };
  WarpMesh mesh;
  int k = 1;
  double error = error_at(k);
  while (error > tolerance_px && cells * (2 * k) * (2 * k) <= kMostQuads) {
    k *= 2;
    error = error_at(k);
  }
  mesh.subdivisions = k;
  mesh.max_error_px = error;
  mesh.vertices.reserve(static_cast<std::size_t>(cells) * static_cast<std::size_t>(k * k) * 24);
  auto vertex = [&](Point2 uv) {
    const Point2 p = warp.map(uv);
    mesh.vertices.insert(mesh.vertices.end(), {static_cast<float>(p.x), static_cast<float>(p.y),
                                               static_cast<float>(uv.x), static_cast<float>(uv.y)});
  };
  for (int cj = 0; cj < warp.rows - 1; ++cj) {
    for (int ci = 0; ci < warp.columns - 1; ++ci) {
      for (int b = 0; b < k; ++b) {
        for (int a = 0; a < k; ++a) {
          const Point2 p00 = cell_uv(ci, cj, k, a, b), p10 = cell_uv(ci, cj, k, a + 1, b);
          const Point2 p01 = cell_uv(ci, cj, k, a, b + 1), p11 = cell_uv(ci, cj, k, a + 1, b + 1);
          for (const Point2& p : {p00, p10, p11, p00, p11, p01}) vertex(p);
        }
      }
    }
  }
  return mesh;
}

double EdgeBlend::factor(double u, double v) const {
  const std::array<double, 4> distance{u, v, 1.0 - u, 1.0 - v};
  double f = 1.0;
  for (std::size_t e = 0; e < 4; ++e) {
    if (!(band[e] > 0.0)) continue;
    const double a = std::clamp(distance[e] / band[e], 0.0, 1.0);
    f *= std::pow(std::max(blend_curve(a, exponent[e], luminance[e]), 0.0), 1.0 / gamma[e]);
  }
  return f;
}

std::vector<EdgeBlend> edge_blends(const std::vector<OutputDef>& outputs, double world_w, double world_h) {
  std::vector<EdgeBlend> blends;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputDef& def = outputs[i];
    EdgeBlend blend;
    blend.exponent = per_edge(def.blend_exponent, 2.0);
    blend.gamma = per_edge(def.blend_gamma, 2.2);
    blend.luminance = per_edge(def.blend_luminance, 0.5);
    blend.gain = per_channel(def.gain, 1.0);
    blend.black_lift = per_channel(def.black_lift, 0.0);
    const Rect2 r = output_world_rect(def, world_w, world_h);
    const double eps_x = 1e-6 * r.w, eps_y = 1e-6 * r.h;
    for (std::size_t j = 0; j < outputs.size(); ++j) {
      if (j == i) continue;
      const Rect2 o = intersect(r, output_world_rect(outputs[j], world_w, world_h));
      if (!(o.w > eps_x && o.h > eps_y)) continue;
      const bool full_height = o.y <= r.y + eps_y && o.bottom() >= r.bottom() - eps_y;
      const bool full_width = o.x <= r.x + eps_x && o.right() >= r.right() - eps_x;
      const bool at_left = o.x <= r.x + eps_x, at_right = o.right() >= r.right() - eps_x;
      const bool at_top = o.y <= r.y + eps_y, at_bottom = o.bottom() >= r.bottom() - eps_y;
      if (full_height && at_left && !at_right) blend.band[0] = std::max(blend.band[0], o.w / r.w);
      if (full_height && at_right && !at_left) blend.band[2] = std::max(blend.band[2], o.w / r.w);
      if (full_width && at_top && !at_bottom) blend.band[1] = std::max(blend.band[1], o.h / r.h);
      if (full_width && at_bottom && !at_top) blend.band[3] = std::max(blend.band[3], o.h / r.h);
    }
    blends.push_back(blend);
  }
  return blends;
}

namespace {

std::string rect_problem(const std::vector<double>& v, const char* what) {
  if (v.empty()) return "";
  if (v.size() != 4) return std::string("expected [x, y, w, h] (4 numbers) or [] for ") + what;
  if (!(v[2] > 0 && v[3] > 0)) return "the width and height must be more than 0";
  if (v[0] < 0 || v[1] < 0) return "x and y must not be negative";
  return "";
}

std::string list_length_problem(const std::vector<double>& v) {
  return v.size() == 1 || v.size() == 4 ? "" : "expected one number, or four (left, top, right, bottom)";
}

std::string grid_points_problem(const OutputDef& def, double world_w, double world_h) {
  std::string error;
  const int w = static_cast<int>(def.size[0]), h = static_cast<int>(def.size[1]);
  const std::optional<Warp> warp = resolve_warp(def, world_w, world_h, w, h, error);
  if (!warp) return error;
  for (int j = 0; j < warp->rows; ++j) {
    for (int i = 0; i < warp->columns; ++i) {
      const Point2 p = warp->grid_point(i, j);
      if (p.x >= -1e-6 && p.y >= -1e-6 && p.x <= w + 1e-6 && p.y <= h + 1e-6) continue;
      return "grid point (" + std::to_string(i) + ", " + std::to_string(j) + ") lands at (" + number(p.x) + ", " +
             number(p.y) + "), outside the output (0..." + std::to_string(w) + " x 0..." + std::to_string(h) + " px)";
    }
  }
  return "";
}

}  // namespace

std::string warp_problem(const OutputDef& def, double world_w, double world_h, std::string& key) {
  auto fail = [&](const char* leaf, std::string message) {
    key = leaf;
    return message;
  };
  if (def.size.size() != 2) return fail("size", "expected [w, h], output px");
  if (std::string p = rect_problem(def.display_rect, "all of the display"); !p.empty()) return fail("display_rect", p);
  if (std::string p = rect_problem(def.world_rect, "the whole world"); !p.empty()) return fail("world_rect", p);
  if (def.world_rect.size() == 4) {
    const Rect2 r = output_world_rect(def, world_w, world_h);
    const double slack = 1e-9 * std::max(world_w, world_h);
    if (r.right() > world_w + slack || r.bottom() > world_h + slack) {
      return fail("world_rect", "reaches outside the world box (" + number(world_w) + " x " + number(world_h) + " px)");
    }
  }
  if (!def.corners.empty()) {
    if (def.corners.size() != 8) return fail("corners", "expected 8 numbers [x0, y0, x1, y1, x2, y2, x3, y3] or []");
    std::array<Point2, 4> c{};
    for (std::size_t k = 0; k < 4; ++k) c[k] = Point2{def.corners[2 * k], def.corners[2 * k + 1]};
    if (std::string p = corner_pin_problem(c); !p.empty()) return fail("corners", p);
  }
  if (!def.grid_size.empty() && def.grid_size.size() != 2) return fail("grid_size", "expected [columns, rows] or []");
  if (!def.grid.empty()) {
    if (def.grid_size.empty()) return fail("grid", "needs grid_size = [columns, rows]");
    const std::size_t want = static_cast<std::size_t>(2 * def.grid_size[0] * def.grid_size[1]);
    if (def.grid.size() != want) {
      return fail("grid", "expected " + std::to_string(want) + " numbers (dx, dy for each of the " +
                              std::to_string(want / 2) + " points of grid_size), got " +
                              std::to_string(def.grid.size()));
    }
    if (std::string p = grid_points_problem(def, world_w, world_h); !p.empty()) return fail("grid", p);
  }
  if (std::string p = list_length_problem(def.blend_exponent); !p.empty()) return fail("blend_exponent", p);
  if (std::string p = list_length_problem(def.blend_gamma); !p.empty()) return fail("blend_gamma", p);
  if (std::string p = list_length_problem(def.blend_luminance); !p.empty()) return fail("blend_luminance", p);
  for (const auto& [leaf, values] : {std::pair{"gain", &def.gain}, std::pair{"black_lift", &def.black_lift}}) {
    if (values->size() != 1 && values->size() != 3)
      return fail(leaf, "expected one number, or three (red, green, blue)");
  }
  return "";
}

int overlapping_output(const std::vector<OutputDef>& outputs, int& other) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const OutputDef &a = outputs[i], &b = outputs[j];
      if (a.display_name.empty() != b.display_name.empty()) continue;  // an index and a name: not comparable here
      if (a.display_name.empty() ? a.display != b.display : a.display_name != b.display_name) continue;
      const std::optional<Rect2> ra = rect_of(a.display_rect), rb = rect_of(b.display_rect);
      if (ra && rb) {
        const Rect2 o = intersect(*ra, *rb);
        if (!(o.w > 0 && o.h > 0)) continue;
      }
      other = static_cast<int>(j);
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace curtain::render
