// The tuning panel through a real window: clicks on its sliders become set_value events
// with TOML text, and a click on the panel is not also a touch on the curtain.
//
// The overlays follow the pointer by SDL's motion and button events (Overlays::
// process_event), so the test moves the real pointer (SDL_WarpMouseInWindow: X sends the
// motion) and pushes the button events with their positions. Dragging, the title bar and
// typed values are driven by xdotool in tests/e2e/technician_window_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;
using Kind = WindowEvent::Kind;

// Where the panel's widgets are in a 640 × 480 window (ImGui's default font and style
// lay it out the same every time; see the overlays_on screenshot).
constexpr int kForceScaleSlider[2] = {420, 44};
constexpr int kIterationsSlider[2] = {460, 183};
constexpr int kClothBelowPanel[2] = {200, 400};

class Panel : public ::testing::Test {
 protected:
  void SetUp() override {
    RenderDef def = test_render_def();
    def.panel = true;
    window_ = open_window(def, 640.0f, 480.0f);
    ASSERT_NE(window_, nullptr);
    view_ = torn_curtain_view();
    sdl_window_ = SDL_GL_GetCurrentWindow();
    ASSERT_NE(sdl_window_, nullptr);
    SDL_SetWindowInputFocus(sdl_window_);  // ImGui follows the pointer only when focused
    settle(*window_, view_);
  }

  // Puts the pointer at (x, y) and lets ImGui see it (hover state is per frame).
  void move_pointer(int x, int y) {
    SDL_WarpMouseInWindow(sdl_window_, x, y);
    for (int i = 0; i < 3; ++i) {
      SDL_Delay(5);
      std::vector<WindowEvent> ignored;
      window_->poll(ignored);
      window_->draw(view_, {}, tuning_);
    }
  }

  // A click at the pointer's position: press, one frame, release. Returns every event.
  std::vector<WindowEvent> click(int x, int y) {
    std::vector<WindowEvent> events;
    push_mouse_button(true, SDL_BUTTON_LEFT, x, y);
    window_->poll(events);
    window_->draw(view_, {}, tuning_);
    push_mouse_button(false, SDL_BUTTON_LEFT, x, y);
    window_->poll(events);
    window_->draw(view_, {}, tuning_);
    window_->poll(events);
    return events;
  }

  std::unique_ptr<Window> window_;
  sim::ClothView view_;
  TuningValues tuning_;
  SDL_Window* sdl_window_ = nullptr;
};

const WindowEvent* find(const std::vector<WindowEvent>& events, Kind kind, const std::string& key = {}) {
  const auto it = std::find_if(events.begin(), events.end(),
                               [&](const WindowEvent& e) { return e.kind == kind && (key.empty() || e.key == key); });
  return it == events.end() ? nullptr : &*it;
}

TEST_F(Panel, SliderClickSetsAValueAndIsNotCurtainInput) {
  move_pointer(kForceScaleSlider[0], kForceScaleSlider[1]);
  const auto events = click(kForceScaleSlider[0], kForceScaleSlider[1]);
  EXPECT_EQ(find(events, Kind::mouse), nullptr) << "a click on the panel touched the cloth";
  EXPECT_EQ(find(events, Kind::mouse_up), nullptr);
  const WindowEvent* set = find(events, Kind::set_value, "pointer.force_scale");
  ASSERT_NE(set, nullptr) << "no set_value from the force scale slider";
  EXPECT_NE(set->value.find_first_of(".e"), std::string::npos) << "not TOML float text: " << set->value;
  EXPECT_NE(std::stof(set->value), tuning_.force_scale);
}

TEST_F(Panel, IntegerSliderSendsIntegerText) {
  move_pointer(kIterationsSlider[0], kIterationsSlider[1]);
  const auto events = click(kIterationsSlider[0], kIterationsSlider[1]);
  const WindowEvent* set = find(events, Kind::set_value, "sim.iterations");
  ASSERT_NE(set, nullptr) << "no set_value from the iterations slider";
  EXPECT_EQ(set->value.find_first_not_of("0123456789"), std::string::npos) << set->value;
  EXPECT_GT(std::stoi(set->value), tuning_.iterations);
}

TEST_F(Panel, ClickBesideThePanelTouchesTheCloth) {
  move_pointer(kClothBelowPanel[0], kClothBelowPanel[1]);
  const auto events = click(kClothBelowPanel[0], kClothBelowPanel[1]);
  const WindowEvent* touch = find(events, Kind::mouse);
  ASSERT_NE(touch, nullptr);
  EXPECT_FLOAT_EQ(touch->x, static_cast<float>(kClothBelowPanel[0]));
  EXPECT_NE(find(events, Kind::mouse_up), nullptr);
  EXPECT_EQ(find(events, Kind::set_value), nullptr);
}

}  // namespace
}  // namespace curtain::render
