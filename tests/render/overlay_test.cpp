// The HUD, the panel and the markers really draw, in a debug GL context that reports
// every error.
#include <SDL.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gl_api.hpp"
#include "output_raster.hpp"
#include "output_renderer.hpp"
#include "style.hpp"
#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;

HudInfo busy_hud() {
  HudInfo hud;
  hud.fps = 59.9;
  hud.sim_ms_per_frame = 1.25;
  hud.substeps_per_frame = 1.1;
  hud.dropped_s = 0.25;
  hud.sim_time_s = 12.5;
  hud.active_sources = {{"synapse", 1}, {"osceleton", 0}, {"tuio", 2}, {"kinectv2", 0}, {"pointer", 0}, {"mouse", 1}};
  hud.links_torn = 120;
  hud.links_total = 9016;
  hud.osc_datagrams = 12345;
  hud.osc_malformed = 3;
  return hud;
}

// Frames until ImGui has sized its auto-resizing windows (they are hidden for the first).
constexpr int kSettleFrames = 3;

// The tests' window and world: 640 × 480 px, one world px a window px.
constexpr float kWidth = 640.0f;
constexpr float kHeight = 480.0f;

sim::ClothView world_view() {
  sim::ClothView view;
  view.world_width = kWidth;
  view.world_height = kHeight;
  return view;
}

// The test def with one [[render.output]] filling the window, showing `world_rect` of the
// world (empty: all of it).
RenderDef one_output_def(std::vector<double> world_rect = {}) {
  RenderDef def = test_render_def();
  OutputDef output;
  output.display_rect = {0, 0, 640, 480};
  output.size = {640, 480};
  output.world_rect = std::move(world_rect);
  def.outputs = {output};
  return def;
}

bool bluish(const std::uint8_t* p) { return p[2] > 150 && p[0] < 150; }

// Every 30 degrees round the circle (cx, cy, radius), whether a bluish pixel lies within
// `slack` px of where the circle passes (rings are anti-aliased); names the misses.
void expect_blue_ring(const RgbImage& image, int cx, int cy, int radius, int slack) {
  for (int degrees = 0; degrees < 360; degrees += 30) {
    const double a = degrees * std::numbers::pi / 180.0;
    const int x = static_cast<int>(std::lround(cx + radius * std::cos(a)));
    const int y = static_cast<int>(std::lround(cy + radius * std::sin(a)));
    bool found = false;
    for (int dy = -slack; dy <= slack; ++dy)
      for (int dx = -slack; dx <= slack; ++dx) found = found || bluish(pixel(image, x + dx, y + dy));
    EXPECT_TRUE(found) << "no ring at " << degrees << " degrees (" << x << ", " << y << ")";
  }
}

TEST(Overlays, RunOnTheExpectedDriverAndRenderer) {
  auto window = open_window(test_render_def(), 640.0f, 480.0f, OpenOptions{.gl_debug = true});
  ASSERT_NE(window, nullptr);
  const WindowDiagnostics d = window->diagnostics();
  std::cout << "video driver " << d.video_driver << ", GL " << d.gl_version << ", " << d.gl_renderer
            << (d.debug_output ? ", KHR_debug on" : ", no KHR_debug") << "\n";
  if (const char* requested = std::getenv("SDL_VIDEODRIVER"); requested != nullptr && *requested != '\0') {
    EXPECT_EQ(d.video_driver, requested);
  }
  EXPECT_FALSE(d.gl_version.empty());
}

