// render.style: the triangles of "shaded" and "textured" (cloth_mesh.hpp), their pictures
// through the CPU rasteriser and through GL against committed PNGs, what a tear and a fold
// show, the images kept across a bad reload, and the config refusing a bad image where it
// was named.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <string>
#include <thread>
#include <utility>

#include "cloth_mesh.hpp"
#include "curtain/config/load.hpp"
#include "curtain/render/cloth_images.hpp"
#include "curtain/render/image_file.hpp"
#include "curtain/sim/executor.hpp"
#include "curtain/sim/simulation.hpp"
#include "software_raster.hpp"
#include "tests/render/render_test_support.hpp"
#include "tests/sim/scene.hpp"

namespace curtain::render {
namespace {

using namespace testing;

std::string example(const std::string& name) { return std::string(CURTAIN_CONFIG_DIR) + "/" + name; }

// A magenta that nothing else in these pictures has: where it shows, the cloth's back does.
constexpr const char* kBackMagenta = "#ff00ff";

RenderDef style_def(const std::string& style, int w = 640, int h = 480) {
  RenderDef def = test_render_def(w, h);
  def.style = style;
  def.texture = example("textured.png");
  def.markers = false;  // GL markers are anti-aliased; compare the cloth alone
  return def;
}

RgbImage cpu_picture(const sim::ClothView& view, const RenderDef& def, const std::string& name) {
  ClothImages images;
  std::string error;
  EXPECT_TRUE(images.load(def, ImageLimits::of(def), error)) << error;
  RgbImage image = rasterise(view, resolve_style(def), def.window_width, def.window_height, images.texture.image(),
                             images.backdrop.image());
  EXPECT_TRUE(write_png(image, output_path(name), error)) << error;
  return image;
}

sim::ClothView at_rest_view() {
  sim::Simulation sim(sim::testing::default_scene(), 8);
  sim::ClothView view;
  sim::capture(sim, view);
  return view;
}

// The default curtain with a hand that takes the middle of its bottom edge up and over,
// to above the middle of the cloth, and holds it there: the lower part turns over onto
// the upper (its cells' winding flips). Deterministic.
sim::ClothView folded_curtain_view() {
  using sim::testing::kMs;
  sim::SimDef def = sim::testing::default_scene();
  def.tear.enabled = false;  // a fold, not a tear
  def.pointer.influence_radius = 40.0f;
  sim::Simulation sim(def, 8);
  sim::InlineExecutor executor;
  std::vector<sim::PointerSample> timeline;
  const std::int64_t start = 300 * kMs, duration = 1200 * kMs, period = 33'333'333;
  for (std::int64_t t = 0; t <= duration + 600 * kMs; t += period) {
    sim::PointerSample sample;
    sample.time_ns = start + t;
    const float f = std::min(1.0f, static_cast<float>(t) / static_cast<float>(duration));
    sample.x = 320.0f;
    sample.y = 300.0f - 200.0f * f;
    sample.action = sim::PointerAction::influence;
    timeline.push_back(sample);
  }
  sim::testing::run_frames(sim, executor, timeline, 140, [] { return std::int64_t{16'666'667}; });
  sim::ClothView view;
  sim::capture(sim, view);
  return view;
}

bool is_back_magenta(const std::uint8_t* p) {
  // Magenta times a shade: red equals blue, no green.
  return p[1] < 8 && p[0] > 40 && std::abs(static_cast<int>(p[0]) - static_cast<int>(p[2])) < 8;
}
std::size_t count_back(const RgbImage& image) {
  std::size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += is_back_magenta(pixel(image, x, y)) ? 1 : 0;
  return n;
}

// A tearing pointer's marker color, as the raster draws it for a ring of `radius` px.
Rgb8 tear_marker_rgb(float radius) { return to_rgb8(marker_look(sim::PointerAction::tear, 1.0f, radius).color); }

// Whether pixel (x, y) is exactly `c`.
bool is_exactly(const RgbImage& image, int x, int y, Rgb8 c) {
  const std::uint8_t* p = pixel(image, x, y);
  return p[0] == c.r && p[1] == c.g && p[2] == c.b;
}

// Pixels in [x0, x1) × [y0, y1) within `tolerance` per channel of `color`.
std::size_t count_near(const RgbImage& image, int x0, int y0, int x1, int y1, const std::uint8_t* color,
                       int tolerance) {
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = pixel(image, x, y);
      bool near = true;
      for (int k = 0; k < 3; ++k) near &= std::abs(static_cast<int>(p[k]) - static_cast<int>(color[k])) <= tolerance;
      n += near ? 1 : 0;
    }
  }
  return n;
}

// --- the mesh ---------------------------------------------------------------------

TEST(ClothMesh, TwoFrontFacingUnshadedTrianglesPerCellAtRest) {
  const sim::ClothView view = at_rest_view();
  ClothMesh mesh;
  mesh.build(view, false, 0.6f);
  ASSERT_EQ(mesh.triangles(), 2u * 80u * 56u);
  const std::vector<float>& v = mesh.vertices();
  float u_max = 0.0f, v_max = 0.0f;
  for (std::size_t i = 0; i < v.size(); i += kMeshFloatsPerVertex) {
    ASSERT_FLOAT_EQ(v[i + 4], 1.0f) << "vertex " << i / kMeshFloatsPerVertex;
    u_max = std::max(u_max, v[i + 2]);
    v_max = std::max(v_max, v[i + 3]);
  }
  EXPECT_FLOAT_EQ(u_max, 1.0f);
  EXPECT_FLOAT_EQ(v_max, 1.0f);
  // The first triangle is cell (0, 0)'s upper left: (0, 0), (0, 1), (1, 0) at rest.
  EXPECT_FLOAT_EQ(v[0], view.positions[0]);
  EXPECT_FLOAT_EQ(v[2], 0.0f);
  EXPECT_FLOAT_EQ(v[5 + 2], 1.0f / 80.0f);
  EXPECT_FLOAT_EQ(v[10 + 3], 1.0f / 56.0f);
}

