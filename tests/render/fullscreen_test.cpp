// Fullscreen fills the display with the world letterboxed in it, an out-of-range
// render.display is refused with the list of displays, and a hidden window draws
// nothing. Under ctest this runs on Xvfb with no window manager, the case where SDL's
// desktop fullscreen alone leaves a 640 × 480 window it reports as the display's size.
#include <gtest/gtest.h>

#include <cstdio>
#include <tuple>

#include "outputs.hpp"
#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;

SDL_Rect display0() {
  SDL_Rect bounds{};
  EXPECT_EQ(SDL_GetDisplayBounds(0, &bounds), 0) << SDL_GetError();
  return bounds;
}

// The GL picture against the CPU one of the same size: the same letterbox in both.
void expect_letterboxed_like_the_cpu_picture(const RgbImage& gl, const sim::ClothView& view, const std::string& name) {
  const std::string path = output_path(name);
  std::string error;
  ASSERT_TRUE(write_headless_png(view, RenderDef{}, gl.width, gl.height, path, error)) << error;
  const auto cpu = load_png(path);
  ASSERT_TRUE(cpu.has_value());
  EXPECT_GT(count_dark(gl), 5000u);
  // Corners are bars, drawn in render.letterbox_color: the whole drawable is painted,
  // and the world box's edge shows.
  EXPECT_TRUE(is_letterbox(pixel(gl, 0, 0)));
  EXPECT_TRUE(is_letterbox(pixel(gl, gl.width - 1, gl.height - 1)));
  EXPECT_TRUE(is_letterbox(pixel(*cpu, 0, 0)));
  EXPECT_GT(dark_coverage(gl, *cpu, 2), 0.95);
  EXPECT_GT(dark_coverage(*cpu, gl, 2), 0.95);
}

// Each output's place on the displays: its display's bounds, or its display_rect within
// them; a display that is not there, by index or by name, and a rectangle that does not
// fit are refused naming the output's key.
TEST(Fullscreen, EachOutputIsPlacedOnItsDisplayOrRefusedNamingItsKey) {
  ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_VIDEO), 0) << SDL_GetError();
  const SDL_Rect bounds = display0();
  std::vector<OutputDef> outputs(2);
  outputs[1].display_rect = {10, 20, 100.4, 50.6};
  std::vector<SDL_Rect> rects;
  std::string error;
  ASSERT_TRUE(place_outputs(outputs, rects, error)) << error;
  ASSERT_EQ(rects.size(), 2u);
  EXPECT_EQ(std::tuple(rects[0].x, rects[0].y, rects[0].w, rects[0].h),
            std::tuple(bounds.x, bounds.y, bounds.w, bounds.h));
  EXPECT_EQ(std::tuple(rects[1].x, rects[1].y, rects[1].w, rects[1].h),
            std::tuple(bounds.x + 10, bounds.y + 20, 100, 51));
  // Exactly the display fits; a pixel more does not, either way.
  outputs[1].display_rect = {0, 0, static_cast<double>(bounds.w), static_cast<double>(bounds.h)};
  EXPECT_TRUE(place_outputs(outputs, rects, error)) << error;
  const std::string too_big = "render.output.1.display_rect does not fit display 0 (" + std::to_string(bounds.w) + "x" +
                              std::to_string(bounds.h) + ")";
  for (const std::vector<double>& rect : {std::vector<double>{1, 0, static_cast<double>(bounds.w), 10},
                                          std::vector<double>{0, 1, 10, static_cast<double>(bounds.h)},
                                          std::vector<double>{0, 0, 0.4, 10}, std::vector<double>{0, 0, 10, 0.4}}) {
    outputs[1].display_rect = rect;
    EXPECT_FALSE(place_outputs(outputs, rects, error));
    EXPECT_EQ(error, too_big) << rect[0] << " " << rect[1] << " " << rect[2] << " " << rect[3];
  }
  outputs[1].display_rect.clear();
  outputs[1].display = 5;
  EXPECT_FALSE(place_outputs(outputs, rects, error));
  EXPECT_EQ(error.rfind("render.output.1.display = 5 is not a display here; the displays are: 0 \"", 0), 0u) << error;
  EXPECT_TRUE(rects.size() == 1u) << "the outputs before it were placed";
  outputs[1].display_name = "no such screen";
  EXPECT_FALSE(place_outputs(outputs, rects, error));
  EXPECT_EQ(
      error.rfind("render.output.1.display = \"no such screen\" is not a display here; the displays are: 0 \"", 0), 0u)
      << error;
  outputs[1].display_name = SDL_GetDisplayName(0);
  EXPECT_TRUE(place_outputs(outputs, rects, error)) << error;
  SDL_QuitSubSystem(SDL_INIT_VIDEO);
}