TEST(Overlays, HudPanelAndMarkersDrawWithoutGlErrors) {
  RenderDef def = test_render_def();
  auto window = open_window(def, 640.0f, 480.0f, OpenOptions{.gl_debug = true});
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = torn_curtain_view();
  settle(*window, view);
  const auto plain = draw_and_capture(*window, view, "overlays_off");
  ASSERT_TRUE(plain.has_value());

  // HUD ('h') and panel ('p') on.
  push_key(SDLK_h);
  push_key(SDLK_p);
  std::vector<WindowEvent> events;
  window->poll(events);
  EXPECT_TRUE(events.empty());
  for (int i = 0; i < kSettleFrames; ++i) window->draw(view, busy_hud(), {});
  const auto with_overlays = draw_and_capture(*window, view, "overlays_on", busy_hud());
  ASSERT_TRUE(with_overlays.has_value());

  // The HUD sits bottom left, below the cloth, the panel top right; both cover a good
  // part of their corner, and neither touches the cloth's left half.
  const auto changed_in = [&](int x0, int y0, int x1, int y1) {
    std::size_t n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += std::memcmp(pixel(*plain, x, y), pixel(*with_overlays, x, y), 3) != 0;
    return n;
  };
  EXPECT_GT(changed_in(0, 420, 200, 480), 2000u) << "no HUD bottom left";
  EXPECT_GT(changed_in(440, 0, 640, 60), 2000u) << "no panel top right";
  EXPECT_EQ(changed_in(0, 0, 280, 340), 0u) << "an overlay over the cloth";

  // Both off again: the very same picture as before.
  push_key(SDLK_h);
  push_key(SDLK_p);
  window->poll(events);
  const auto off_again = draw_and_capture(*window, view, "overlays_off_again");
  ASSERT_TRUE(off_again.has_value());
  EXPECT_EQ(count_different(*plain, *off_again), 0u);

  EXPECT_EQ(window->gl_errors(), 0u);
  const WindowDiagnostics d = window->diagnostics();
  EXPECT_EQ(d.debug_errors, 0u) << d.first_debug_error;
}