TEST(ClothMesh, ATriangleNeedsBothOfItsLinks) {
  const sim::ClothView whole = at_rest_view();
  const auto C = static_cast<std::uint32_t>(whole.columns);
  auto without = [&](std::uint32_t a, std::uint32_t b) {
    sim::ClothView view = whole;
    for (std::size_t l = 0; l + 1 < view.links.size(); l += 2) {
      if (view.links[l] == a && view.links[l + 1] == b) {
        view.links.erase(view.links.begin() + static_cast<std::ptrdiff_t>(l),
                         view.links.begin() + static_cast<std::ptrdiff_t>(l) + 2);
        break;
      }
    }
    ClothMesh mesh;
    mesh.build(view, false, 0.6f);
    return mesh.triangles();
  };
  const std::size_t all = 2u * 80u * 56u;
  const std::uint32_t inner = 10 * C + 20;  // particle (10, 20)
  EXPECT_EQ(without(inner, inner + 1), all - 2) << "a horizontal link: the cells above and below it";
  EXPECT_EQ(without(inner, inner + C), all - 2) << "a vertical link: the cells left and right of it";
  EXPECT_EQ(without(0, 1), all - 1) << "a top-edge link borders one cell";
  sim::ClothView none = whole;
  none.links.clear();
  ClothMesh mesh;
  mesh.build(none, false, 0.6f);
  EXPECT_EQ(mesh.triangles(), 0u);
}

TEST(ClothMesh, TurnedOverIsNegativeAndCompressedIsDarker) {
  // One cell, 10 × 10 px at rest.
  sim::ClothView view;
  view.columns = 2;
  view.rows = 2;
  view.rest_dx = 10.0f;
  view.rest_dy = 10.0f;
  view.positions = {0, 0, 10, 0, 0, 10, 10, 10};
  view.links = {0, 1, 2, 3, 0, 2, 1, 3};
  ClothMesh mesh;
  mesh.build(view, false, 0.6f);
  ASSERT_EQ(mesh.triangles(), 2u);
  EXPECT_FLOAT_EQ(mesh.vertices()[4], 1.0f);
  // Squeezed to half its width: half the area, 1 - 0.6 · 0.5.
  view.positions = {0, 0, 5, 0, 0, 10, 5, 10};
  mesh.build(view, false, 0.6f);
  EXPECT_FLOAT_EQ(mesh.vertices()[4], 0.7f);
  EXPECT_FLOAT_EQ(mesh.vertices()[15 + 4], 0.7f);
  // Mirrored: the same area, the back side.
  view.positions = {0, 0, -10, 0, 0, 10, -10, 10};
  mesh.build(view, false, 0.6f);
  EXPECT_FLOAT_EQ(mesh.vertices()[4], -1.0f);
  EXPECT_FLOAT_EQ(mesh.vertices()[15 + 4], -1.0f);
  // Stretched: never brighter than 1. No shading: always 1.
  view.positions = {0, 0, 20, 0, 0, 10, 20, 10};
  mesh.build(view, false, 0.6f);
  EXPECT_FLOAT_EQ(mesh.vertices()[4], 1.0f);
  view.positions = {0, 0, 1, 0, 0, 10, 1, 10};
  mesh.build(view, false, 0.0f);
  EXPECT_FLOAT_EQ(mesh.vertices()[4], 1.0f);
  // A non-finite corner leaves its triangles out.
  view.positions = {0, 0, std::nanf(""), 0, 0, 10, 10, 10};
  mesh.build(view, false, 0.6f);
  EXPECT_EQ(mesh.triangles(), 0u);
}

// One cell's two triangles, corner by corner: (0,0), (1,0), (0,1) and (1,1), (0,1), (1,0),
// each vertex x, y, u, v, shade; interpolated between previous and positions by alpha
// (clamped to 0..1) when asked; nothing for a view whose sizes disagree.
TEST(ClothMesh, EachCellsTwoTrianglesAreItsCornersInOrderAtTheDrawnPositions) {
  sim::ClothView view;
  view.columns = 2;
  view.rows = 2;
  view.rest_dx = 10.0f;
  view.rest_dy = 10.0f;
  view.positions = {0, 0, 10, 0, 0, 10, 10, 10};
  view.previous = {20, 40, 30, 40, 20, 50, 30, 50};
  view.links = {1, 0, 3, 2, 2, 0, 3, 1};  // each link either way round
  view.alpha = 0.25f;
  ClothMesh mesh;
  mesh.build(view, false, 0.6f);
  EXPECT_EQ(mesh.vertices(), (std::vector<float>{0,  0,  0, 0, 1, 10, 0,  1, 0, 1, 0,  10, 0, 1, 1,  //
                                                 10, 10, 1, 1, 1, 0,  10, 0, 1, 1, 10, 0,  1, 0, 1}));
  mesh.build(view, true, 0.6f);  // a quarter of the way from previous: (15, 30) further up left
  ASSERT_EQ(mesh.triangles(), 2u);
  EXPECT_EQ((std::vector<float>{mesh.vertices()[0], mesh.vertices()[1], mesh.vertices()[5], mesh.vertices()[6]}),
            (std::vector<float>{15, 30, 25, 30}));
  view.alpha = 7.0f;  // clamped: the positions
  mesh.build(view, true, 0.6f);
  EXPECT_EQ(mesh.vertices()[0], 0.0f);
  view.alpha = -1.0f;  // clamped: the previous ones
  mesh.build(view, true, 0.6f);
  EXPECT_EQ(mesh.vertices()[0], 20.0f);
  view.previous.pop_back();  // no full previous frame: the positions
  mesh.build(view, true, 0.6f);
  EXPECT_EQ(mesh.vertices()[0], 0.0f);
  sim::ClothView wrong = view;
  wrong.positions.resize(6);
  mesh.build(wrong, false, 0.6f);
  EXPECT_EQ(mesh.triangles(), 0u) << "3 particles for a 2 x 2 grid";
  wrong = view;
  wrong.columns = 4;
  wrong.rows = 1;
  mesh.build(wrong, false, 0.6f);
  EXPECT_EQ(mesh.triangles(), 0u) << "one row has no cells";
  wrong.columns = 1;
  wrong.rows = 4;
  mesh.build(wrong, false, 0.6f);
  EXPECT_EQ(mesh.triangles(), 0u) << "one column has no cells";
  for (const auto& [columns, rows] : {std::pair{0, 5}, std::pair{5, 0}}) {
    sim::ClothView empty;
    empty.columns = columns;
    empty.rows = rows;
    mesh.build(empty, false, 0.6f);
    EXPECT_EQ(mesh.triangles(), 0u) << columns << " x " << rows;
  }
}

