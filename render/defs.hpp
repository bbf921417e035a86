// Settings of the window and its overlays. Header-only so config/ can hold them without
// linking SDL or OpenGL. Units and defaults are given at each field, the range as code
// (a `<field>_range` member; server/sim/value_range.hpp is header-only too);
// config/schema.cpp validates them.
#pragma once

#include <array>
#include <string>

#include "server/sim/value_range.hpp"

namespace curtain::render {

struct RenderDef {
  // Window size in screen pixels when not fullscreen. Defaults 640 × 480 (the original).
  int window_width = 640;
  int window_height = 480;
  static constexpr sim::ValueRange window_size_range{64, 16384};  // of width and of height
  // Whether `curtain run` needs a window:
  //  "auto": open one if there is a display, else warn and run headless (development);
  //  "required": wait up to display_wait_s for the display, then exit 1 so a supervisor
  //    (systemd's Restart=always) starts curtain again: the window always comes back;
  //  "off": headless, as --headless.
  // Default "auto"; the gallery configs in config/ use "required".
  std::string window = "auto";
  // How long "required" waits for a display before exiting 1, seconds. Default 30.
  double display_wait_s = 30.0;
  static constexpr sim::ValueRange display_wait_s_range{0, 3600};
  // Start fullscreen (the 'f' key toggles). Default false.
  bool fullscreen = false;
  // Display index for the window and fullscreen (SDL's numbering, from 0). One that does
  // not exist is an error that lists the displays there are (index, name, bounds), never
  // a silent move to another screen. Default 0.
  int display = 0;
  static constexpr sim::ValueRange display_range{0, 16};
  // Hide the mouse cursor over the window (galleries). Default false.
  bool hide_cursor = false;
  // Wait for the display's refresh. Default true.
  bool vsync = true;
  // Most frames per second the window loop runs, measured from one frame's start to the
  // next, so it holds whether vsync took or not (a refused or ignored vsync returns from
  // the swap at once and the loop would spin a core). 0 = no cap. Headless runs are not
  // capped (they wake once per substep). The cap slows the picture, never the sim: when
  // 1/max_fps is longer than sim.max_substeps substeps, the loop wakes after
  // sim.max_substeps substeps instead, so no time is dropped. Default 120: above the
  // 60 Hz of the usual projector, so a working vsync is what paces it there, and at
  // 120 Hz displays too; set 0 or the refresh rate for faster displays.
  int max_fps = 120;
  static constexpr sim::ValueRange max_fps_range{0, 1000};
  // Colours as "#rrggbb". Defaults: black lines on white, like the original.
  std::string background = "#ffffff";
  std::string line_color = "#000000";
  // Line width, screen px. Default 1.
  float line_width = 1.0f;
  static constexpr sim::ValueRange line_width_range{0.5, 16};
  // Draw positions interpolated between the last two substeps (smooth motion when the
  // display rate and h differ). Never changes the sim. Default false.
  bool interpolate = false;
  // Show the HUD (the 'h' key toggles) and pointer markers. Defaults false and true.
  bool hud = false;
  bool markers = true;
  // Show the tuning panel (the 'p' key toggles). Default false.
  bool panel = false;
  // Key that quits: "escape", "q", or "none" (galleries). Default "escape".
  std::string quit_key = "escape";
};

}  // namespace curtain::render