// The HUD's last line (the keys: "r restart g gravity ...") must read on the default white
// background: its text must stand out from the HUD's translucent box as much as the
// other lines do (the disabled grey it had was about a fifth of that).
TEST(Overlays, TheHudsKeyLineIsAsReadableAsTheRest) {
  RenderDef def = test_render_def();
  def.background = "#ffffff";
  auto window = open_window(def, 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  sim::ClothView view = torn_curtain_view();
  view.links.clear();  // nothing behind the translucent box but the white page
  view.pointers.clear();
  push_key(SDLK_h);
  std::vector<WindowEvent> events;
  window->poll(events);
  for (int i = 0; i < kSettleFrames; ++i) window->draw(view, busy_hud(), {});
  const auto image = draw_and_capture(*window, view, "hud_keys", busy_hud());
  ASSERT_TRUE(image.has_value());
  // Luminance over the HUD's corner (bottom left); the box is its most common value.
  constexpr int kX0 = 10, kX1 = 400, kY0 = 360, kY1 = 472;
  auto luma = [&](int x, int y) {
    const std::uint8_t* p = pixel(*image, x, y);
    return (299 * p[0] + 587 * p[1] + 114 * p[2]) / 1000;
  };
  std::vector<int> histogram(256, 0);
  for (int y = kY0; y < kY1; ++y)
    for (int x = kX0; x < kX1; ++x) ++histogram[static_cast<std::size_t>(luma(x, y))];
  const int box = static_cast<int>(std::max_element(histogram.begin(), histogram.end()) - histogram.begin());
  ASSERT_LT(box, 200) << "the HUD box should be darker than the white background";
  // The box's extent: where its color is (white text and the white page look alike).
  int left = kX1, right = kX0, top = kY1, bottom = kY0;
  for (int y = kY0; y < kY1; ++y)
    for (int x = kX0; x < kX1; ++x) {
      if (std::abs(luma(x, y) - box) > 2) continue;
      left = std::min(left, x), right = std::max(right, x), top = std::min(top, y), bottom = std::max(bottom, y);
    }
  ASSERT_LT(left + 100, right);
  // Lines of text: bands of rows with a pixel well off the box, inside it. Each band's
  // contrast is its largest distance from the box.
  std::vector<int> contrast_of_band;
  bool in_band = false;
  for (int y = top + 2; y < bottom - 1; ++y) {
    int most = 0;
    for (int x = left + 2; x < right - 1; ++x) most = std::max(most, std::abs(luma(x, y) - box));
    const bool text = most > 25;
    if (text && !in_band) contrast_of_band.push_back(0);
    if (text) contrast_of_band.back() = std::max(contrast_of_band.back(), most);
    in_band = text;
  }
  ASSERT_GE(contrast_of_band.size(), 5u) << "four lines of figures and the key line";
  const int first = contrast_of_band.front(), keys = contrast_of_band.back();
  EXPECT_GE(keys, 100) << "the key line's text is " << keys << " grey levels off its box";
  EXPECT_GE(keys * 10, first * 8) << "the key line is much fainter than the first line (" << keys << " vs " << first
                                  << ")";
}

TEST(Overlays, MarkerRingShowsTheRadiusInTheActionsColor) {
  auto window = open_window(test_render_def(), kWidth, kHeight);
  ASSERT_NE(window, nullptr);
  sim::ClothView view = world_view();
  view.influence_radius = 30.0f;
  view.tear_radius = 10.0f;
  view.pointers = {sim::PointerMarker{0, 200.0f, 240.0f, sim::PointerAction::influence},
                   sim::PointerMarker{1, 440.0f, 240.0f, sim::PointerAction::tear}};
  const auto image = draw_and_capture(*window, view, "markers");
  ASSERT_TRUE(image.has_value());
  const auto solid_blue = [](const std::uint8_t* p) { return p[2] > 200 && p[0] < 120; };
  const auto reddish = [](const std::uint8_t* p) { return p[0] > 200 && p[2] < 120; };
  // The rings are anti-aliased: look for a solid pixel within 1 px of where they pass.
  const auto near = [&](int x, int y, const auto& color) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (color(pixel(*image, x + dx, y + dy))) return true;
    return false;
  };
  // On each ring, one radius right of and above its centre; and the dot at the centre.
  EXPECT_TRUE(near(230, 240, solid_blue));
  EXPECT_TRUE(near(200, 210, solid_blue));
  EXPECT_TRUE(near(200, 240, solid_blue));
  EXPECT_TRUE(near(450, 240, reddish));
  EXPECT_TRUE(near(440, 230, reddish));
  EXPECT_TRUE(near(440, 240, reddish));
  // Between dot and ring: background.
  EXPECT_EQ(pixel(*image, 215, 240)[1], 255);
  EXPECT_EQ(pixel(*image, 445, 240)[1], 255);

  // Markers off: nothing but background.
  RenderDef def = test_render_def();
  def.markers = false;
  window->apply(def);
  const auto bare = draw_and_capture(*window, view, "markers_off");
  ASSERT_TRUE(bare.has_value());
  EXPECT_EQ(count_dark(*bare), 0u);
  EXPECT_EQ(pixel(*bare, 230, 240)[1], 255);
  EXPECT_EQ(window->gl_errors(), 0u);
}

// With a [[render.output]] table the markers are drawn into the output's picture (so the
// warp carries them): each still a ring of its radius around the pointer, empty inside.
TEST(Overlays, AMarkerInAnOutputIsARingAroundItsPointer) {
  auto window = open_window(one_output_def(), kWidth, kHeight);
  ASSERT_NE(window, nullptr);
  sim::ClothView view = world_view();
  view.influence_radius = 60.0f;
  view.pointers = {sim::PointerMarker{0, 320.0f, 240.0f, sim::PointerAction::influence}};
  const auto image = draw_and_capture(*window, view, "output_marker");
  ASSERT_TRUE(image.has_value());
  ASSERT_EQ(image->width, 640);
  expect_blue_ring(*image, 320, 240, 60, 1);
  // Inside it: background, nothing crossing.
  std::size_t inside = 0;
  for (int y = 190; y <= 290; ++y)
    for (int x = 270; x <= 370; ++x)
      if (std::hypot(x - 320, y - 240) < 50 && bluish(pixel(*image, x, y))) ++inside;
  EXPECT_EQ(inside, 0u) << "marker-colored pixels inside the ring";
  EXPECT_EQ(window->gl_errors(), 0u);
}

