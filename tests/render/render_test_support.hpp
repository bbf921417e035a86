// Shared by the render tests: the scripted scene behind the golden image, PNG decoding,
// pixel statistics, synthetic SDL input, and where test output goes.
#pragma once

#include <SDL.h>

#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "curtain/render/png_file.hpp"
#include "curtain/render/window.hpp"
#include "curtain/sim/cloth_view.hpp"

namespace curtain::render::testing {

// The default curtain (81 × 57, sleep off) after 120 substeps (1.8 s at 60 fps frames)
// with a tearing hand drawn down its middle: a slit the cloth stays hanging around, so
// the curtain keeps its place while the cut shows as a gap. The hand is still there at
// the end, so the view has one tear marker. Deterministic: the same view every run.
sim::ClothView torn_curtain_view();
// Where the tearing hand went: x and the y range, world px.
inline constexpr float kSlitX = 320.0f;
inline constexpr float kSlitFromY = 90.0f;
inline constexpr float kSlitToY = 240.0f;

// A 256 × 256 cloth in a 1300 × 1400 world at rest (for the big-cloth bench and tests).
sim::ClothView big_curtain_view(int substeps);

// A window for tests: 640 × 480 by default, vsync off, sized `w` × `h`.
RenderDef test_render_def(int w = 640, int h = 480);

std::optional<RgbImage> load_png(const std::string& path);
// `dir`/`name`-`driver`.png in the test output directory; the driver suffix keeps the
// Xvfb and offscreen runs of one test, which ctest may run at once, apart.
std::string output_path(const std::string& name);
std::string golden_path(const std::string& name);

// A pixel the line color (black by default) covers, as opposed to the white background
// and the dark grey bars outside the world box (render.letterbox_color, #303030).
inline bool is_dark(const std::uint8_t* p) { return p[0] < 40 && p[1] < 40 && p[2] < 40; }
// The default render.letterbox_color.
inline bool is_letterbox(const std::uint8_t* p) { return p[0] == 0x30 && p[1] == 0x30 && p[2] == 0x30; }
const std::uint8_t* pixel(const RgbImage& image, int x, int y);
// Dark pixels in [x0, x1) × [y0, y1), clipped to the image.
std::size_t count_dark(const RgbImage& image, int x0, int y0, int x1, int y1);
std::size_t count_dark(const RgbImage& image);
std::size_t count_different(const RgbImage& a, const RgbImage& b);
// The fraction of `a`'s dark pixels that have a dark pixel of `b` within `reach` px.
double dark_coverage(const RgbImage& a, const RgbImage& b, int reach);

// Opens a window or fails the current test with SDL's reason.
std::unique_ptr<Window> open_window(const RenderDef& def, float world_w, float world_h,
                                    const OpenOptions& options = {});
// Draws one frame and takes its screenshot.
std::optional<RgbImage> draw_and_capture(Window& window, const sim::ClothView& view, const std::string& name,
                                         const HudInfo& hud = {}, const TuningValues& tuning = {});
// Lets the window settle: drains the events the X server sends when a window maps (so
// synthetic input afterwards is not overtaken by a real motion event) and draws a frame.
void settle(Window& window, const sim::ClothView& view);

void push_key(SDL_Keycode key, Uint16 modifiers = KMOD_NONE, bool repeat = false);
void push_mouse_button(bool down, Uint8 button, int x, int y);
void push_mouse_motion(int x, int y);

// Sets (or with nullptr unsets) an environment variable for the life of the guard.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value);
  ~ScopedEnv();
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

}  // namespace curtain::render::testing
