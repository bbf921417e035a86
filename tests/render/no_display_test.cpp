// Without a display the window refuses cleanly, and the caller goes on headless.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;

TEST(NoDisplay, OpenReturnsNullWithAReason) {
  const ScopedEnv no_x("DISPLAY", nullptr);
  const ScopedEnv no_wayland("WAYLAND_DISPLAY", nullptr);
  const ScopedEnv no_driver("SDL_VIDEODRIVER", nullptr);
  std::string error;
  const auto window = Window::open(RenderDef{}, 640.0f, 480.0f, error);
  EXPECT_EQ(window, nullptr);
  EXPECT_NE(error.find("no display"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line, for the log";
}

TEST(NoDisplay, TheDummyDriverHasNoGlAndIsRefused) {
  const ScopedEnv dummy("SDL_VIDEODRIVER", "dummy");
  std::string error;
  const auto window = Window::open(RenderDef{}, 640.0f, 480.0f, error);
  EXPECT_EQ(window, nullptr);
  EXPECT_FALSE(error.empty());
}

// A driver that gives a context under the 3.3 asked for (gl_3_2_driver.cpp says it is 3.2)
// is refused with the version it offers, not drawn with.
TEST(NoDisplay, AContextUnderOpenGl33IsRefusedNamingTheVersionItOffers) {
  const char* driver = std::getenv("SDL_VIDEODRIVER");
  if (driver != nullptr && std::string(driver) == "offscreen") GTEST_SKIP() << "the stand-in driver is GLX's";
  const ScopedEnv gl_3_2("SDL_OPENGL_LIBRARY", CURTAIN_TEST_GL_3_2_DRIVER);
  std::string error;
  EXPECT_EQ(Window::open(test_render_def(), 640.0f, 480.0f, error), nullptr);
  EXPECT_EQ(error, "OpenGL 3.3 is needed, the context offers 3.2 (curtain's test driver)");
}

TEST(NoDisplay, ABadWorldBoxIsRefusedBeforeSdlStarts) {
  std::string error;
  EXPECT_EQ(Window::open(RenderDef{}, 0.0f, 480.0f, error), nullptr);
  EXPECT_FALSE(error.empty());
}

TEST(NoDisplay, RefusingTwiceThenOpeningWorks) {
  {
    const ScopedEnv no_x("DISPLAY", nullptr);
    const ScopedEnv no_driver("SDL_VIDEODRIVER", nullptr);
    std::string error;
    EXPECT_EQ(Window::open(RenderDef{}, 640.0f, 480.0f, error), nullptr);
    EXPECT_EQ(Window::open(RenderDef{}, 640.0f, 480.0f, error), nullptr);
  }
  // SDL was shut down properly in between: with the display back, a window opens.
  auto window = open_window(test_render_def(), 640.0f, 480.0f);
  EXPECT_NE(window, nullptr);
}

}  // namespace
}  // namespace curtain::render