// A link from a row's last particle to the next row's first is no horizontal link, and a
// link naming a particle outside the grid is none at all.
TEST(ClothMesh, OnlyLinksBetweenGridNeighboursMakeCells) {
  sim::ClothView view;
  view.columns = 3;
  view.rows = 2;
  view.rest_dx = 10.0f;
  view.rest_dy = 10.0f;
  view.positions = {0, 0, 10, 0, 20, 0, 0, 10, 10, 10, 20, 10};
  // Cell (0, 0)'s upper triangle needs 0-1 and 0-3, its lower one 3-4 and 1-4: the wrap
  // 2-3 is not 3-4, and the stray 4-9 and 1-5 (not neighbours) make nothing.
  view.links = {0, 1, 0, 3, 2, 3, 1, 4, 4, 9, 1, 5};
  ClothMesh mesh;
  mesh.build(view, false, 0.6f);
  EXPECT_EQ(mesh.triangles(), 1u);
  view.links = {2, 3, 3, 4, 1, 4, 4, 9};  // the lower triangle of cell (0, 0) needs 3-4 and 1-4
  mesh.build(view, false, 0.6f);
  ASSERT_EQ(mesh.triangles(), 1u);
  EXPECT_EQ(mesh.vertices()[0], 10.0f) << "its first corner is (1, 1)";
  EXPECT_EQ(mesh.vertices()[1], 10.0f);
}

