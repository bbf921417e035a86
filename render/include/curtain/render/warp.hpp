// The geometry of an output's warp, without SDL or GL, so the config can check a warp
// where it is written and the CPU rasteriser, the window and the tests share one model.
//
// The model is Cinder-Warping's perspective-bilinear warp (WarpPerspectiveBilinear.cpp in
// paulhoux/Cinder-Warping: a bilinear mesh of control points in the content's own space,
// drawn through the corner pin's perspective transform). Content space is the unit square
// over the output's world rectangle, (u, v) in [0, 1]²; the corner pin is the homography
// from it to the four corners in output px; the grid's points are kept in content space, so
// moving the corners carries the grid along, and the config gives each point's offset in
// output px from where the pin alone puts it. A point of the picture lands at
// pin(bilinear(u, v)).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "curtain/render/render_def.hpp"

namespace curtain::render {

struct Point2 {
  double x = 0.0, y = 0.0;
};

struct Rect2 {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
};

// A plane projective map, row-major 3 × 3.
struct Homography {
  std::array<double, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};
  // The denominator of apply() at p: positive on the side of the horizon the unit square is on.
  double depth(Point2 p) const { return m[6] * p.x + m[7] * p.y + m[8]; }
  Point2 apply(Point2 p) const;
  std::optional<Homography> inverse() const;
  // The map of the unit square's corners (0,0), (1,0), (1,1), (0,1) onto `quad`, in that
  // order; nothing when three of the corners are on one line.
  static std::optional<Homography> square_to_quad(const std::array<Point2, 4>& quad);
};

// Why four corners cannot be a corner pin ("" when they can): a pin must be a convex
// quadrilateral, turning the same way at every corner (mirrored, for a rear projector, is
// fine), or the picture folds over itself.
std::string corner_pin_problem(const std::array<Point2, 4>& corners);

// An output's warp, resolved: every default filled in and scaled to the output's size.
struct Warp {
  int width = 0, height = 0;  // output px
  Rect2 world;                // the world rectangle it shows, world px
  std::array<Point2, 4> corners{};
  int columns = 2, rows = 2;    // grid points across and down (2 × 2: the pin alone)
  std::vector<Point2> content;  // the grid points in content space, row by row
  Homography pin;

  // Content (u, v) → output px.
  Point2 map(Point2 uv) const;
  // World px → output px (map of the point's place in the world rectangle).
  Point2 world_to_output(Point2 world) const;
  // Output px → content (u, v): the inverse of map, found by Newton's method from the
  // pin's inverse; nothing when it does not converge (outside the warped picture, far off).
  std::optional<Point2> unmap(Point2 px) const;
  // Grid point (i, j) (column, row) in output px.
  Point2 grid_point(int i, int j) const { return pin.apply(content[static_cast<std::size_t>(j * columns + i)]); }
  // The offsets the config writes for the current grid points: output px from where the
  // pin puts each point, scaled back to the config's `size`.
  std::vector<double> grid_offsets(double scale_x = 1.0, double scale_y = 1.0) const;
};

// The world rectangle an output shows: its world_rect, or the whole world.
Rect2 output_world_rect(const OutputDef& def, double world_w, double world_h);
// The letterboxed place of `world` in a `width` × `height` output: the default corners.
std::array<Point2, 4> letterboxed_corners(const Rect2& world, double width, double height);
// Resolves `def` for an output `width` × `height` px (its `size` in the headless picture,
// the display's in the window): corners and grid are given in `size` px and scaled. A def
// the config accepted always resolves; otherwise nothing, with the reason in `error`.
std::optional<Warp> resolve_warp(const OutputDef& def, double world_w, double world_h, int width, int height,
                                 std::string& error);

// The triangles that resample an output's picture: x, y (output px), u, v per vertex,
// three vertices per triangle. Each grid cell is cut into `subdivisions`² quads, as many as
// it takes for the mesh to stay within `tolerance_px` of the exact map everywhere (checked
// at every sub-edge's middle and every quad's centre), so a straight world line stays
// straight within that under a pure perspective warp.
struct WarpMesh {
  std::vector<float> vertices;
  int subdivisions = 1;
  double max_error_px = 0.0;  // the largest deviation measured
};
WarpMesh build_warp_mesh(const Warp& warp, double tolerance_px = 0.2);

// The blend of one output: its fade bands, as fractions of its world rectangle from each
// edge (left, top, right, bottom; 0 = none), and the curve. Cinder-Warping's edge blend:
// a = the product of the edges' ramps, blend = L·(2a)^p below a half, else
// 1 - (1 - L)·(2(1 - a))^p, and the pixel scaled by blend^(1/γ), here per edge.
struct EdgeBlend {
  std::array<double, 4> band{};
  std::array<double, 4> exponent{2, 2, 2, 2};
  std::array<double, 4> gamma{2.2, 2.2, 2.2, 2.2};
  std::array<double, 4> luminance{0.5, 0.5, 0.5, 0.5};
  std::array<double, 3> gain{1, 1, 1};        // red, green, blue
  std::array<double, 3> black_lift{0, 0, 0};  // red, green, blue
  bool any() const { return band[0] > 0 || band[1] > 0 || band[2] > 0 || band[3] > 0; }
  // Whether the color changes at all: a band, a gain or a black lift.
  bool changes_color() const {
    return any() || gain != std::array<double, 3>{1, 1, 1} || black_lift != std::array<double, 3>{};
  }
  // The factor for content (u, v) of this output.
  double factor(double u, double v) const;
  // Color channel `k` (0 red, 1 green, 2 blue), 0..1, after a blend factor `f`, the gain
  // and the black lift.
  double apply_factor(double channel, std::size_t k, double f) const {
    const double c = black_lift[k] + (1.0 - black_lift[k]) * gain[k] * channel * f;
    return c < 0.0 ? 0.0 : (c > 1.0 ? 1.0 : c);
  }
  double apply(double channel, std::size_t k, double u, double v) const {
    return apply_factor(channel, k, factor(u, v));
  }
};
// Every output's bands from the overlaps of the world rectangles: where another output's
// rectangle overlaps this one's across a whole side, this one fades over the overlap's
// depth from that side (and the other from the opposite one, so the ramps add up to 1).
std::vector<EdgeBlend> edge_blends(const std::vector<OutputDef>& outputs, double world_w, double world_h);

// Why an output's warp is refused ("" when it is fine), naming the key at fault in `key`
// (its leaf: "corners", "grid", "grid_size", "world_rect", ...): a pin that folds over, a
// grid of the wrong length, a grid point outside the output, a world rectangle outside the
// world.
std::string warp_problem(const OutputDef& def, double world_w, double world_h, std::string& key);
// Index of the first output that overlaps an earlier one on the same display, or -1;
// `other` is the earlier one. Compares display_rect (all of the display when unset) of
// outputs that name the same display the same way.
int overlapping_output(const std::vector<OutputDef>& outputs, int& other);

}  // namespace curtain::render