// An output showing a part of the world away from its origin: a marker is drawn where
// that world rectangle puts its pointer, scaled with it (a world px is 2 output px here).
TEST(Overlays, AMarkerInAnOffsetOutputIsWhereItsWorldRectanglePutsIt) {
  auto window = open_window(one_output_def({200, 100, 320, 240}), kWidth, kHeight);
  ASSERT_NE(window, nullptr);
  sim::ClothView view = world_view();
  view.influence_radius = 50.0f;
  view.pointers = {sim::PointerMarker{0, 330.0f, 210.0f, sim::PointerAction::influence}};  // at (260, 220) px
  const auto image = draw_and_capture(*window, view, "output_marker_offset");
  ASSERT_TRUE(image.has_value());
  ASSERT_EQ(image->width, 640);
  expect_blue_ring(*image, 260, 220, 100, 2);
  std::size_t elsewhere = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x)
      if (std::abs(std::hypot(x - 260, y - 220) - 100) > 6 && bluish(pixel(*image, x, y))) ++elsewhere;
  EXPECT_EQ(elsewhere, 0u) << "marker-colored pixels off the ring";
  EXPECT_EQ(window->gl_errors(), 0u);
}

// In warp mode ('w') the aimed output shows its test pattern: the world rectangle's
// outline and a line every tenth of it across and down; out of warp mode, none.
TEST(Overlays, WarpModeDrawsTheTestPatternAtEachTenthOfTheOutput) {
  auto window = open_window(one_output_def(), kWidth, kHeight);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = world_view();
  settle(*window, view);
  const auto pattern = [](const std::uint8_t* p) { return p[0] < 60 && p[1] > 180 && p[1] < 240 && p[2] > 220; };
  const auto count_pattern = [&](const RgbImage& image) {
    std::size_t n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) n += pattern(pixel(image, x, y));
    return n;
  };
  const auto plain = draw_and_capture(*window, view, "warp_mode_off");
  ASSERT_TRUE(plain.has_value());
  EXPECT_EQ(count_pattern(*plain), 0u);
  push_key(SDLK_w);
  std::vector<WindowEvent> events;
  window->poll(events);
  const auto aimed = draw_and_capture(*window, view, "warp_mode_pattern");
  ASSERT_TRUE(aimed.has_value());
  const auto near = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (pattern(pixel(*aimed, std::clamp(x + dx, 0, 639), std::clamp(y + dy, 0, 479)))) return true;
    return false;
  };
  // The inner nine each way (the outline lies on the picture's very edge, half off it).
  for (int k = 1; k <= 9; ++k) {
    EXPECT_TRUE(near(64 * k, 200)) << "no line down at " << k << " tenths";
    EXPECT_TRUE(near(290, 48 * k)) << "no line across at " << k << " tenths";
  }
  EXPECT_FALSE(near(32, 200)) << "between two lines down";
  EXPECT_FALSE(near(290, 24)) << "between two lines across";
  EXPECT_EQ(window->gl_errors(), 0u);
}

// A new config that moves an output's corners redraws its warp at once: the picture
// shrinks to where the corners now are, projector black around it; moved back, it fills.
TEST(Overlays, MovedCornersRewarpTheOutputAndMovedBackFillItAgain) {
  RenderDef def = one_output_def();
  auto window = open_window(def, kWidth, kHeight);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = world_view();  // the white background alone
  const auto white = [](const std::uint8_t* p) { return p[0] == 255 && p[1] == 255 && p[2] == 255; };
  const auto black = [](const std::uint8_t* p) { return p[0] == 0 && p[1] == 0 && p[2] == 0; };
  const auto whole = draw_and_capture(*window, view, "rewarp_whole");
  ASSERT_TRUE(whole.has_value());
  EXPECT_TRUE(white(pixel(*whole, 100, 100)));
  EXPECT_TRUE(white(pixel(*whole, 500, 400)));
  def.outputs[0].corners = {0, 0, 320, 0, 320, 240, 0, 240};  // the top left quarter
  window->apply(def);
  const auto quarter = draw_and_capture(*window, view, "rewarp_quarter");
  ASSERT_TRUE(quarter.has_value());
  EXPECT_TRUE(white(pixel(*quarter, 100, 100)));
  EXPECT_TRUE(black(pixel(*quarter, 500, 400)));
  EXPECT_TRUE(black(pixel(*quarter, 400, 100)));
  EXPECT_TRUE(black(pixel(*quarter, 100, 300)));
  def.outputs[0].corners = {};
  window->apply(def);
  const auto again = draw_and_capture(*window, view, "rewarp_again");
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(count_different(*whole, *again), 0u);
  EXPECT_EQ(window->gl_errors(), 0u);
}

