// The warp's geometry (render/include/curtain/render/warp.hpp), without a display: the
// corner pin's homography, the perspective-bilinear map and its inverse, the mesh's
// tolerance (a straight world line stays within 0.5 px under a pure perspective warp), the
// edge blend's ramps adding up across an overlap, and the checks the config makes.
#include <gtest/gtest.h>

#include <cmath>

#include "curtain/render/warp.hpp"

namespace curtain::render {
namespace {

OutputDef pinned(std::vector<double> corners, std::int64_t w = 1920, std::int64_t h = 1080) {
  OutputDef def;
  def.size = {w, h};
  def.corners = std::move(corners);
  return def;
}

Warp resolved(const OutputDef& def, double world_w = 640, double world_h = 480) {
  std::string error;
  const std::optional<Warp> warp =
      resolve_warp(def, world_w, world_h, static_cast<int>(def.size[0]), static_cast<int>(def.size[1]), error);
  EXPECT_TRUE(warp.has_value()) << error;
  return warp.value_or(Warp{});
}

const std::vector<double> kKeystone = {300, 120, 1700, 20, 1900, 1060, 40, 900};

TEST(Warp, TheCornerPinMapsTheSquaresCornersOntoTheFourCorners) {
  const Warp warp = resolved(pinned(kKeystone));
  const Point2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int k = 0; k < 4; ++k) {
    const Point2 p = warp.map(uv[k]);
    EXPECT_NEAR(p.x, kKeystone[2 * k], 1e-9);
    EXPECT_NEAR(p.y, kKeystone[2 * k + 1], 1e-9);
  }
  // And the world's corners land there too.
  const Point2 br = warp.world_to_output({640, 480});
  EXPECT_NEAR(br.x, 1900, 1e-9);
  EXPECT_NEAR(br.y, 1060, 1e-9);
}

TEST(Warp, WithoutCornersTheWorldIsLetterboxed) {
  OutputDef def;
  def.size = {1920, 1080};
  const Warp warp = resolved(def);
  // 640 x 480 into 1920 x 1080: scale 2.25, 1440 px wide, 240 px bars.
  EXPECT_NEAR(warp.corners[0].x, 240, 1e-9);
  EXPECT_NEAR(warp.corners[0].y, 0, 1e-9);
  EXPECT_NEAR(warp.corners[2].x, 1680, 1e-9);
  EXPECT_NEAR(warp.corners[2].y, 1080, 1e-9);
}

TEST(Warp, CornersAndGridAreScaledFromSizeToTheOutputsPixels) {
  OutputDef def = pinned({0, 0, 100, 0, 100, 100, 0, 100}, 200, 100);
  std::string error;
  const std::optional<Warp> warp = resolve_warp(def, 640, 480, 400, 300, error);
  ASSERT_TRUE(warp) << error;
  EXPECT_NEAR(warp->corners[2].x, 200, 1e-9);
  EXPECT_NEAR(warp->corners[2].y, 300, 1e-9);
}

TEST(Warp, UnmapInvertsMapWithAGrid) {
  OutputDef def = pinned(kKeystone);
  def.grid_size = {4, 3};
  def.grid.assign(24, 0.0);
  def.grid[2 * 5] = 30;  // point (1, 1)
  def.grid[2 * 5 + 1] = -12;
  def.grid[2 * 6 + 1] = 25;  // point (2, 1)
  const Warp warp = resolved(def);
  for (double u = 0.05; u < 1; u += 0.1) {
    for (double v = 0.05; v < 1; v += 0.1) {
      const std::optional<Point2> back = warp.unmap(warp.map({u, v}));
      ASSERT_TRUE(back) << u << "," << v;
      EXPECT_NEAR(back->x, u, 1e-6);
      EXPECT_NEAR(back->y, v, 1e-6);
    }
  }
}

// unmap gives up far off the picture (beyond a thousand pictures away), where the mouse
// has no world point, and keeps what is near it.
TEST(Warp, UnmapGivesUpFarOffThePicture) {
  OutputDef def = pinned({0, 0, 100, 0, 100, 100, 0, 100}, 100, 100);
  def.grid_size = {3, 3};
  def.grid = {0, 0, 0, 0, 0, 0, 0, 0, 7, 3, 0, 0, 0, 0, 0, 0, 0, 0};
  const Warp warp = resolved(def, 100, 100);
  const std::optional<Point2> near = warp.unmap(Point2{150.0, 50.0});
  ASSERT_TRUE(near.has_value());
  const Point2 back = warp.map(*near);
  EXPECT_NEAR(back.x, 150.0, 1e-3);
  EXPECT_NEAR(back.y, 50.0, 1e-3);
  for (const Point2 far : {Point2{1e7, 50.0}, Point2{50.0, -1e7}, Point2{-1e7, -1e7}})
    EXPECT_FALSE(warp.unmap(far).has_value()) << far.x << ", " << far.y;
}

TEST(Warp, AGridOffsetMovesItsPointByThatManyPixelsAndNothingOutsideItsCells) {
  OutputDef def = pinned(kKeystone);
  def.grid_size = {5, 5};
  const Warp flat = resolved(def);
  def.grid.assign(50, 0.0);
  def.grid[2 * 6] = 20;  // point (1, 1)
  const Warp moved = resolved(def);
  const Point2 a = flat.grid_point(1, 1), b = moved.grid_point(1, 1);
  EXPECT_NEAR(b.x - a.x, 20, 1e-9);
  EXPECT_NEAR(b.y - a.y, 0, 1e-9);
  // Outside the four cells around it (u or v beyond 0.5) the map is the same.
  for (double u = 0.01; u < 1; u += 0.07) {
    for (double v = 0.01; v < 1; v += 0.07) {
      if (u < 0.5 && v < 0.5) continue;
      const Point2 p = flat.map({u, v}), q = moved.map({u, v});
      EXPECT_NEAR(p.x, q.x, 1e-9);
      EXPECT_NEAR(p.y, q.y, 1e-9);
    }
  }
  // The offsets read back as written.
  const std::vector<double> offsets = moved.grid_offsets();
  ASSERT_EQ(offsets.size(), 50u);
  EXPECT_NEAR(offsets[12], 20, 1e-9);
  EXPECT_NEAR(offsets[13], 0, 1e-9);
}

// Where the mesh puts content point uv: its triangle's affine interpolation.
std::optional<Point2> through_mesh(const WarpMesh& mesh, Point2 uv) {
  const std::vector<float>& v = mesh.vertices;
  for (std::size_t t = 0; t + 12 <= v.size(); t += 12) {
    const double u0 = v[t + 2], v0 = v[t + 3], u1 = v[t + 6], v1 = v[t + 7], u2 = v[t + 10], v2 = v[t + 11];
    const double area = (u1 - u0) * (v2 - v0) - (v1 - v0) * (u2 - u0);
    const double a = ((u1 - uv.x) * (v2 - uv.y) - (v1 - uv.y) * (u2 - uv.x)) / area;
    const double b = ((u2 - uv.x) * (v0 - uv.y) - (v2 - uv.y) * (u0 - uv.x)) / area;
    const double c = 1 - a - b;
    if (a < -1e-9 || b < -1e-9 || c < -1e-9) continue;
    return Point2{a * v[t] + b * v[t + 4] + c * v[t + 8], a * v[t + 1] + b * v[t + 5] + c * v[t + 9]};
  }
  return std::nullopt;
}

// A world line's image through the mesh stays within 0.5 px of the straight line between
// its ends' exact images (a perspective map keeps lines straight; only the mesh bends them).
TEST(Warp, UnderAPurePerspectiveWarpAStraightLineStaysWithinHalfAPixel) {
  for (const std::vector<double>& corners : {kKeystone, std::vector<double>{0, 0, 1920, 300, 1920, 780, 0, 1080},
                                             std::vector<double>{700, 100, 1200, 100, 1900, 1000, 20, 1000}}) {
    const Warp warp = resolved(pinned(corners));
    const WarpMesh mesh = build_warp_mesh(warp);
    EXPECT_LE(mesh.max_error_px, 0.2);
    for (const auto& [from, to] : std::vector<std::pair<Point2, Point2>>{
             {{0.0, 0.05}, {1.0, 0.05}}, {{0.03, 0.0}, {0.97, 1.0}}, {{0.5, 0.0}, {0.5, 1.0}}, {{0, 1}, {1, 0.2}}}) {
      const Point2 a = warp.map(from), b = warp.map(to);
      double worst = 0;
      for (int k = 0; k <= 400; ++k) {
        const double t = k / 400.0;
        const std::optional<Point2> p =
            through_mesh(mesh, {from.x + (to.x - from.x) * t, from.y + (to.y - from.y) * t});
        ASSERT_TRUE(p);
        const double cross = (b.x - a.x) * (p->y - a.y) - (b.y - a.y) * (p->x - a.x);
        worst = std::max(worst, std::fabs(cross) / std::hypot(b.x - a.x, b.y - a.y));
      }
      EXPECT_LE(worst, 0.5) << "corners " << corners[0] << "...";
    }
  }
}

// The mesh's triangles, not only the cells it measured: at the middle of every edge of every
// triangle it draws (the quads' sides and the diagonal each is cut along) the mesh is within
// the error it reports, and that is within the tolerance. The corners pull the bottom right
// far away, so the drawn diagonal (top left to bottom right) bends the most.
TEST(Warp, EveryEdgeOfEveryTriangleIsWithinTheToleranceAtItsMiddle) {
  for (const std::vector<double>& corners : {kKeystone, std::vector<double>{0, 0, 1920, 0, 1500, 800, 0, 1080},
                                             std::vector<double>{0, 0, 1920, 100, 1300, 700, 100, 1080}}) {
    OutputDef def = pinned(corners);
    def.grid_size = {3, 2};
    const Warp warp = resolved(def);
    const WarpMesh mesh = build_warp_mesh(warp);
    EXPECT_LE(mesh.max_error_px, 0.2);
    const std::vector<float>& v = mesh.vertices;
    ASSERT_EQ(v.size() % 12, 0u);
    double worst = 0;
    for (std::size_t t = 0; t + 12 <= v.size(); t += 12) {
      for (const auto& [a, b] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 0}}) {
        const std::size_t ia = t + 4 * a, ib = t + 4 * b;
        const Point2 exact = warp.map({0.5 * (v[ia + 2] + v[ib + 2]), 0.5 * (v[ia + 3] + v[ib + 3])});
        worst = std::max(worst, std::hypot(exact.x - 0.5 * (v[ia] + v[ib]), exact.y - 0.5 * (v[ia + 1] + v[ib + 1])));
      }
    }
    // The vertices are floats: about 1e-4 px of rounding at 2000 px.
    EXPECT_LE(worst, mesh.max_error_px + 1e-3) << "corners " << corners[4] << ", " << corners[5];
    EXPECT_LE(worst, 0.2 + 1e-3) << "corners " << corners[4] << ", " << corners[5];
  }
}

