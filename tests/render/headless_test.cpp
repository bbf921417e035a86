// write_headless_png: the CPU picture for `--headless --screenshot`. It needs no display;
// the comparisons with the GL picture open a window.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "software_raster.hpp"
#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;

std::optional<RgbImage> headless(const sim::ClothView& view, const RenderDef& def, int w, int h,
                                 const std::string& name) {
  const std::string path = output_path(name);
  std::string error;
  EXPECT_TRUE(write_headless_png(view, def, w, h, path, error)) << error;
  return load_png(path);
}

TEST(HeadlessPng, HasTheGivenSizeAndFraming) {
  const sim::ClothView view = torn_curtain_view();
  const auto image = headless(view, RenderDef{}, 320, 200, "headless_320x200");
  ASSERT_TRUE(image.has_value());
  EXPECT_EQ(image->width, 320);
  EXPECT_EQ(image->height, 200);
  // 640 × 480 into 320 × 200: scale 5/12, bars of 26.5 px left and right. The cloth's
  // 400 px become about 167 px from x 76.
  EXPECT_EQ(count_dark(*image, 0, 0, 70, 200), 0u);
  EXPECT_EQ(count_dark(*image, 250, 0, 320, 200), 0u);
  // The bars are render.letterbox_color, the world box the background.
  EXPECT_TRUE(is_letterbox(pixel(*image, 10, 100)));
  EXPECT_TRUE(is_letterbox(pixel(*image, 310, 100)));
  EXPECT_EQ(pixel(*image, 30, 100)[0], 255);
  EXPECT_GT(count_dark(*image, 76, 10, 244, 130), 5000u);
}

TEST(HeadlessPng, IsDeterministic) {
  const sim::ClothView view = torn_curtain_view();
  const RgbImage a = rasterise(view, resolve_style(RenderDef{}), 640, 480);
  const RgbImage b = rasterise(view, resolve_style(RenderDef{}), 640, 480);
  EXPECT_EQ(a.pixels, b.pixels);
}

TEST(HeadlessPng, InterpolatesBetweenSubstepsWhenAsked) {
  sim::ClothView view = torn_curtain_view();
  sim::ClothView earlier = view;
  for (float& v : earlier.positions) v += 2.0f;  // "previous": everything 2 px down-right
  view.previous = earlier.positions;
  view.alpha = 0.0f;
  RenderDef def;
  def.interpolate = true;
  const RgbImage at_previous = rasterise(view, resolve_style(def), 640, 480);
  EXPECT_EQ(at_previous.pixels, rasterise(earlier, resolve_style(RenderDef{}), 640, 480).pixels);
  def.interpolate = false;  // off: the current positions, whatever alpha says
  EXPECT_EQ(rasterise(view, resolve_style(def), 640, 480).pixels,
            rasterise(torn_curtain_view(), resolve_style(def), 640, 480).pixels);
}

TEST(HeadlessPng, FarAwayParticlesCostNothingAndDrawNothing) {
  sim::ClothView view;
  view.world_width = 640.0f;
  view.world_height = 480.0f;
  view.positions = {-1e9f, -1e9f, 1e9f, 1e9f, 100.0f, 100.0f, std::nanf(""), 0.0f};
  view.links = {0, 1, 2, 3};
  const RgbImage image = rasterise(view, resolve_style(RenderDef{}), 640, 480);
  // The first link crosses the whole box diagonally (clipped), the NaN one is skipped.
  EXPECT_GT(count_dark(image), 400u);
  EXPECT_LT(count_dark(image), 1000u);
}

TEST(HeadlessPng, ReportsUnwritablePathsAndBadSizes) {
  const sim::ClothView view = torn_curtain_view();
  std::string error;
  EXPECT_FALSE(write_headless_png(view, RenderDef{}, 64, 64, "/nonexistent-dir/x.png", error));
  EXPECT_NE(error.find("/nonexistent-dir/x.png"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(write_headless_png(view, RenderDef{}, 0, 64, output_path("zero"), error));
  EXPECT_FALSE(error.empty());
}

// The same scene through GL and through the CPU: not equal pixel for pixel (different
// line rasterisation rules), but the same lines in the same places.
void expect_like_the_window(int w, int h, float world_w, float world_h, const sim::ClothView& view,
                            const std::string& name) {
  RenderDef def = test_render_def(w, h);
  def.markers = false;  // GL markers are anti-aliased; compare the cloth alone
  auto window = open_window(def, world_w, world_h);
  ASSERT_NE(window, nullptr);
  const auto gl = draw_and_capture(*window, view, name + "_gl");
  const auto cpu = headless(view, def, w, h, name + "_cpu");
  ASSERT_TRUE(gl.has_value() && cpu.has_value());
  const double gl_dark = static_cast<double>(count_dark(*gl));
  const double cpu_dark = static_cast<double>(count_dark(*cpu));
  EXPECT_NEAR(cpu_dark / gl_dark, 1.0, 0.05) << "GL " << gl_dark << " vs CPU " << cpu_dark << " line pixels";
  EXPECT_GT(dark_coverage(*gl, *cpu, 1), 0.98) << "GL line pixels without a CPU one within 1 px";
  EXPECT_GT(dark_coverage(*cpu, *gl, 1), 0.98) << "CPU line pixels without a GL one within 1 px";
}

TEST(HeadlessPng, LooksLikeTheWindow) {
  expect_like_the_window(640, 480, 640.0f, 480.0f, torn_curtain_view(), "compare_640x480");
}

TEST(HeadlessPng, LetterboxesLikeTheWindow) {
  expect_like_the_window(800, 480, 640.0f, 480.0f, torn_curtain_view(), "compare_800x480");
  expect_like_the_window(640, 640, 640.0f, 480.0f, torn_curtain_view(), "compare_640x640");
}

}  // namespace
}  // namespace curtain::render