// Two outputs overlapping by 160 world px, each with its own blend curve, gain and black
// lift: the window's GL pass gives each pixel what the headless CPU pass does (to GL's
// float rounding), so every uniform the warp program is given reaches it.
TEST(Overlays, TheOutputsBlendGainAndLiftInGlAreTheCpuPassesPixels) {
  RenderDef def = test_render_def();
  def.background = "#e0c0a0";
  OutputDef left;
  left.display_rect = {0, 0, 320, 240};
  left.size = {320, 240};
  left.world_rect = {0, 0, 400, 300};
  left.blend_exponent = {1.5};
  left.blend_gamma = {1.8};
  left.blend_luminance = {0.6};
  left.gain = {0.9, 0.8, 1.1};
  OutputDef right = left;
  right.display_rect = {320, 0, 320, 240};
  right.world_rect = {240, 0, 400, 300};
  right.blend_exponent = {3.0};
  right.blend_gamma = {2.6};
  right.blend_luminance = {0.4};
  right.gain = {1.0};
  right.black_lift = {0.1, 0.05, 0.2};
  def.outputs = {left, right};
  auto window = open_window(def, 640.0f, 300.0f);
  ASSERT_NE(window, nullptr);
  sim::ClothView view;  // no cloth: the background alone, ramped by the blend
  view.world_width = 640.0f;
  view.world_height = 300.0f;
  window->draw(view, {}, {});
  std::string error;
  const std::string gl_path = output_path("output_blend_gl");  // one PNG per output
  ASSERT_TRUE(window->screenshot(gl_path, error)) << error;
  const std::string cpu_path = output_path("output_blend_cpu");
  ASSERT_TRUE(write_output_pngs(view, def, cpu_path, error, {})) << error;
  std::vector<RgbImage> gl;
  for (std::size_t o = 0; o < 2; ++o) {
    const auto drawn = load_png(output_png_path(gl_path, o, 2));
    const auto cpu = load_png(output_png_path(cpu_path, o, 2));
    ASSERT_TRUE(drawn.has_value() && cpu.has_value());
    ASSERT_EQ(drawn->width, 320);
    ASSERT_EQ(drawn->height, 240);
    ASSERT_EQ(cpu->width, 320);
    ASSERT_EQ(cpu->height, 240);
    int worst = 0;
    for (int y = 0; y < 240; ++y) {
      for (int x = 0; x < 320; ++x) {
        const std::uint8_t* a = pixel(*drawn, x, y);
        const std::uint8_t* b = pixel(*cpu, x, y);
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int{a[c]} - int{b[c]}));
      }
    }
    EXPECT_LE(worst, 2) << "output " << o;
    gl.push_back(*drawn);
  }
  // The blend is there at all: the left output fades towards its right edge.
  EXPECT_LT(pixel(gl[0], 318, 120)[0], pixel(gl[0], 100, 120)[0] / 2);
  EXPECT_EQ(window->gl_errors(), 0u);
}