TEST(Fullscreen, StartingFullscreenFillsTheDisplayLetterboxed) {
  RenderDef def = test_render_def();
  def.fullscreen = true;
  auto window = open_window(def, 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = torn_curtain_view();
  settle(*window, view);
  const SDL_Rect bounds = display0();
  ASSERT_EQ(window->size(), (std::array<int, 2>{bounds.w, bounds.h}));
  const auto image = draw_and_capture(*window, view, "fullscreen_start");
  ASSERT_TRUE(image.has_value());
  ASSERT_EQ(image->width, bounds.w);
  ASSERT_EQ(image->height, bounds.h);
  expect_letterboxed_like_the_cpu_picture(*image, view, "fullscreen_start_cpu");
  EXPECT_EQ(window->gl_errors(), 0u);
}

// A new config's render.fullscreen takes the window to the display and back; a window
// size set meanwhile leaves it covering the display and is the size it comes back to.
TEST(Fullscreen, ApplyGoesFullscreenAndBackToTheSizeSetMeanwhile) {
  RenderDef def = test_render_def();
  auto window = open_window(def, 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = torn_curtain_view();
  settle(*window, view);
  const SDL_Rect bounds = display0();
  def.fullscreen = true;
  window->apply(def);
  settle(*window, view);
  EXPECT_EQ(window->size(), (std::array<int, 2>{bounds.w, bounds.h}));
  def.window_width = 800;
  def.window_height = 400;
  window->apply(def);
  settle(*window, view);
  EXPECT_EQ(window->size(), (std::array<int, 2>{bounds.w, bounds.h})) << "still fullscreen";
  def.fullscreen = false;
  window->apply(def);
  settle(*window, view);
  EXPECT_EQ(window->size(), (std::array<int, 2>{800, 400}));
  EXPECT_EQ(window->gl_errors(), 0u);
}

TEST(Fullscreen, TheFKeyGoesFullscreenAndBackToTheWindowedSize) {
  auto window = open_window(test_render_def(), 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = torn_curtain_view();
  settle(*window, view);
  const SDL_Rect bounds = display0();
  for (int round = 0; round < 2; ++round) {
    push_key(SDLK_f);
    settle(*window, view);
    ASSERT_EQ(window->size(), (std::array<int, 2>{bounds.w, bounds.h})) << "round " << round;
    const auto full = draw_and_capture(*window, view, "fullscreen_toggle");
    ASSERT_TRUE(full.has_value());
    expect_letterboxed_like_the_cpu_picture(*full, view, "fullscreen_toggle_cpu");
    push_key(SDLK_f);
    settle(*window, view);
    EXPECT_EQ(window->size(), (std::array<int, 2>{640, 480})) << "round " << round;
  }
  EXPECT_EQ(window->gl_errors(), 0u);
}

TEST(Fullscreen, ADisplayThatDoesNotExistIsAnErrorListingThoseThatDo) {
  RenderDef def = test_render_def();
  def.display = 5;
  std::string error;
  EXPECT_EQ(Window::open(def, 640.0f, 480.0f, error), nullptr);
  EXPECT_NE(error.find("render.display = 5 does not exist"), std::string::npos) << error;
  // Xvfb has one screen: its index, name and bounds are in the message.
  EXPECT_NE(error.find("there is 1 display: 0 \""), std::string::npos) << error;
  EXPECT_NE(error.find(" at 0,0"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line, for the log";
  def.fullscreen = true;  // not clamped to display 0 in fullscreen either
  EXPECT_EQ(Window::open(def, 640.0f, 480.0f, error), nullptr);
  def.fullscreen = false;
  def.display = -1;  // below the first
  EXPECT_EQ(Window::open(def, 640.0f, 480.0f, error), nullptr);
  EXPECT_EQ(error.rfind("render.display = -1 does not exist: there is 1 display: 0 \"", 0), 0u) << error;
}

// A screenshot reads the last frame again, so before the first there is nothing to read:
// refused with the reason, no file written; after it, the picture.
TEST(Screenshot, BeforeTheFirstFrameIsRefusedWithItsReason) {
  auto window = open_window(test_render_def(), 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  const std::string path = output_path("screenshot_before_a_frame");
  std::remove(path.c_str());
  std::string error;
  EXPECT_FALSE(window->screenshot(path, error));
  EXPECT_EQ(error, "no frame has been drawn yet");
  EXPECT_FALSE(load_png(path).has_value()) << "no file";
  window->draw(sim::ClothView{}, {}, {});
  error.clear();
  EXPECT_TRUE(window->screenshot(path, error)) << error;
  const auto image = load_png(path);
  ASSERT_TRUE(image.has_value());
  EXPECT_EQ(image->width, 640);
  EXPECT_EQ(image->height, 480);
}

TEST(HiddenWindow, DrawsNothingUntilShownAgain) {
  auto window = open_window(test_render_def(), 640.0f, 480.0f);
  ASSERT_NE(window, nullptr);
  const sim::ClothView view = torn_curtain_view();
  settle(*window, view);
  ASSERT_TRUE(window->visible());
  const std::uint64_t before = window->frames_drawn();
  EXPECT_GT(before, 0u);
  SDL_Window* sdl = SDL_GL_GetCurrentWindow();
  ASSERT_NE(sdl, nullptr);
  SDL_HideWindow(sdl);
  settle(*window, view);
  EXPECT_FALSE(window->visible());
  EXPECT_EQ(window->frames_drawn(), before) << "a hidden window skips its frames";
  SDL_ShowWindow(sdl);
  settle(*window, view);
  EXPECT_TRUE(window->visible());
  EXPECT_GT(window->frames_drawn(), before);
  EXPECT_EQ(window->gl_errors(), 0u);
}

}  // namespace
}  // namespace curtain::render
