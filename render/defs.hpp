// Settings of the window and its overlays. Header-only so config/ can hold them without
// linking SDL or OpenGL.
#pragma once

#include <array>
#include <string>

namespace curtain::render {

struct RenderDef {
  // Window size in screen pixels when not fullscreen. Range [64, 16384].
  // Defaults 640 × 480 (the original).
  int window_width = 640;
  int window_height = 480;
  // Start fullscreen (the 'f' key toggles). Default false.
  bool fullscreen = false;
  // Display index for the window and fullscreen. Range [0, 16]. Default 0.
  int display = 0;
  // Hide the mouse cursor over the window (galleries). Default false.
  bool hide_cursor = false;
  // Wait for the display's refresh. Default true.
  bool vsync = true;
  // Colours as "#rrggbb". Defaults: black lines on white, like the original.
  std::string background = "#ffffff";
  std::string line_color = "#000000";
  // Line width, screen px. Range [0.5, 16]. Default 1.
  float line_width = 1.0f;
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