TEST(Overlays, ColorsAndLineWidthComeFromTheConfig) {
  RenderDef def = test_render_def();
  def.background = "#102030";
  def.line_color = "#ffcc00";
  auto window = open_window(def, 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = torn_curtain_view();
  const auto thin = draw_and_capture(*window, view, "colors");
  ASSERT_TRUE(thin.has_value());
  const std::uint8_t* corner = pixel(*thin, 0, 0);
  EXPECT_EQ((Rgb8{corner[0], corner[1], corner[2]}), (Rgb8{0x10, 0x20, 0x30}));
  std::size_t line_pixels = 0;
  for (std::size_t i = 0; i < thin->pixels.size(); i += 3) {
    line_pixels += thin->pixels[i] == 0xff && thin->pixels[i + 1] == 0xcc && thin->pixels[i + 2] == 0x00;
  }
  EXPECT_GT(line_pixels, 25'000u);

  def.line_width = 3.0f;
  window->apply(def);
  const auto wide = draw_and_capture(*window, view, "colors_wide");
  ASSERT_TRUE(wide.has_value());
  std::size_t wide_pixels = 0;
  for (std::size_t i = 0; i < wide->pixels.size(); i += 3) wide_pixels += wide->pixels[i] == 0xff;
  EXPECT_GT(wide_pixels, line_pixels * 3 / 2) << "3 px lines should cover much more";
  EXPECT_EQ(window->gl_errors(), 0u);
}

}  // namespace
}  // namespace curtain::render

namespace curtain::render {
namespace {

// Pixels in [x0, x1) × [y0, y1) of exactly one grey: a label's box (black at 170/255) over
// the white page is 85.
int count_grey(const RgbImage& image, int grey, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = pixel(image, x, y);
      n += std::abs(p[0] - grey) <= 4 && std::abs(p[1] - grey) <= 4 && std::abs(p[2] - grey) <= 4;
    }
  return n;
}

// calibrate's second target sits at the top right corner, inset 10 %: its "2 of 4" would
// run off the window to the right of it, so it is drawn to the left, whole.
TEST(Overlays, CalibrationTextAtTheRightEdgeStaysInsideTheWindow) {
  auto window = open_window(test_render_def(), kWidth, kHeight);
  ASSERT_NE(window, nullptr);
  sim::ClothView view = world_view();
  HudInfo hud;
  hud.input.calibration.active = true;
  hud.input.calibration.targets = {{64, 48}, {576, 48}, {576, 432}, {64, 432}};
  hud.input.calibration.taken = 1;
  for (int i = 0; i < kSettleFrames; ++i) window->draw(view, hud, {});
  const auto image = draw_and_capture(*window, view, "calibration_right", hud);
  ASSERT_TRUE(image.has_value());
  constexpr int kBox = 85;
  EXPECT_GT(count_grey(*image, kBox, 480, 30, 560, 60), 300) << "no \"2 of 4\" left of the target";
  EXPECT_EQ(count_grey(*image, kBox, 600, 30, 640, 60), 0) << "a label runs to the window's right edge";
}

}  // namespace
}  // namespace curtain::render

