// Synthetic SDL input through a real window: mouse buttons and motion become world-px
// mouse events through the letterbox, keys become the app's events.
#include <gtest/gtest.h>

#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;
using Kind = WindowEvent::Kind;

std::vector<WindowEvent> poll(Window& window) {
  std::vector<WindowEvent> events;
  window.poll(events);
  return events;
}

std::vector<Kind> kinds(const std::vector<WindowEvent>& events) {
  std::vector<Kind> out;
  for (const WindowEvent& e : events) out.push_back(e.kind);
  return out;
}

RenderDef with_quit_key(std::string key) {
  RenderDef def = test_render_def();
  def.quit_key = std::move(key);
  return def;
}

class WindowInput : public ::testing::Test {
 protected:
  // A window of `w` × `h` framing a world of `world_w` × `world_h`, settled.
  void open(int w, int h, float world_w, float world_h, RenderDef def = test_render_def()) {
    def.window_width = w;
    def.window_height = h;
    window_ = open_window(def, world_w, world_h);
    ASSERT_NE(window_, nullptr);
    ASSERT_EQ(window_->size(), (std::array<int, 2>{w, h}));
    view_.world_width = world_w;
    view_.world_height = world_h;
    settle(*window_, view_);
  }

  std::unique_ptr<Window> window_;
  sim::ClothView view_;
};

TEST_F(WindowInput, LeftButtonInfluencesEveryPollWhileHeldThenMouseUp) {
  open(800, 480, 640.0f, 480.0f);  // bars of 80 px left and right, scale 1
  push_mouse_button(true, SDL_BUTTON_LEFT, 180, 200);
  auto events = poll(*window_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Kind::mouse);
  EXPECT_FLOAT_EQ(events[0].x, 100.0f);
  EXPECT_FLOAT_EQ(events[0].y, 200.0f);
  EXPECT_EQ(events[0].action, sim::PointerAction::influence);

  // Held and still: the app gets a sample every frame, so the cloth stays held.
  events = poll(*window_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Kind::mouse);
  EXPECT_FLOAT_EQ(events[0].x, 100.0f);

  push_mouse_motion(280, 300);
  events = poll(*window_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_FLOAT_EQ(events[0].x, 200.0f);
  EXPECT_FLOAT_EQ(events[0].y, 300.0f);

  push_mouse_button(false, SDL_BUTTON_LEFT, 280, 300);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::mouse_up}));
  EXPECT_TRUE(poll(*window_).empty());
}

TEST_F(WindowInput, RightAndMiddleButtonsTear) {
  open(800, 480, 640.0f, 480.0f);
  for (const Uint8 which : {Uint8{SDL_BUTTON_RIGHT}, Uint8{SDL_BUTTON_MIDDLE}}) {
    push_mouse_button(true, which, 400, 100);
    auto events = poll(*window_);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].action, sim::PointerAction::tear);
    EXPECT_FLOAT_EQ(events[0].x, 320.0f);
    EXPECT_FLOAT_EQ(events[0].y, 100.0f);
    push_mouse_button(false, which, 400, 100);
    EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::mouse_up}));
  }
}

TEST_F(WindowInput, ScaledLetterboxMapsBackToWorld) {
  open(800, 480, 1280.0f, 480.0f);  // scale 0.625: the box is 800 × 300 from y 90
  push_mouse_button(true, SDL_BUTTON_LEFT, 400, 240);
  auto events = poll(*window_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_FLOAT_EQ(events[0].x, 640.0f);
  EXPECT_FLOAT_EQ(events[0].y, 240.0f);
  push_mouse_motion(0, 90);  // the box's top left corner
  events = poll(*window_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_FLOAT_EQ(events[0].x, 0.0f);
  EXPECT_FLOAT_EQ(events[0].y, 0.0f);
  push_mouse_motion(100, 40);  // in the top bar: outside the world, passed on as is
  events = poll(*window_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_FLOAT_EQ(events[0].x, 160.0f);
  EXPECT_FLOAT_EQ(events[0].y, -80.0f);
  push_mouse_button(false, SDL_BUTTON_LEFT, 100, 40);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::mouse_up}));
}

TEST_F(WindowInput, AppKeysBecomeEvents) {
  open(640, 480, 640.0f, 480.0f);
  push_key(SDLK_r);
  push_key(SDLK_g);
  push_key(SDLK_s);
  push_key(SDLK_x);  // means nothing
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::restart, Kind::toggle_gravity, Kind::save_config}));
  push_key(SDLK_r, KMOD_NONE, true);  // auto-repeat
  push_key(SDLK_r, KMOD_LCTRL);
  EXPECT_TRUE(poll(*window_).empty());
}

