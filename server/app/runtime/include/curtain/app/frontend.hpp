// What a command shows its picture on and hears its keys and mouse from: the SDL window,
// or nothing at all (headless). The runtime drives either the same way; only
// frontend.cpp knows whether the window was built (CURTAIN_WITH_RENDER).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "curtain/config/config.hpp"
#include "curtain/render/window.hpp"
#include "curtain/sim/cloth_view.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

// The frame interval of a minimised or hidden window: 10 frames/s, enough for its events
// (a restore, a quit) and for the sim, which keeps time (docs/architecture.md, Time).
inline constexpr std::int64_t kHiddenFrameNs = 100'000'000;

class Frontend {
 public:
  virtual ~Frontend() = default;

  // True for the SDL window, false when headless.
  virtual bool has_window() const = 0;
  // Window events since the last call, appended (quit, keys, mouse, panel edits).
  virtual void poll(std::vector<render::WindowEvent>& out) = 0;
  // Draws one frame of the snapshot with its HUD and tuning panel.
  virtual void draw(const sim::ClothView& view, const render::HudInfo& hud, const render::TuningValues& tuning) = 0;
  // Applies changed render settings (a reload, the panel, /curtain/set).
  virtual void apply(const render::RenderDef& def) = 0;
  // True when presenting a frame waits for the display (vsync), so the loop need not sleep.
  // Only asked for: a driver may refuse or ignore it, and the swap returns at once.
  virtual bool paces_frames() const = 0;
  // The shortest time from one frame's start to the next one's, ns, which the loop waits
  // out whatever paces_frames() says: 1 s / render.max_fps with a window (0 = no cap), a
  // slow rate (kHiddenFrameNs) while the window is minimised or hidden and draws nothing,
  // 0 headless.
  virtual std::int64_t frame_interval_ns() const { return 0; }
  // Why images named by apply() could not be read (a file corrupt once the window's
  // loader decoded it, larger than the GPU allows, changed on disk since the config was
  // checked), each once since the last call. The cloth keeps its last good image.
  virtual std::vector<std::string> take_image_problems() { return {}; }
  // Why the window's [[render.output]] tables changed nothing (render::Window's), whole lines.
  virtual std::vector<std::string> take_output_problems() { return {}; }
  // The GL renderer the window draws with (GL_RENDERER, "llvmpipe (LLVM 15.0.6, 256
  // bits)"); "" headless.
  virtual std::string renderer() const { return ""; }
  // Writes the picture as PNG: the window's last frame, or `view` drawn on the CPU.
  virtual bool screenshot(const sim::ClothView& view, const std::string& png_path, std::string& error) = 0;
};

// The SDL window, or nullptr with `error` saying why (no display, no GL, or built
// without the window). `images`: what the config's check at start decoded
// (config::LoadResult::images), shown without reading the files again.
std::unique_ptr<Frontend> open_window_frontend(const config::Config& config, std::string& error,
                                               const std::vector<render::DecodedImage>& images = {});
// A frontend with no window.
std::unique_ptr<Frontend> headless_frontend(const config::Config& config);

// The SDL window when `want_window` and it opens, else headless. When a window was wanted
// and none opened, the log says why, then `headless_note` ("running headless; ...").
std::unique_ptr<Frontend> open_frontend(const config::Config& config, bool want_window, const char* headless_note,
                                        util::Logger& log, const std::vector<render::DecodedImage>& images = {});

}  // namespace curtain::app