namespace curtain::render {
namespace {

// How many off-screen targets an OutputRenderer made and freed: GL's framebuffer entry
// points, counted on their way to the context's own.
struct TargetCalls {
  int made = 0, freed = 0;
};
TargetCalls& target_calls() {
  static TargetCalls calls;
  return calls;
}
void* gl_loader(const char* name) { return SDL_GL_GetProcAddress(name); }
void APIENTRY counted_gen_framebuffers(GLsizei n, GLuint* names) {
  target_calls().made += n;
  std::bit_cast<PFNGLGENFRAMEBUFFERSPROC>(gl_loader("glGenFramebuffers"))(n, names);
}
void APIENTRY counted_delete_framebuffers(GLsizei n, const GLuint* names) {
  target_calls().freed += n;
  std::bit_cast<PFNGLDELETEFRAMEBUFFERSPROC>(gl_loader("glDeleteFramebuffers"))(n, names);
}

OutputPass resolved_pass(std::vector<std::int64_t> grid_size) {
  OutputDef def;
  def.size = {320, 240};
  def.grid_size = std::move(grid_size);
  std::string error;
  const std::optional<Warp> warp = resolve_warp(def, 640.0, 480.0, 320, 240, error);
  EXPECT_TRUE(warp.has_value()) << error;
  OutputPass pass;
  pass.warp = warp.value_or(Warp{});
  return pass;
}

// The window calls set_outputs every frame, so an output's off-screen target and warp mesh
// are made again only when its size or warp changed: not for a new place, blend, test
// pattern or world rectangle (they are drawn, not built); for that output alone, once
// each way, when its width, height, grid, corner pin or any grid point changes; and the
// targets of outputs that are gone are freed.
TEST(Overlays, AnOutputsTargetIsMadeAgainOnlyWhenItsSizeOrWarpChanges) {
  auto window = open_window(test_render_def(), 640.0f, 480.0f);  // its context is current
  ASSERT_NE(window, nullptr);
  GlApi gl;
  std::string error;
  ASSERT_TRUE(load_gl_api(&gl_loader, gl, error)) << error;
  gl.GenFramebuffers = &counted_gen_framebuffers;
  gl.DeleteFramebuffers = &counted_delete_framebuffers;
  const std::unique_ptr<OutputRenderer> renderer = OutputRenderer::create(gl, error);
  ASSERT_NE(renderer, nullptr) << error;
  auto made_and_freed = [&](const std::vector<OutputPass>& outputs) {
    target_calls() = {};
    renderer->set_outputs(outputs);
    return std::pair{target_calls().made, target_calls().freed};
  };
  const OutputPass first = resolved_pass({3, 3}), second = resolved_pass({});
  ASSERT_EQ(first.warp.content.size(), 9u);
  EXPECT_EQ(made_and_freed({first, second}), std::pair(2, 0)) << "one target per output";
  EXPECT_EQ(made_and_freed({first, second}), std::pair(0, 0)) << "the same outputs again";

  OutputPass drawn_otherwise = first;
  drawn_otherwise.left = 320;
  drawn_otherwise.top = 240;
  drawn_otherwise.test_pattern = true;
  drawn_otherwise.blend.band = {0.25, 0, 0, 0};
  drawn_otherwise.blend.gain = {0.5, 1, 1};
  drawn_otherwise.warp.world = {100, 100, 200, 150};
  EXPECT_EQ(made_and_freed({drawn_otherwise, second}), std::pair(0, 0)) << "place, blend, pattern, world";
  EXPECT_EQ(made_and_freed({first, second}), std::pair(0, 0));

  std::vector<std::pair<std::string, OutputPass>> rewarped;
  auto changed = [&](const std::string& what, auto change) {
    OutputPass pass = first;
    change(pass.warp);
    rewarped.emplace_back(what, pass);
  };
  changed("width", [](Warp& w) { ++w.width; });
  changed("height", [](Warp& w) { ++w.height; });
  changed("corner pin", [](Warp& w) { w.pin.m[2] += 1.0; });
  changed("first grid point's x", [](Warp& w) { w.content.front().x += 0.01; });
  changed("middle grid point's x", [](Warp& w) { w.content[4].x += 0.01; });
  changed("middle grid point's y", [](Warp& w) { w.content[4].y += 0.01; });
  changed("last grid point's y", [](Warp& w) { w.content.back().y += 0.01; });
  rewarped.emplace_back("grid 2 x 3", resolved_pass({2, 3}));
  rewarped.emplace_back("grid 3 x 2", resolved_pass({3, 2}));
  rewarped.emplace_back("grid 2 x 2", second);
  for (const auto& [what, pass] : rewarped) {
    EXPECT_EQ(made_and_freed({pass, second}), std::pair(1, 1)) << what << " changed";
    EXPECT_EQ(made_and_freed({pass, second}), std::pair(0, 0)) << what << ", the same again";
    EXPECT_EQ(made_and_freed({first, second}), std::pair(1, 1)) << what << " changed back";
  }
  EXPECT_EQ(made_and_freed({first, rewarped.front().second}), std::pair(1, 1)) << "the second output alone";
  EXPECT_EQ(made_and_freed({first}), std::pair(0, 1)) << "the second output gone";
  EXPECT_EQ(made_and_freed({first, second}), std::pair(1, 0)) << "the second output back";
  EXPECT_EQ(made_and_freed({}), std::pair(0, 2)) << "no outputs";
  EXPECT_EQ(gl.GetError(), static_cast<GLenum>(GL_NO_ERROR));
}

}  // namespace
}  // namespace curtain::render