TEST_F(WindowInput, EscapeQuitsByDefault) {
  open(640, 480, 640.0f, 480.0f);
  push_key(SDLK_q);
  EXPECT_TRUE(poll(*window_).empty());
  push_key(SDLK_ESCAPE);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::quit}));
}

TEST_F(WindowInput, QuitKeyCanBeQ) {
  open(640, 480, 640.0f, 480.0f, with_quit_key("q"));
  push_key(SDLK_ESCAPE);
  EXPECT_TRUE(poll(*window_).empty());
  push_key(SDLK_q);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::quit}));
}

TEST_F(WindowInput, GalleriesCanDisableTheQuitKeyAndApplyChangesIt) {
  open(640, 480, 640.0f, 480.0f, with_quit_key("none"));
  push_key(SDLK_ESCAPE);
  push_key(SDLK_q);
  EXPECT_TRUE(poll(*window_).empty());
  window_->apply(with_quit_key("escape"));
  push_key(SDLK_ESCAPE);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::quit}));
}

TEST_F(WindowInput, ClosingTheWindowQuitsOnce) {
  open(640, 480, 640.0f, 480.0f);
  SDL_Event close{};
  close.type = SDL_WINDOWEVENT;
  close.window.event = SDL_WINDOWEVENT_CLOSE;
  ASSERT_EQ(SDL_PushEvent(&close), 1);
  SDL_Event quit{};
  quit.type = SDL_QUIT;
  ASSERT_EQ(SDL_PushEvent(&quit), 1);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::quit}));
}

void push_window_event(SDL_WindowEventID what) {
  SDL_Event event{};
  event.type = SDL_WINDOWEVENT;
  event.window.event = static_cast<Uint8>(what);
  ASSERT_EQ(SDL_PushEvent(&event), 1) << SDL_GetError();
}

// A held button stays held through the window's other events; losing the focus ends the
// gesture (the release would go to another window), and only closing the window quits.
TEST_F(WindowInput, OnlyLosingTheFocusEndsAHeldGesture) {
  open(640, 480, 640.0f, 480.0f);
  push_mouse_button(true, SDL_BUTTON_LEFT, 100, 200);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::mouse}));
  for (const SDL_WindowEventID other : {SDL_WINDOWEVENT_EXPOSED, SDL_WINDOWEVENT_FOCUS_GAINED, SDL_WINDOWEVENT_ENTER,
                                        SDL_WINDOWEVENT_LEAVE, SDL_WINDOWEVENT_MOVED}) {
    push_window_event(other);
    const auto events = poll(*window_);
    EXPECT_EQ(kinds(events), (std::vector<Kind>{Kind::mouse})) << "window event " << int{other};
  }
  push_window_event(SDL_WINDOWEVENT_FOCUS_LOST);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::mouse_up}));
  EXPECT_TRUE(poll(*window_).empty());
}

TEST_F(WindowInput, WindowKeysToggleOverlaysWithoutAppEvents) {
  open(640, 480, 640.0f, 480.0f);
  push_key(SDLK_h);
  push_key(SDLK_p);
  EXPECT_TRUE(poll(*window_).empty());
  for (int i = 0; i < 3; ++i) window_->draw(view_, {}, {});
  push_key(SDLK_h);
  push_key(SDLK_p);
  EXPECT_TRUE(poll(*window_).empty());
  window_->draw(view_, {}, {});
  EXPECT_EQ(window_->gl_errors(), 0u);
}

TEST_F(WindowInput, ApplyResizesAndTheMouseFollowsTheNewFraming) {
  open(640, 480, 640.0f, 480.0f);
  RenderDef def = test_render_def(800, 480);
  window_->apply(def);
  settle(*window_, view_);
  ASSERT_EQ(window_->size(), (std::array<int, 2>{800, 480}));
  push_mouse_button(true, SDL_BUTTON_LEFT, 80, 0);  // now the box's top left corner
  const auto events = poll(*window_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_FLOAT_EQ(events[0].x, 0.0f);
  EXPECT_FLOAT_EQ(events[0].y, 0.0f);
  push_mouse_button(false, SDL_BUTTON_LEFT, 80, 0);
  EXPECT_EQ(kinds(poll(*window_)), (std::vector<Kind>{Kind::mouse_up}));
}

TEST_F(WindowInput, FullscreenTogglesAndComesBack) {
  open(640, 480, 640.0f, 480.0f);
  push_key(SDLK_f);
  EXPECT_TRUE(poll(*window_).empty());
  settle(*window_, view_);  // the size a window manager grants is up to it; only no errors
  push_key(SDLK_f);
  EXPECT_TRUE(poll(*window_).empty());
  settle(*window_, view_);
  EXPECT_EQ(window_->size(), (std::array<int, 2>{640, 480}));
  EXPECT_EQ(window_->gl_errors(), 0u);
}

}  // namespace
}  // namespace curtain::render
