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

// Where SDL falls back to its invisible driver the reason says which display failed: none
// named (DISPLAY unset or empty, as a service started before the session has it), or the
// one DISPLAY names that cannot be opened.
TEST(NoDisplay, TheReasonSaysWhetherDisplayWasSetAndNamesTheOneThatFailed) {
  const ScopedEnv no_wayland("WAYLAND_DISPLAY", nullptr);
  const ScopedEnv no_driver("SDL_VIDEODRIVER", nullptr);
  auto reason = [](const char* display) {
    const ScopedEnv x("DISPLAY", display);
    std::string error;
    EXPECT_EQ(Window::open(RenderDef{}, 640.0f, 480.0f, error), nullptr) << (display ? display : "unset");
    return error;
  };
  const std::string not_set =
      "no display: DISPLAY is not set and SDL_VIDEODRIVER is not set (SDL fell back to 'offscreen')";
  EXPECT_EQ(reason(nullptr), not_set);
  EXPECT_EQ(reason(""), not_set);
  EXPECT_EQ(reason(":31999"), "no display: cannot open X display ':31999' (SDL fell back to 'offscreen')");
  // A name that is not ASCII is still a name, not "not set".
  EXPECT_EQ(reason("\xc3\xa9:31999"),
            "no display: cannot open X display '\xc3\xa9:31999' (SDL fell back to 'offscreen')");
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