// fold_shading outside 0..1 is clamped; a collapsed triangle keeps 1/1024 of its light;
// a rest area that is not a positive finite number means no shading.
TEST(ClothMesh, ShadeClampsFoldShadingAndNeverReachesBlack) {
  EXPECT_FLOAT_EQ(triangle_shade(50.0f, 100.0f, 2.0f), 0.5f);
  EXPECT_FLOAT_EQ(triangle_shade(50.0f, 100.0f, -1.0f), 1.0f);
  EXPECT_FLOAT_EQ(triangle_shade(25.0f, 100.0f, 0.5f), 0.625f);
  EXPECT_FLOAT_EQ(triangle_shade(0.0f, 100.0f, 1.0f), 1.0f / 1024.0f);
  EXPECT_FLOAT_EQ(triangle_shade(-0.0001f, 100.0f, 1.0f), -1.0f / 1024.0f);
  EXPECT_FLOAT_EQ(triangle_shade(-50.0f, 100.0f, 1.0f), -0.5f);
  EXPECT_FLOAT_EQ(triangle_shade(200.0f, 100.0f, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(triangle_shade(5.0f, -100.0f, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(triangle_shade(5.0f, std::numeric_limits<float>::infinity(), 1.0f), 1.0f);
}

TEST(ClothMesh, ShadeKeepsItsSignWhenFullyCollapsed) {
  EXPECT_GT(triangle_shade(0.0f, 100.0f, 1.0f), 0.0f);
  EXPECT_LT(triangle_shade(-0.0001f, 100.0f, 1.0f), 0.0f);
  EXPECT_FLOAT_EQ(triangle_shade(50.0f, 0.0f, 1.0f), 1.0f) << "no rest area: no shading";
}

// --- the CPU picture ----------------------------------------------------------------

// The top-left rule on edges exactly through pixel centres: one cell whose corners are
// all on pixel centres, drawn at scale 1, with its two triangles of different areas (so
// different shades). Triangle A = (10.5, 10.5), (20.5, 10.5), (10.5, 20.5); triangle B =
// (20.5, 30.5), (10.5, 20.5), (20.5, 10.5). A pixel whose centre is on an edge belongs to
// the triangle whose top or left edge it is: A keeps its top and left edges, B its edge
// shared with A (the diagonal x + y = 31) and its lower left one (y - x = 10), and neither
// keeps its right edge (x = 20.5 for B, the diagonal for A). Every pixel is then A's, B's
// or the background's exactly as those half-open sets say: no gap, no pixel drawn twice.
TEST(SoftwareRaster, EdgesThroughPixelCentresFollowTheTopLeftRule) {
  sim::ClothView view;
  view.world_width = 64.0f;
  view.world_height = 48.0f;
  view.columns = 2;
  view.rows = 2;
  view.rest_dx = 20.0f;
  view.rest_dy = 20.0f;
  view.positions = {10.5f, 10.5f, 20.5f, 10.5f, 10.5f, 20.5f, 20.5f, 30.5f};
  view.links = {0, 1, 2, 3, 0, 2, 1, 3};
  Style style;
  style.cloth = ClothStyle::shaded;
  style.markers = false;
  const RgbImage image = rasterise(view, style, 64, 48);
  auto in_a = [](int i, int j) { return i >= 10 && j >= 10 && i + j <= 29; };
  auto in_b = [](int i, int j) { return i <= 19 && i + j >= 30 && j <= i + 10; };
  const std::uint8_t* a = pixel(image, 12, 12);
  const std::uint8_t* b = pixel(image, 18, 25);
  const Rgb8 bytes = to_rgb8(style.background);
  const std::uint8_t background[3] = {bytes.r, bytes.g, bytes.b};
  ASSERT_NE(std::memcmp(a, b, 3), 0) << "A (area 50) and B (area 100) are shaded apart";
  ASSERT_NE(std::memcmp(a, background, 3), 0);
  std::size_t count_a = 0, count_b = 0, wrong = 0;
  for (int j = 0; j < image.height; ++j) {
    for (int i = 0; i < image.width; ++i) {
      const std::uint8_t* want = in_a(i, j) ? a : in_b(i, j) ? b : background;
      const std::uint8_t* got = pixel(image, i, j);
      count_a += std::memcmp(got, a, 3) == 0;
      count_b += std::memcmp(got, b, 3) == 0;
      if (std::memcmp(got, want, 3) != 0 && ++wrong <= 5) {
        ADD_FAILURE() << "pixel (" << i << ", " << j << ") is not "
                      << (want == a   ? "A's"
                          : want == b ? "B's"
                                      : "empty");
      }
    }
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(count_a, 55u);
  EXPECT_EQ(count_b, 100u);
}

sim::ClothView one_link(float x0, float y0, float x1, float y1, float world_w = 64.0f, float world_h = 48.0f) {
  sim::ClothView view;
  view.world_width = world_w;
  view.world_height = world_h;
  view.columns = 2;
  view.rows = 1;
  view.positions = {x0, y0, x1, y1};
  view.links = {0, 1};
  return view;
}

std::vector<std::pair<int, int>> dark_pixels(const RgbImage& image) {
  std::vector<std::pair<int, int>> out;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (pixel(image, x, y)[0] < 128) out.emplace_back(x, y);
  return out;
}

// "lines": a 1 px line lights one pixel per step along its major axis, both ends
// included, each within half a pixel of the true line, in all eight directions.
TEST(SoftwareRaster, AThinLineLightsOnePixelPerStepOnTheLineInEveryDirection) {
  Style style;
  style.markers = false;
  const int ends[][2] = {{7, 0},  {7, 3},   {7, 7},   {3, 7},   {0, 7},  {-3, 7}, {-7, 7}, {-7, 3},
                         {-7, 0}, {-7, -3}, {-7, -7}, {-3, -7}, {0, -7}, {3, -7}, {7, -7}, {7, -3}};
  for (const auto& [dx, dy] : ends) {
    const float x0 = 20.5f, y0 = 20.5f, x1 = x0 + static_cast<float>(dx), y1 = y0 + static_cast<float>(dy);
    const std::vector<std::pair<int, int>> lit = dark_pixels(rasterise(one_link(x0, y0, x1, y1), style, 64, 48));
    EXPECT_EQ(lit.size(), static_cast<std::size_t>(std::max(std::abs(dx), std::abs(dy)) + 1)) << dx << ", " << dy;
    EXPECT_NE(std::find(lit.begin(), lit.end(), std::pair(20, 20)), lit.end()) << dx << ", " << dy;
    EXPECT_NE(std::find(lit.begin(), lit.end(), std::pair(20 + dx, 20 + dy)), lit.end()) << dx << ", " << dy;
    for (const auto& [x, y] : lit) {
      // Distance along the minor axis from the line through the two pixel centres.
      const double t = std::abs(dx) >= std::abs(dy) ? (x - 20.0) / dx : (y - 20.0) / dy;
      const double off = std::abs(dx) >= std::abs(dy) ? y - (20.0 + t * dy) : x - (20.0 + t * dx);
      EXPECT_LE(std::abs(off), 0.5) << "pixel " << x << ", " << y << " of " << dx << ", " << dy;
      EXPECT_TRUE(t >= 0.0 && t <= 1.0) << "pixel " << x << ", " << y << " of " << dx << ", " << dy;
    }
  }
}

// A wider line is a square brush of round(line_width) px: odd sizes centred on the pixel,
// even ones reaching one pixel further right and down.
TEST(SoftwareRaster, TheBrushIsASquareOfTheLineWidthAroundEachPixel) {
  Style style;
  style.markers = false;
  const std::pair<float, std::vector<int>> brushes[] = {
      {1.0f, {0}}, {2.0f, {0, 1}}, {3.0f, {-1, 0, 1}}, {4.0f, {-1, 0, 1, 2}}, {4.6f, {-2, -1, 0, 1, 2}}};
  for (const auto& [width, offsets] : brushes) {
    style.line_width = width;
    std::vector<std::pair<int, int>> want;
    for (const int dy : offsets)
      for (const int dx : offsets) want.emplace_back(30 + dx, 20 + dy);
    std::sort(want.begin(), want.end(),
              [](auto a, auto b) { return std::pair(a.second, a.first) < std::pair(b.second, b.first); });
    EXPECT_EQ(dark_pixels(rasterise(one_link(30.5f, 20.5f, 30.5f, 20.5f), style, 64, 48)), want) << width;
  }
}

// A world of another aspect is drawn in the middle, the bars in the letterbox color and
// the box in the background; a backdrop fills the box, mixed between its texel centres.
TEST(SoftwareRaster, TheBarsAreTheLetterboxColorAndTheBackdropFillsTheBox) {
  Style style;
  style.markers = false;
  style.background = to_color({200, 210, 220});
  style.letterbox = to_color({10, 20, 30});
  const sim::ClothView view = one_link(-50, -50, -50, -50, 64.0f, 32.0f);  // 64 x 48: 8 rows of bars each side
  const RgbImage image = rasterise(view, style, 64, 48);
  for (int y = 0; y < 48; ++y) {
    const std::vector<int> want = y < 8 || y >= 40 ? std::vector<int>{10, 20, 30} : std::vector<int>{200, 210, 220};
    for (const int x : {0, 63})
      EXPECT_EQ((std::vector<int>{pixel(image, x, y)[0], pixel(image, x, y)[1], pixel(image, x, y)[2]}), want)
          << x << ", " << y;
  }
  // A wide brush on the box's last row and last column paints up to the box, never the
  // bars below it or (past the image's right side) the next row's first pixels.
  style.line_width = 5.0f;
  const RgbImage bottom = rasterise(one_link(10.5f, 31.5f, 50.5f, 31.5f, 64.0f, 32.0f), style, 64, 48);
  EXPECT_LT(pixel(bottom, 30, 39)[0], 128);
  for (const int y : {40, 41}) EXPECT_EQ(pixel(bottom, 30, y)[2], 30) << "bar row " << y;
  const RgbImage right = rasterise(one_link(63.5f, 10.5f, 63.5f, 20.5f, 64.0f, 32.0f), style, 64, 48);
  for (int y = 16; y <= 30; ++y) {
    EXPECT_LT(pixel(right, 63, y)[0], 128) << y;
    for (const int x : {0, 1}) EXPECT_EQ(pixel(right, x, y)[0], 200) << x << ", " << y;
  }
  style.line_width = 1.0f;
  RgbImage backdrop;
  backdrop.width = 2;
  backdrop.height = 1;
  backdrop.pixels = {0, 200, 40, 100, 0, 40};
  const RgbImage over = rasterise(one_link(-50, -50, -50, -50, 4.0f, 2.0f), style, 4, 4, nullptr, &backdrop);
  const int red[] = {0, 25, 75, 100};
  for (int x = 0; x < 4; ++x) {
    EXPECT_EQ(pixel(over, x, 0)[2], 30) << "a bar, column " << x;
    EXPECT_EQ(pixel(over, x, 1)[0], red[x]) << "column " << x;
    EXPECT_EQ(pixel(over, x, 2)[0], red[x]) << "column " << x;
    EXPECT_EQ(pixel(over, x, 2)[1], 200 - 2 * red[x]) << "column " << x;
  }
}

// A pointer's marker: a dot of the pixels whose centres are within kMarkerDotRadiusPx of
// it, in its action's color, and a ring at least kMarkerMinRingPx out; with markers off,
// nothing.
TEST(SoftwareRaster, AMarkersDotIsThePixelsWithinItsRadiusAndItsRingLiesOutside) {
  sim::ClothView view = one_link(-50, -50, -50, -50);
  view.pointers.push_back(sim::PointerMarker{0, 20.5f, 20.5f, sim::PointerAction::tear});
  view.influence_radius = 1.0f;
  view.tear_radius = 1.0f;  // a ring smaller than the least: drawn at 4 px
  Style style;
  const RgbImage image = rasterise(view, style, 64, 48);
  const Rgb8 red = tear_marker_rgb(1.0f);
  auto is_red = [&](int x, int y) { return is_exactly(image, x, y, red); };
  for (int dy = -3; dy <= 3; ++dy) {
    for (int dx = -3; dx <= 3; ++dx) {
      const int d2 = dx * dx + dy * dy;
      if (d2 <= 4) {
        EXPECT_TRUE(is_red(20 + dx, 20 + dy)) << "dot " << dx << ", " << dy;
      }
      if (d2 > 4 && d2 < 9) {
        EXPECT_FALSE(is_red(20 + dx, 20 + dy)) << "between dot and ring " << dx << ", " << dy;
      }
    }
  }
  EXPECT_TRUE(is_red(24, 20)) << "the ring, 4 px right";
  EXPECT_TRUE(is_red(20, 24)) << "the ring, 4 px down";
  EXPECT_FALSE(is_red(25, 20));
  style.markers = false;
  EXPECT_EQ(count_different(rasterise(view, style, 64, 48), rasterise(one_link(-50, -50, -50, -50), style, 64, 48)),
            0u);
}

// A marker off its pixel's centre: the dot is the pixels whose centres are within
// kMarkerDotRadiusPx of the pointer itself, in x and y alike (not mirrored about the pixel
// it is in), and the ring is closed, every one of its pixels a ring's radius out.
TEST(SoftwareRaster, AnOffCentreMarkersDotAndRingAreRoundTheExactPointer) {
  constexpr float kRing = 8.0f;  // the tear radius in world px, here 1 px each
  for (const auto& [cx, cy] : {std::pair{20.2f, 20.8f}, std::pair{20.9f, 20.1f}, std::pair{20.8f, 20.3f}}) {
    sim::ClothView view = one_link(-50, -50, -50, -50);
    view.pointers.push_back(sim::PointerMarker{0, cx, cy, sim::PointerAction::tear});
    view.influence_radius = 1.0f;
    view.tear_radius = kRing;
    const RgbImage image = rasterise(view, Style{}, 64, 48);
    const Rgb8 red = tear_marker_rgb(kRing);
    auto is_red = [&](int x, int y) { return is_exactly(image, x, y, red); };
    const std::string at = "a pointer at " + std::to_string(cx) + ", " + std::to_string(cy);
    for (int y = 17; y <= 24; ++y) {
      for (int x = 17; x <= 24; ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        const bool in_dot = dx * dx + dy * dy <= double{kMarkerDotRadiusPx} * kMarkerDotRadiusPx;
        EXPECT_EQ(is_red(x, y), in_dot) << at << ": pixel " << x << ", " << y;
      }
    }
    int ring_pixels = 0;
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 64; ++x) {
        const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
        if (!is_red(x, y) || d <= kMarkerDotRadiusPx + 1.0) continue;
        ++ring_pixels;
        EXPECT_NEAR(d, kRing, 1.0) << at << ": a ring pixel at " << x << ", " << y;
      }
    }
    EXPECT_GE(ring_pixels, 40) << at << ": about one pixel per pixel of circumference";
    for (int k = 0; k < 360; ++k) {
      const double angle = k * std::numbers::pi / 180.0;
      const int x = static_cast<int>(std::floor(cx + kRing * std::cos(angle)));
      const int y = static_cast<int>(std::floor(cy + kRing * std::sin(angle)));
      bool near = false;
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) near = near || is_red(x + ox, y + oy);
      EXPECT_TRUE(near) << at << ": a gap in the ring at " << k << " degrees";
    }
  }
}

// "lines" at the box's edges: a link along the last column or row of pixels is drawn
// whole, and a wide line centred just outside the box still paints the box's edge (its
// brush reaches in), as the GL viewport clips a line, not its centre.
TEST(SoftwareRaster, LinksOnAndJustOutsideTheBoxsEdgesAreDrawnUpToIt) {
  auto picture = [](std::vector<float> positions, float line_width) {
    sim::ClothView view;
    view.world_width = 64.0f;
    view.world_height = 48.0f;
    view.columns = 2;
    view.rows = 1;
    view.positions = std::move(positions);
    view.links = {0, 1};
    Style style;
    style.markers = false;
    style.line_width = line_width;
    return rasterise(view, style, 64, 48);
  };
  auto dark = [](const RgbImage& image, int x, int y) { return pixel(image, x, y)[0] < 128; };
  const RgbImage last_column = picture({63.5f, 5.5f, 63.5f, 40.5f}, 1.0f);
  const RgbImage last_row = picture({2.5f, 47.5f, 60.5f, 47.5f}, 1.0f);
  for (int y = 5; y <= 40; ++y) EXPECT_TRUE(dark(last_column, 63, y)) << "column 63, row " << y;
  for (int x = 2; x <= 60; ++x) EXPECT_TRUE(dark(last_row, x, 47)) << "row 47, column " << x;
  const RgbImage outside = picture({64.5f, 5.5f, 64.5f, 40.5f}, 3.0f);
  for (int y = 5; y <= 40; ++y) EXPECT_TRUE(dark(outside, 63, y)) << "the brush's inner column, row " << y;
  EXPECT_FALSE(dark(outside, 62, 20)) << "a 3 px brush centred at x = 64 reaches x = 63, no further";
}

// "lines" with a link whose end is not a number, or so far out that its pixel is not
// finite (a cloth gone wild, bounds off): that link draws nothing, whichever of its four
// coordinates it is and whatever the brush, and every other link draws as it would alone.
TEST(SoftwareRaster, ALinkWithANonFiniteEndDrawsNothingAndTheOthersDrawAsAlone) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  constexpr float kOverflows = 3e38f;  // finite in the world, infinite once scaled to pixels
  const std::vector<float> good = {10.5f, 20.5f, 100.5f, 20.5f, 50.5f, 5.5f, 50.5f, 90.5f};
  auto picture = [](const std::vector<float>& positions, std::size_t links, float line_width) {
    sim::ClothView view;
    view.world_width = 64.0f;  // drawn at twice its size: kOverflows overflows
    view.world_height = 48.0f;
    view.columns = static_cast<int>(positions.size() / 2);
    view.rows = 1;
    view.positions = positions;
    for (std::uint32_t l = 0; l < links; ++l) view.links.insert(view.links.end(), {2 * l, 2 * l + 1});
    Style style;
    style.markers = false;
    style.line_width = line_width;
    return rasterise(view, style, 128, 96);
  };
  for (const float line_width : {1.0f, 3.0f}) {
    const RgbImage alone = picture(good, 2, line_width);
    ASSERT_GT(count_dark(alone), 100u);
    for (int coordinate = 0; coordinate < 4; ++coordinate) {
      for (const float bad : {kNaN, kInf, -kInf, kOverflows, -kOverflows}) {
        std::vector<float> positions = good;
        // A third link from (30, 40) to (40, 30), one of its coordinates made bad.
        std::vector<float> third = {30.5f, 40.5f, 40.5f, 30.5f};
        third[static_cast<std::size_t>(coordinate)] = bad;
        positions.insert(positions.end(), third.begin(), third.end());
        EXPECT_EQ(count_different(picture(positions, 3, line_width), alone), 0u)
            << "coordinate " << coordinate << " = " << bad << ", line width " << line_width;
      }
    }
  }
}

// The committed PNGs are the pictures as they were looked at; regenerate with
// CURTAIN_UPDATE_GOLDEN=1 (then look at them).
void expect_golden(const RgbImage& actual, const std::string& golden_name, const std::string& actual_name) {
  const std::string file = golden_path(golden_name);
  if (const char* update = std::getenv("CURTAIN_UPDATE_GOLDEN"); update != nullptr && *update == '1') {
    std::string error;
    ASSERT_TRUE(write_png(actual, file, error)) << error;
    GTEST_SKIP() << "wrote " << file;
  }
  const auto golden = load_png(file);
  ASSERT_TRUE(golden.has_value()) << "missing golden " << file;
  ASSERT_EQ(actual.width, golden->width);
  ASSERT_EQ(actual.height, golden->height);
  const std::size_t different = count_different(actual, *golden);
  EXPECT_EQ(different, 0u) << different << " pixels differ from " << file << "; the actual picture is "
                           << output_path(actual_name);
}

RenderDef torn_def(const std::string& style) {
  RenderDef def = style_def(style);
  def.backdrop = example("backdrop.png");
  return def;
}

TEST(StyleHeadless, ShadedMatchesCommittedPng) {
  const RgbImage image = cpu_picture(torn_curtain_view(), torn_def("shaded"), "style_shaded_cpu");
  expect_golden(image, "headless_shaded_640x480", "style_shaded_cpu");
}

TEST(StyleHeadless, TexturedMatchesCommittedPng) {
  const RgbImage image = cpu_picture(torn_curtain_view(), torn_def("textured"), "style_textured_cpu");
  expect_golden(image, "headless_textured_640x480", "style_textured_cpu");
}

TEST(StyleHeadless, LinesIsTheDefaultPicture) {
  const sim::ClothView view = torn_curtain_view();
  RenderDef lines;
  lines.style = "lines";
  EXPECT_EQ(rasterise(view, resolve_style(lines), 640, 480).pixels,
            rasterise(view, resolve_style(RenderDef{}), 640, 480).pixels);
  // And a style really changes the picture (the shaded cloth fills its cells).
  EXPECT_GT(count_different(rasterise(view, resolve_style(lines), 640, 480),
                            rasterise(view, resolve_style(style_def("shaded")), 640, 480)),
            50'000u);
}

// The slit the hand tore: the texture has no blue-wall color, so the backdrop's color
// there means the hole shows what is behind.
void expect_hole_shows(const RgbImage& image, const std::uint8_t* behind, const char* what) {
  const std::size_t in_slit = count_near(image, static_cast<int>(kSlitX) - 2, static_cast<int>(kSlitFromY) + 20,
                                         static_cast<int>(kSlitX) + 2, static_cast<int>(kSlitToY) - 20, behind, 24);
  const std::size_t band = 4u * static_cast<std::size_t>(kSlitToY - kSlitFromY - 40.0f);
  EXPECT_GT(in_slit, band * 7 / 10) << what << " through the tear: " << in_slit << " of " << band << " pixels";
  // Intact cloth away from the slit covers it.
  EXPECT_LT(count_near(image, 150, 60, 250, 200, behind, 24), 200u) << what << " where the cloth is whole";
}

TEST(StyleHeadless, ATearShowsTheBackdropOrTheBackground) {
  const sim::ClothView view = torn_curtain_view();
  for (const char* style : {"shaded", "textured"}) {
    RenderDef def = torn_def(style);
    const RgbImage with_backdrop = cpu_picture(view, def, std::string("tear_backdrop_") + style);
    // The backdrop's wall near the slit (its top-left quarter is plain dark blue).
    const std::uint8_t wall[3] = {pixel(with_backdrop, 5, 150)[0], pixel(with_backdrop, 5, 150)[1],
                                  pixel(with_backdrop, 5, 150)[2]};
    EXPECT_LT(wall[0], 40) << "the backdrop is in the corner";
    expect_hole_shows(with_backdrop, wall, style);
    def.backdrop.clear();
    def.background = "#00ff00";
    const std::uint8_t green[3] = {0, 255, 0};
    expect_hole_shows(cpu_picture(view, def, std::string("tear_background_") + style), green, style);
  }
}

TEST(StyleHeadless, AFoldShowsTheBackColor) {
  const sim::ClothView view = folded_curtain_view();
  ClothMesh mesh;
  mesh.build(view, false, 0.6f);
  std::size_t back = 0;
  for (std::size_t i = 4; i < mesh.vertices().size(); i += 3 * kMeshFloatsPerVertex) back += mesh.vertices()[i] < 0.0f;
  EXPECT_GT(back, 100u) << "the scripted hand should turn part of the cloth over";
  for (const char* style : {"shaded", "textured"}) {
    RenderDef def = style_def(style);
    def.back_color = kBackMagenta;
    const RgbImage image = cpu_picture(view, def, std::string("fold_") + style);
    EXPECT_GT(count_back(image), 300u) << style;
    def.back_color.clear();  // the front darkened: no magenta anywhere
    EXPECT_EQ(count_back(cpu_picture(view, def, std::string("fold_dark_") + style)), 0u) << style;
  }
  // Unfolded, nothing shows its back.
  RenderDef def = style_def("shaded");
  def.back_color = kBackMagenta;
  EXPECT_EQ(count_back(cpu_picture(at_rest_view(), def, "fold_none")), 0u);
}

TEST(StyleHeadless, TheTextureMovesWithTheCloth) {
  // The sun of textured.png is at 68 %, 72 % of the image: on the cloth at rest that is
  // 120 + 0.68 · 400, 25 + 0.72 · 280 in world px (3 px off, clear of a grid line). Shift
  // the cloth and it follows.
  sim::ClothView view = at_rest_view();
  RenderDef def = style_def("textured");
  def.fold_shading = 0.0f;
  const RgbImage rest = cpu_picture(view, def, "texture_rest");
  const int sx = static_cast<int>(120.0f + 0.68f * 400.0f) + 3, sy = static_cast<int>(25.0f + 0.72f * 280.0f) + 3;
  const std::uint8_t* sun = pixel(rest, sx, sy);
  EXPECT_GT(sun[0] + sun[1] + sun[2], 3 * 220) << "the sun is bright";
  for (std::size_t i = 0; i < view.positions.size(); i += 2) view.positions[i] += 37.0f;
  const RgbImage moved = cpu_picture(view, def, "texture_moved");
  const std::uint8_t* followed = pixel(moved, sx + 37, sy);
  EXPECT_EQ(std::vector<std::uint8_t>(sun, sun + 3), std::vector<std::uint8_t>(followed, followed + 3));
}

TEST(StyleHeadless, AnUnreadableImageFailsTheScreenshotNamingItsKey) {
  RenderDef def = style_def("textured");
  def.texture = "/nonexistent/curtain.png";
  std::string error;
  EXPECT_FALSE(write_headless_png(at_rest_view(), def, 64, 48, output_path("no_texture"), error));
  EXPECT_NE(error.find("render.texture: cannot read image /nonexistent/curtain.png: no such file"), std::string::npos)
      << error;
}

// --- the window ---------------------------------------------------------------------

std::optional<RgbImage> gl_picture(const sim::ClothView& view, const RenderDef& def, const std::string& name) {
  auto window = open_window(def, 640.0f, 480.0f);
  if (window == nullptr) return std::nullopt;
  auto image = draw_and_capture(*window, view, name);
  EXPECT_EQ(window->gl_errors(), 0u);
  return image;
}

// GL and the CPU fill the same pixels with the same colors, up to rounding (bilinear
// weights in 8 bits in llvmpipe) and the odd pixel on an edge.
void expect_like_the_cpu(const RgbImage& gl, const RgbImage& cpu, const char* what) {
  ASSERT_EQ(gl.width, cpu.width);
  ASSERT_EQ(gl.height, cpu.height);
  std::size_t far = 0;
  for (std::size_t i = 0; i < gl.pixels.size(); i += 3) {
    int worst = 0;
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, std::abs(static_cast<int>(gl.pixels[i + k]) - static_cast<int>(cpu.pixels[i + k])));
    far += worst > 8 ? 1 : 0;
  }
  EXPECT_LT(far, gl.pixels.size() / 3 / 200) << what << ": " << far << " pixels differ by more than 8 levels";
  // The figure docs/configuration.md quotes (Styles, "Headless").
  std::printf("%s: GL and CPU differ by more than 8 levels in %zu of %zu pixels, at all in %zu\n", what, far,
              gl.pixels.size() / 3, count_different(gl, cpu));
}

TEST(StyleWindow, ShadedMatchesCommittedPngAndTheCpu) {
  const RenderDef def = torn_def("shaded");
  const auto gl = gl_picture(torn_curtain_view(), def, "style_shaded_gl");
  ASSERT_TRUE(gl.has_value());
  expect_like_the_cpu(*gl, cpu_picture(torn_curtain_view(), def, "style_shaded_cpu2"), "shaded");
  expect_golden(*gl, "gl_shaded_640x480", "style_shaded_gl");
}

TEST(StyleWindow, TexturedMatchesCommittedPngAndTheCpu) {
  const RenderDef def = torn_def("textured");
  const auto gl = gl_picture(torn_curtain_view(), def, "style_textured_gl");
  ASSERT_TRUE(gl.has_value());
  expect_like_the_cpu(*gl, cpu_picture(torn_curtain_view(), def, "style_textured_cpu2"), "textured");
  expect_golden(*gl, "gl_textured_640x480", "style_textured_gl");
}

TEST(StyleWindow, ATearShowsTheBackdropAndAFoldTheBack) {
  const auto torn = gl_picture(torn_curtain_view(), torn_def("textured"), "gl_tear_backdrop");
  ASSERT_TRUE(torn.has_value());
  const std::uint8_t wall[3] = {pixel(*torn, 5, 150)[0], pixel(*torn, 5, 150)[1], pixel(*torn, 5, 150)[2]};
  expect_hole_shows(*torn, wall, "GL textured");
  RenderDef def = style_def("textured");
  def.back_color = kBackMagenta;
  const auto folded = gl_picture(folded_curtain_view(), def, "gl_fold");
  ASSERT_TRUE(folded.has_value());
  EXPECT_GT(count_back(*folded), 300u);
}

TEST(StyleWindow, AReloadThatCannotReadTheImageKeepsTheLastGoodOne) {
  auto window = open_window(style_def("textured"), 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = at_rest_view();
  const auto before = draw_and_capture(*window, view, "reload_before");
  RenderDef bad = style_def("textured");
  bad.texture = "/nonexistent/curtain.png";
  window->apply(bad);
  EXPECT_NE(window->diagnostics().image_error.find("render.texture: cannot read image /nonexistent/curtain.png"),
            std::string::npos)
      << window->diagnostics().image_error;
  const auto after = draw_and_capture(*window, view, "reload_after");
  ASSERT_TRUE(before.has_value() && after.has_value());
  EXPECT_EQ(count_different(*before, *after), 0u) << "the cloth kept its texture";
  // A good image again clears the error; "lines" drops the texture.
  window->apply(style_def("textured"));
  EXPECT_EQ(window->diagnostics().image_error, "");
  window->apply(style_def("lines"));
  const auto lines = draw_and_capture(*window, view, "reload_lines");
  ASSERT_TRUE(lines.has_value());
  EXPECT_GT(count_dark(*lines), 10'000u);
  EXPECT_EQ(window->gl_errors(), 0u);
}

// Polls the window until its loader has nothing under way (at most 10 s).
bool wait_for_images(Window& window) {
  std::vector<WindowEvent> ignored;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  do {
    window.poll(ignored);
    if (!window.diagnostics().images_loading) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  } while (std::chrono::steady_clock::now() < give_up);
  return false;
}

TEST(StyleWindow, AChangedTextureIsReadOffTheFrameLoopAndABadOneIsToldOnce) {
  auto window = open_window(style_def("textured"), 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = at_rest_view();
  const auto before = draw_and_capture(*window, view, "loader_before");
  // Another image: apply() returns at once, a later poll() puts it on the cloth.
  RenderDef other = style_def("textured");
  other.texture = example("backdrop.png");
  window->apply(other);
  ASSERT_TRUE(wait_for_images(*window));
  const auto after = draw_and_capture(*window, view, "loader_after");
  ASSERT_TRUE(before.has_value() && after.has_value());
  EXPECT_GT(count_different(*before, *after), 10'000u) << "the new texture is on the cloth";
  EXPECT_TRUE(window->take_image_problems().empty());
  // A copy of it cut short (its header intact, as the config's check at a setting reads it).
  std::ifstream in(example("backdrop.png"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = output_path("loader_cut");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  RenderDef bad = style_def("textured");
  bad.texture = cut;
  for (int i = 0; i < 3; ++i) {  // asked again and again, as each later setting asks
    window->apply(bad);
    ASSERT_TRUE(wait_for_images(*window));
  }
  const std::vector<std::string> problems = window->take_image_problems();
  ASSERT_EQ(problems.size(), 1u) << "told once";
  EXPECT_EQ(problems[0].rfind("render.texture: cannot read image " + cut + ": truncated: its IDAT chunk", 0), 0u)
      << problems[0];
  const auto kept = draw_and_capture(*window, view, "loader_kept");
  ASSERT_TRUE(kept.has_value());
  EXPECT_EQ(count_different(*after, *kept), 0u) << "the last good texture stays";
  EXPECT_EQ(window->gl_errors(), 0u);
}

TEST(StyleWindow, OpeningWithAnUnreadableImageFailsNamingItsKey) {
  RenderDef def = style_def("textured");
  def.texture = "/nonexistent/curtain.png";
  std::string error;
  EXPECT_EQ(Window::open(def, 640.0f, 480.0f, error), nullptr);
  EXPECT_NE(error.find("render.texture: cannot read image"), std::string::npos) << error;
}

// --- the config ---------------------------------------------------------------------

class StyleConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(CURTAIN_RENDER_OUTPUT_DIR) / "style_config";
    std::filesystem::create_directories(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(StyleConfig, AMissingTextureIsRefusedAtItsLine) {
  const std::string path = write("missing.toml", "[render]\nstyle = \"textured\"\ntexture = \"nope.png\"\n");
  const config::LoadResult r = config::load(path, {});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].str(),
            path + ":3:11: render.texture: cannot read image " + (dir_ / "nope.png").string() + ": no such file");
}

TEST_F(StyleConfig, ARelativeImageIsFoundNextToTheConfig) {
  std::filesystem::copy_file(example("textured.png"), dir_ / "cloth.png",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string path = write("relative.toml", "[render]\nstyle = \"textured\"\ntexture = \"cloth.png\"\n");
  const config::LoadResult r = config::load(path, {});
  ASSERT_TRUE(r.ok()) << r.errors[0].str();
  EXPECT_EQ(r.config.render.texture, (dir_ / "cloth.png").string());
}

TEST_F(StyleConfig, NotAnImageTooLargeAndMissingAreRefused) {
  write("text.png", "not an image at all\n");
  // A PNG whose header says 20000 × 10 (and nothing else): refused from the header,
  // before any decoding.
  std::string big("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x4e\x20\0\0\0\x0a\x08\x02\0\0\0\xde\x11\xf9\x1a", 33);
  write("big.png", big);
  const std::string path =
      write("bad.toml", "[render]\nstyle = \"textured\"\ntexture = \"text.png\"\nbackdrop = \"big.png\"\n");
  const config::LoadResult r = config::load(path, {});
  ASSERT_EQ(r.errors.size(), 2u);
  EXPECT_NE(r.errors[0].str().find(path + ":3:11: render.texture: cannot read image"), std::string::npos);
  EXPECT_NE(r.errors[0].str().find("not a PNG or JPEG file"), std::string::npos) << r.errors[0].str();
  EXPECT_NE(r.errors[1].str().find(path + ":4:12: render.backdrop: cannot read image"), std::string::npos);
  EXPECT_NE(r.errors[1].str().find("20000x10 px is larger than 16384 px"), std::string::npos) << r.errors[1].str();
  // A device is no image (and reading a FIFO would block).
  EXPECT_EQ(image_header_problem("/dev/zero", ImageLimits{}), "cannot read image /dev/zero: not a regular file");
  // Textured with no image at all: at the style's line.
  const std::string none = write("none.toml", "[render]\nstyle = \"textured\"\n");
  const config::LoadResult n = config::load(none, {});
  ASSERT_EQ(n.errors.size(), 1u);
  EXPECT_EQ(n.errors[0].str().rfind(none + ":2:9: render.style: \"textured\" needs an image", 0), 0u)
      << n.errors[0].str();
  // --set: relative to the working directory, refused with the key.
  const config::LoadResult s = config::load("", {"render.backdrop=/nonexistent/b.png"});
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_NE(s.errors[0].str().find("render.backdrop: cannot read image /nonexistent/b.png: no such file"),
            std::string::npos)
      << s.errors[0].str();
}

TEST_F(StyleConfig, TheShippedExampleLoads) {
  const config::LoadResult r = config::load(example("textured.toml"), {});
  ASSERT_TRUE(r.ok()) << r.errors[0].str();
  EXPECT_EQ(r.config.render.style, "textured");
  EXPECT_EQ(r.config.render.texture, example("textured.png"));
}

}  // namespace
}  // namespace curtain::render