TEST(Warp, TheOverlapsRampsAddUpToOneInLight) {
  std::vector<OutputDef> outputs(2);
  outputs[0].world_rect = {0, 0, 400, 480};
  outputs[1].world_rect = {240, 0, 400, 480};
  outputs[1].blend_gamma = {1.8};
  const std::vector<EdgeBlend> blends = edge_blends(outputs, 640, 480);
  ASSERT_EQ(blends.size(), 2u);
  EXPECT_NEAR(blends[0].band[2], 160.0 / 400, 1e-12);  // right edge
  EXPECT_NEAR(blends[1].band[0], 160.0 / 400, 1e-12);  // left edge
  EXPECT_EQ(blends[0].band[0], 0.0);
  for (double x = 240; x <= 400; x += 2.5) {
    const double a = blends[0].factor(x / 400, 0.5), b = blends[1].factor((x - 240) / 400, 0.5);
    EXPECT_NEAR(std::pow(a, 2.2) + std::pow(b, 1.8), 1.0, 1e-9) << x;
  }
  EXPECT_EQ(blends[0].factor(0.3, 0.5), 1.0);
}

// Stacked outputs fade top and bottom; an overlap that does not span a whole side, or
// one that covers the output, makes no band; the larger of two overlaps on a side wins;
// four blend values go one to each edge.
TEST(Warp, EachSidesBandIsTheWidestOverlapSpanningThatWholeSide) {
  std::vector<OutputDef> stacked(2);
  stacked[0].world_rect = {0, 0, 640, 300};
  stacked[1].world_rect = {0, 200, 640, 280};
  stacked[0].blend_exponent = {1, 2, 3, 4};
  stacked[1].blend_luminance = {0.1, 0.2, 0.3, 0.4};
  const std::vector<EdgeBlend> v = edge_blends(stacked, 640, 480);
  EXPECT_EQ(v[0].band, (std::array<double, 4>{0, 0, 0, 100.0 / 300}));
  EXPECT_EQ(v[1].band, (std::array<double, 4>{0, 100.0 / 280, 0, 0}));
  EXPECT_EQ(v[0].exponent, (std::array<double, 4>{1, 2, 3, 4}));
  EXPECT_EQ(v[0].gamma, (std::array<double, 4>{2.2, 2.2, 2.2, 2.2}));
  EXPECT_EQ(v[1].luminance, (std::array<double, 4>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(v[1].exponent, (std::array<double, 4>{2, 2, 2, 2}));

  std::vector<OutputDef> partial(2);
  partial[0].world_rect = {0, 0, 400, 480};
  partial[1].world_rect = {300, 100, 340, 200};  // overlaps the right side, not all of it
  EXPECT_FALSE(edge_blends(partial, 640, 480)[0].any());
  partial[1].world_rect = {0, 0, 640, 480};  // covers it: no side to fade from
  EXPECT_FALSE(edge_blends(partial, 640, 480)[0].any());
  partial[1].world_rect = {400, 0, 240, 480};  // touching: no overlap
  EXPECT_FALSE(edge_blends(partial, 640, 480)[0].any());

  std::vector<OutputDef> three(3);
  three[0].world_rect = {200, 0, 240, 480};
  three[1].world_rect = {0, 0, 300, 480};  // 100 px over its left
  three[2].world_rect = {0, 0, 260, 480};  // 60 px over its left, after it
  const std::vector<EdgeBlend> b = edge_blends(three, 640, 480);
  EXPECT_DOUBLE_EQ(b[0].band[0], 100.0 / 240);
  EXPECT_EQ(b[0].band[2], 0.0);
}

// A fade on any one edge alone is a blend: the output raster then blends its pixels.
TEST(Warp, AFadeOnAnyOneEdgeAloneIsABlend) {
  EXPECT_FALSE(EdgeBlend{}.any());
  for (std::size_t edge = 0; edge < 4; ++edge) {
    EdgeBlend blend;
    blend.band[edge] = 0.25;
    EXPECT_TRUE(blend.any()) << "edge " << edge;
    EXPECT_TRUE(blend.changes_color()) << "edge " << edge;
  }
}

TEST(Warp, GainAndBlackLiftScaleAndRaiseTheColor) {
  EdgeBlend blend;
  blend.gain = {0.8, 0.8, 0.8};
  blend.black_lift = {0.1, 0.1, 0.1};
  EXPECT_NEAR(blend.apply(0.0, 0, 0.5, 0.5), 0.1, 1e-12);
  EXPECT_NEAR(blend.apply(1.0, 0, 0.5, 0.5), 0.1 + 0.9 * 0.8, 1e-12);
}

// A warmer projector beside a cooler one: gain and black lift per channel, from the config.
TEST(Warp, GainAndBlackLiftTakeOneValueOrOnePerChannel) {
  std::vector<OutputDef> outputs(2);
  outputs[0].gain = {0.9};
  outputs[0].black_lift = {0.02};
  outputs[1].gain = {1.0, 0.95, 0.8};
  outputs[1].black_lift = {0.0, 0.01, 0.03};
  const std::vector<EdgeBlend> blends = edge_blends(outputs, 640, 480);
  EXPECT_EQ(blends[0].gain, (std::array<double, 3>{0.9, 0.9, 0.9}));
  EXPECT_EQ(blends[0].black_lift, (std::array<double, 3>{0.02, 0.02, 0.02}));
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(blends[1].apply(1.0, k, 0.5, 0.5),
                outputs[1].black_lift[k] + (1 - outputs[1].black_lift[k]) * outputs[1].gain[k], 1e-12)
        << k;
  }
  EXPECT_TRUE(blends[1].changes_color());
  EXPECT_FALSE(EdgeBlend{}.changes_color());
  std::string key;
  outputs[1].gain = {1.0, 0.9};
  EXPECT_EQ(warp_problem(outputs[1], 640, 480, key), "expected one number, or three (red, green, blue)");
  EXPECT_EQ(key, "gain");
}

// Cinder-Warping's curve on each edge's own exponent and luminance: L·(2a)^p below the
// band's middle, 1 - (1 - L)·(2(1 - a))^p above it, 1 beyond the band; then ^(1/γ).
TEST(Warp, EachEdgesRampFollowsTheCurveOnItsOwnExponentLuminanceAndGamma) {
  EdgeBlend left;
  left.band = {0.5, 0, 0, 0};
  left.exponent = {3, 2, 2, 2};
  left.luminance = {0.4, 0.5, 0.5, 0.5};
  left.gamma = {1, 2.2, 2.2, 2.2};
  EXPECT_NEAR(left.factor(0.0, 0.5), 0.0, 1e-12);
  EXPECT_NEAR(left.factor(0.1, 0.5), 0.4 * std::pow(0.4, 3), 1e-12);        // a = 0.2
  EXPECT_NEAR(left.factor(0.25, 0.5), 0.4, 1e-12);                          // a = 0.5: L
  EXPECT_NEAR(left.factor(0.4, 0.5), 1.0 - 0.6 * std::pow(0.4, 3), 1e-12);  // a = 0.8
  EXPECT_EQ(left.factor(0.5, 0.5), 1.0);
  EXPECT_EQ(left.factor(0.9, 0.5), 1.0);
  // The other edges measure from their own side, each with its own curve and gamma.
  for (std::size_t edge = 1; edge < 4; ++edge) {
    EdgeBlend blend;
    blend.band[edge] = 0.2;
    blend.exponent[edge] = 1.5;
    blend.luminance[edge] = 0.3;
    blend.gamma[edge] = 2.0;
    const double d = 0.03;  // a = 0.15 from that edge
    const double u = edge == 2 ? 1.0 - d : 0.5, v = edge == 1 ? d : edge == 3 ? 1.0 - d : 0.5;
    EXPECT_NEAR(blend.factor(u, v), std::sqrt(0.3 * std::pow(0.3, 1.5)), 1e-12) << "edge " << edge;
    EXPECT_EQ(blend.factor(0.5, 0.5), 1.0) << "edge " << edge;
  }
  // Two bands multiply.
  EdgeBlend corner;
  corner.band = {0.5, 0.5, 0, 0};
  corner.gamma = {1, 1, 1, 1};
  EXPECT_NEAR(corner.factor(0.125, 0.125), 0.5 * 0.25 * 0.5 * 0.25, 1e-12);
}

// What a person reads when the config refuses a warp, for each key it checks.
TEST(Warp, EachRefusalSaysWhatIsWrongWithItsKey) {
  struct Case {
    OutputDef def;
    const char* key;
    std::string message;
  };
  auto with = [](auto edit) {
    OutputDef def = pinned({0, 0, 100, 0, 100, 100, 0, 100}, 100, 100);
    edit(def);
    return def;
  };
  const Case cases[] = {
      {with([](OutputDef& d) { d.size = {100}; }), "size", "expected [w, h], output px"},
      {with([](OutputDef& d) {
         d.display_rect = {0, 0, 10};
       }),
       "display_rect", "expected [x, y, w, h] (4 numbers) or [] for all of the display"},
      {with([](OutputDef& d) {
         d.world_rect = {0, 0, 10, 10, 1};
       }),
       "world_rect", "expected [x, y, w, h] (4 numbers) or [] for the whole world"},
      {with([](OutputDef& d) {
         d.display_rect = {0, 0, 0, 10};
       }),
       "display_rect", "the width and height must be more than 0"},
      {with([](OutputDef& d) {
         d.world_rect = {0, 0, 10, 0};
       }),
       "world_rect", "the width and height must be more than 0"},
      {with([](OutputDef& d) {
         d.world_rect = {-1, 0, 10, 10};
       }),
       "world_rect", "x and y must not be negative"},
      {with([](OutputDef& d) {
         d.display_rect = {0, -1, 10, 10};
       }),
       "display_rect", "x and y must not be negative"},
      {with([](OutputDef& d) {
         d.world_rect = {0, 400, 100, 80.5};
       }),
       "world_rect", "reaches outside the world box (640 x 480 px)"},
      {with([](OutputDef& d) { d.corners = {0, 0, 1, 0, 1, 1}; }), "corners",
       "expected 8 numbers [x0, y0, x1, y1, x2, y2, x3, y3] or []"},
      {with([](OutputDef& d) { d.grid_size = {2}; }), "grid_size", "expected [columns, rows] or []"},
      {with([](OutputDef& d) {
         d.grid = {0, 0};
       }),
       "grid", "needs grid_size = [columns, rows]"},
      {with([](OutputDef& d) {
         d.grid_size = {2, 3};
         d.grid = std::vector<double>(10, 0.0);
       }),
       "grid", "expected 12 numbers (dx, dy for each of the 6 points of grid_size), got 10"},
      {with([](OutputDef& d) {
         d.grid_size = {2, 2};
         d.grid = {0, 0, 0, 0, 0, 0, 1.5, 0};
       }),
       "grid", "grid point (1, 1) lands at (101.5, 100), outside the output (0...100 x 0...100 px)"},
      {with([](OutputDef& d) {
         d.grid_size = {2, 2};
         d.grid = {0, 0, 0, 0, 0, 0.5, 0, 0};
       }),
       "grid", "grid point (0, 1) lands at (0, 100.5), outside the output (0...100 x 0...100 px)"},
      {with([](OutputDef& d) {
         d.blend_exponent = {1, 2};
       }),
       "blend_exponent", "expected one number, or four (left, top, right, bottom)"},
      {with([](OutputDef& d) {
         d.blend_gamma = {1, 2, 3};
       }),
       "blend_gamma", "expected one number, or four (left, top, right, bottom)"},
      {with([](OutputDef& d) { d.blend_luminance = {}; }), "blend_luminance",
       "expected one number, or four (left, top, right, bottom)"},
      {with([](OutputDef& d) {
         d.black_lift = {0, 0};
       }),
       "black_lift", "expected one number, or three (red, green, blue)"},
  };
  for (const Case& c : cases) {
    std::string key;
    EXPECT_EQ(warp_problem(c.def, 640, 480, key), c.message) << c.key;
    EXPECT_EQ(key, c.key) << c.message;
  }
  // At the edges: a world rectangle reaching exactly to the world's sides, grid points on
  // the output's border, four blend values and three gains are all fine.
  const OutputDef fine = with([](OutputDef& d) {
    d.world_rect = {540, 380, 100, 100};
    d.grid_size = {2, 2};
    d.grid = {0, 0, 0, 0, 0, 0, 0, 0};
    d.blend_exponent = {1, 2, 3, 4};
    d.blend_gamma = {2};
    d.gain = {1, 1, 1};
  });
  std::string key;
  EXPECT_EQ(warp_problem(fine, 640, 480, key), "");
}

// Outputs overlap only on one display, named or numbered alike; rectangles that touch do not.
TEST(Warp, OutputsOverlapOnlyOnTheSameDisplay) {
  std::vector<OutputDef> outputs(3);
  int other = -1;
  outputs[1].display = 1;
  outputs[2].display = 2;
  EXPECT_EQ(overlapping_output(outputs, other), -1);
  outputs[2].display = 1;
  EXPECT_EQ(overlapping_output(outputs, other), 2);
  EXPECT_EQ(other, 1);
  outputs[1].display_name = "left";
  outputs[2].display_name = "right";
  EXPECT_EQ(overlapping_output(outputs, other), -1) << "two names";
  outputs[2].display_name = "left";
  EXPECT_EQ(overlapping_output(outputs, other), 2);
  EXPECT_EQ(other, 1);
  outputs[1].display_rect = {0, 0, 100, 100};
  outputs[2].display_rect = {0, 100, 100, 100};
  EXPECT_EQ(overlapping_output(outputs, other), -1) << "touching below";
  outputs[2].display_rect = {0, 99, 100, 100};
  EXPECT_EQ(overlapping_output(outputs, other), 2);
}

// The letterbox: the world scaled to fit, rounded to whole px, centred with the odd pixel
// of the bars on the right and bottom; bars above and below for a wider world.
TEST(Warp, TheLetterboxIsWholePixelsCentredLeftAndTopFirst) {
  const std::array<Point2, 4> tall = letterboxed_corners(Rect2{0, 0, 640, 480}, 1001, 600);  // 800 x 600
  EXPECT_EQ(std::pair(tall[0].x, tall[0].y), std::pair(100.0, 0.0));
  EXPECT_EQ(std::pair(tall[1].x, tall[1].y), std::pair(900.0, 0.0));
  EXPECT_EQ(std::pair(tall[2].x, tall[2].y), std::pair(900.0, 600.0));
  EXPECT_EQ(std::pair(tall[3].x, tall[3].y), std::pair(100.0, 600.0));
  const std::array<Point2, 4> wide = letterboxed_corners(Rect2{100, 0, 800, 300}, 400, 301);  // 400 x 150
  EXPECT_EQ(std::pair(wide[0].x, wide[0].y), std::pair(0.0, 75.0));
  EXPECT_EQ(std::pair(wide[2].x, wide[2].y), std::pair(400.0, 225.0));
}

// resolve_warp refuses what cannot be drawn, with the reason; the corners must be numbers.
TEST(Warp, AnOutputOfNoSizeOrNonFiniteCornersDoesNotResolve) {
  std::string error;
  OutputDef def;
  EXPECT_FALSE(resolve_warp(def, 640, 480, 0, 300, error));
  EXPECT_EQ(error, "the output and its world rectangle must have a positive size");
  error.clear();
  EXPECT_FALSE(resolve_warp(def, 640, 480, 400, 0, error));
  EXPECT_EQ(error, "the output and its world rectangle must have a positive size");
  error.clear();
  def.world_rect = {0, 0, 0, 10};
  EXPECT_FALSE(resolve_warp(def, 640, 480, 400, 300, error));
  EXPECT_EQ(error, "the output and its world rectangle must have a positive size");
  def.world_rect = {0, 0, 10, 0};
  EXPECT_FALSE(resolve_warp(def, 640, 480, 400, 300, error));
  EXPECT_TRUE(resolve_warp(OutputDef{}, 640, 480, 1, 1, error).has_value()) << error;
  for (std::size_t k = 0; k < 8; ++k) {
    std::vector<double> corners = {0, 0, 100, 0, 100, 100, 0, 100};
    corners[k] = std::nan("");
    std::array<Point2, 4> c{};
    for (std::size_t i = 0; i < 4; ++i) c[i] = Point2{corners[2 * i], corners[2 * i + 1]};
    EXPECT_EQ(corner_pin_problem(c), "the corners must be finite numbers") << k;
  }
  // A corner on the line through its neighbours: no turn there, so no pin.
  EXPECT_NE(corner_pin_problem({Point2{0, 0}, Point2{50, 0}, Point2{100, 0}, Point2{0, 100}}), "");
}

// The mesh of a pin alone that needs no subdivision: per grid cell two triangles,
// (0,0) (1,0) (1,1) and (0,0) (1,1) (0,1), each vertex x, y, u, v.
TEST(Warp, TheMeshIsTwoTrianglesPerCellCornerByCorner) {
  OutputDef def = pinned({0, 0, 200, 0, 200, 100, 0, 100}, 200, 100);
  def.grid_size = {3, 2};
  def.grid = std::vector<double>(12, 0.0);
  const Warp warp = resolved(def, 200, 100);
  const WarpMesh mesh = build_warp_mesh(warp);
  EXPECT_EQ(mesh.subdivisions, 1);
  EXPECT_NEAR(mesh.max_error_px, 0.0, 1e-9);
  const std::vector<float> want = {0,   0,   0,    0, 100, 0,   0.5f, 0, 100, 100, 0.5f, 1, 0,   0,   0,    0,
                                   100, 100, 0.5f, 1, 0,   100, 0,    1, 100, 0,   0.5f, 0, 200, 0,   1,    0,
                                   200, 100, 1,    1, 100, 0,   0.5f, 0, 200, 100, 1,    1, 100, 100, 0.5f, 1};
  ASSERT_EQ(mesh.vertices.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(mesh.vertices[i], want[i], 1e-4) << i;
}

TEST(Warp, TheChecksNameTheKeyAtFault) {
  std::string key;
  EXPECT_NE(warp_problem(pinned({0, 0, 100, 100, 100, 0, 0, 100}), 640, 480, key), "");
  EXPECT_EQ(key, "corners");
  EXPECT_EQ(warp_problem(pinned({100, 0, 0, 0, 0, 100, 100, 100}), 640, 480, key), "") << "mirrored is fine";
  OutputDef grid = pinned({0, 0, 100, 0, 100, 100, 0, 100}, 100, 100);
  grid.grid_size = {2, 2};
  grid.grid = {0, -1, 0, 0, 0, 0, 0, 0};
  EXPECT_NE(warp_problem(grid, 640, 480, key), "");
  EXPECT_EQ(key, "grid");
  OutputDef world;
  world.world_rect = {600, 0, 100, 100};
  EXPECT_NE(warp_problem(world, 640, 480, key), "");
  EXPECT_EQ(key, "world_rect");
  std::vector<OutputDef> two(2);
  int other = -1;
  EXPECT_EQ(overlapping_output(two, other), 1);
  EXPECT_EQ(other, 0);
  two[0].display_rect = {0, 0, 100, 100};
  two[1].display_rect = {100, 0, 100, 100};
  EXPECT_EQ(overlapping_output(two, other), -1);
}

}  // namespace
}  // namespace curtain::render
