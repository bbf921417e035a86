#include "tests/render/render_test_support.hpp"

#include <gtest/gtest.h>
#include <stb_image.h>

#include <algorithm>
#include <filesystem>

#include "curtain/sim/executor.hpp"
#include "curtain/sim/simulation.hpp"
#include "tests/sim/scene.hpp"

namespace curtain::render::testing {

sim::ClothView torn_curtain_view() {
  using sim::testing::kMs;
  sim::Simulation sim(sim::testing::default_scene(), 8);
  sim::InlineExecutor executor;
  // Samples at 30 Hz like a bridge, from 0.6 s to 1.5 s; the source times out 0.5 s after
  // its last sample, so at 1.8 s it is still active.
  std::vector<sim::PointerSample> timeline;
  const std::int64_t start = 600 * kMs, duration = 900 * kMs, period = 33'333'333;
  for (std::int64_t t = 0; t <= duration; t += period) {
    sim::PointerSample sample;
    sample.time_ns = start + t;
    sample.x = kSlitX;
    sample.y = kSlitFromY + (kSlitToY - kSlitFromY) * static_cast<float>(t) / static_cast<float>(duration);
    sample.action = sim::PointerAction::tear;
    timeline.push_back(sample);
  }
  sim::testing::run_frames(sim, executor, timeline, 120, [] { return std::int64_t{16'666'667}; });
  sim::ClothView view;
  sim::capture(sim, view);
  return view;
}

sim::ClothView big_curtain_view(int substeps) {
  sim::SimDef def = sim::testing::default_scene();
  def.cloth.columns = 256;
  def.cloth.rows = 256;
  def.world.width = 1300.0f;
  def.world.height = 1400.0f;
  sim::Simulation sim(def, 8);
  sim::InlineExecutor executor;
  for (int i = 0; i < substeps; ++i) sim.substep(executor);
  sim::ClothView view;
  sim::capture(sim, view);
  return view;
}

RenderDef test_render_def(int w, int h) {
  RenderDef def;
  def.window_width = w;
  def.window_height = h;
  def.vsync = false;
  return def;
}

std::optional<RgbImage> load_png(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (data == nullptr) return std::nullopt;
  RgbImage image;
  image.width = w;
  image.height = h;
  image.pixels.assign(data, data + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  stbi_image_free(data);
  return image;
}

std::string output_path(const std::string& name) {
  const std::filesystem::path dir = CURTAIN_RENDER_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  const char* driver = std::getenv("SDL_VIDEODRIVER");
  const std::string suffix = driver != nullptr && *driver != '\0' ? driver : "default";
  return (dir / (name + "-" + suffix + ".png")).string();
}

std::string golden_path(const std::string& name) {
  return (std::filesystem::path(CURTAIN_RENDER_GOLDEN_DIR) / (name + ".png")).string();
}

const std::uint8_t* pixel(const RgbImage& image, int x, int y) {
  return &image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                        static_cast<std::size_t>(x)) *
                       3];
}

std::size_t count_dark(const RgbImage& image, int x0, int y0, int x1, int y1) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  std::size_t count = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) count += is_dark(pixel(image, x, y)) ? 1 : 0;
  return count;
}

std::size_t count_dark(const RgbImage& image) { return count_dark(image, 0, 0, image.width, image.height); }

std::size_t count_different(const RgbImage& a, const RgbImage& b) {
  if (a.width != b.width || a.height != b.height) return std::max(a.pixels.size(), b.pixels.size()) / 3;
  std::size_t count = 0;
  for (std::size_t i = 0; i < a.pixels.size(); i += 3) {
    count += (a.pixels[i] != b.pixels[i] || a.pixels[i + 1] != b.pixels[i + 1] || a.pixels[i + 2] != b.pixels[i + 2]);
  }
  return count;
}

double dark_coverage(const RgbImage& a, const RgbImage& b, int reach) {
  std::size_t dark = 0, covered = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (!is_dark(pixel(a, x, y))) continue;
      ++dark;
      covered += count_dark(b, x - reach, y - reach, x + reach + 1, y + reach + 1) > 0 ? 1 : 0;
    }
  }
  return dark == 0 ? 0.0 : static_cast<double>(covered) / static_cast<double>(dark);
}

std::unique_ptr<Window> open_window(const RenderDef& def, float world_w, float world_h, const OpenOptions& options) {
  std::string error;
  auto window = Window::open(def, world_w, world_h, error, options);
  EXPECT_NE(window, nullptr) << "no window: " << error;
  return window;
}

std::optional<RgbImage> draw_and_capture(Window& window, const sim::ClothView& view, const std::string& name,
                                         const HudInfo& hud, const TuningValues& tuning) {
  window.draw(view, hud, tuning);
  const std::string path = output_path(name);
  std::string error;
  EXPECT_TRUE(window.screenshot(path, error)) << error;
  return load_png(path);
}

void settle(Window& window, const sim::ClothView& view) {
  std::vector<WindowEvent> ignored;
  for (int i = 0; i < 3; ++i) {
    SDL_Delay(10);
    window.poll(ignored);
    window.draw(view, {}, {});
  }
  window.poll(ignored);
}

void push_key(SDL_Keycode key, Uint16 modifiers, bool repeat) {
  SDL_Event event{};
  event.type = SDL_KEYDOWN;
  event.key.state = SDL_PRESSED;
  event.key.repeat = repeat ? 1 : 0;
  event.key.keysym.sym = key;
  event.key.keysym.scancode = SDL_GetScancodeFromKey(key);
  event.key.keysym.mod = modifiers;
  ASSERT_EQ(SDL_PushEvent(&event), 1) << SDL_GetError();
  event.type = SDL_KEYUP;
  event.key.state = SDL_RELEASED;
  ASSERT_EQ(SDL_PushEvent(&event), 1) << SDL_GetError();
}

void push_mouse_button(bool down, Uint8 button, int x, int y) {
  SDL_Event event{};
  event.type = down ? SDL_MOUSEBUTTONDOWN : SDL_MOUSEBUTTONUP;
  event.button.button = button;
  event.button.state = down ? SDL_PRESSED : SDL_RELEASED;
  event.button.clicks = 1;
  event.button.x = x;
  event.button.y = y;
  ASSERT_EQ(SDL_PushEvent(&event), 1) << SDL_GetError();
}

void push_mouse_motion(int x, int y) {
  SDL_Event event{};
  event.type = SDL_MOUSEMOTION;
  event.motion.x = x;
  event.motion.y = y;
  ASSERT_EQ(SDL_PushEvent(&event), 1) << SDL_GetError();
}

ScopedEnv::ScopedEnv(const char* name, const char* value) : name_(name) {
  if (const char* old = std::getenv(name)) old_ = old;
  if (value != nullptr)
    setenv(name, value, 1);
  else
    unsetenv(name);
}

ScopedEnv::~ScopedEnv() {
  if (old_)
    setenv(name_.c_str(), old_->c_str(), 1);
  else
    unsetenv(name_.c_str());
}

}  // namespace curtain::render::testing
