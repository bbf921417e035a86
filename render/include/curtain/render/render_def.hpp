// Settings of the window and its overlays. Header-only so config/ can hold them without
// linking SDL or OpenGL. Units and defaults are given at each field, the range as code
// (a `<field>_range` member; server/sim/include/curtain/sim/value_range.hpp is header-only too);
// config/src/schema.cpp validates them.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "curtain/sim/value_range.hpp"

namespace curtain::render {

// One projector: a [[render.output]] table. The part of the world it shows is drawn into
// an off-screen image of the output's size, then resampled through its warp (a corner
// pin with a bilinear grid on top, as Cinder-Warping's perspective-bilinear warp) onto
// the display, faded where its world rectangle overlaps another output's.
// docs/projection.md is the projectionist's guide; warp.hpp has the geometry.
struct OutputDef {
  // The display it fills, by SDL's index (from 0) or by name (display_name, when not "").
  int display = 0;
  std::string display_name;
  static constexpr sim::ValueRange display_range{0, 16};
  // The part of the display it fills, display px: {x, y, w, h}; {} = all of it. Two
  // outputs on one display must not overlap.
  std::vector<double> display_rect;
  // Output px. The headless screenshot draws this size; the window takes the display's
  // (or display_rect's) and scales corners and grid from this size to it. Default 1920x1080.
  std::vector<std::int64_t> size{1920, 1080};
  static constexpr sim::ValueRange size_range{16, 16384};
  // The world px it shows: {x, y, w, h}; {} = the whole world box.
  std::vector<double> world_rect;
  // Where the world rectangle's top-left, top-right, bottom-right and bottom-left land,
  // output px, {x0, y0, ..., x3, y3}; {} = its letterboxed rectangle in the output.
  std::vector<double> corners;
  // Control points of the bilinear grid, columns x rows (2..16 each); {} = no grid.
  std::vector<std::int64_t> grid_size;
  static constexpr sim::ValueRange grid_points_range{2, 16};
  // Each grid point's offset from where the corner pin puts it, output px, {dx, dy} row by
  // row from the top left; {} = all zero.
  std::vector<double> grid;
  // The edge blend where this output's world rectangle overlaps another's, as
  // Cinder-Warping's: one value for every edge or four (left, top, right, bottom).
  // exponent: the ramp's curve; gamma: the projector's, so the light adds up rather than
  // the pixel values; luminance: the blend's value at the middle of the band.
  std::vector<double> blend_exponent{2.0};
  std::vector<double> blend_gamma{2.2};
  std::vector<double> blend_luminance{0.5};
  static constexpr sim::ValueRange blend_exponent_range{0.1, 10};
  static constexpr sim::ValueRange blend_gamma_range{0.1, 5};
  static constexpr sim::ValueRange blend_luminance_range{0, 1};
  // out = black_lift + (1 - black_lift) * gain * color, per output, to match projectors:
  // one value for every channel, or three (red, green, blue) for their color differences.
  std::vector<double> gain{1.0};
  static constexpr sim::ValueRange gain_range{0, 4};
  std::vector<double> black_lift{0.0};
  static constexpr sim::ValueRange black_lift_range{0, 1};

  bool operator==(const OutputDef&) const = default;
};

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
  // Colors as "#rrggbb". Defaults: black lines on white, like the original.
  std::string background = "#ffffff";
  std::string line_color = "#000000";
  // The window outside the world box (the bars beside or above and below it when the
  // window's shape is not the world's), "#rrggbb". Default "#303030", a dark grey unlike
  // the white background, so the world box's edge shows when aiming a projector.
  std::string letterbox_color = "#303030";
  // Line width, screen px. Default 1.
  float line_width = 1.0f;
  static constexpr sim::ValueRange line_width_range{0.5, 16};
  // How the cloth is drawn (docs/configuration.md, "Styles"):
  //  "lines": every live link as a line of line_color, as the original drew it;
  //  "shaded": every grid cell as two triangles filled with cloth_color, shaded by how
  //    much each is compressed against its rest area (fold_shading), back_color where
  //    the cloth has turned over;
  //  "textured": the same triangles carrying the `texture` image, mapped by each
  //    particle's rest position, so it moves and stretches with the cloth.
  // A triangle is drawn only while both of its structural links are alive, so a tear
  // opens onto the background (or the backdrop). Default "lines".
  std::string style = "lines";
  // The image on the cloth in the "textured" style: a PNG or JPEG file, stretched over
  // the cloth's rest rectangle. Relative paths in a config file are relative to that
  // file's directory. Required by "textured"; "" otherwise. Default "".
  std::string texture;
  // A second image behind the curtain, stretched over the world box and seen through
  // tears (every style). "" = the plain background color. Default "".
  std::string backdrop;
  // The front of the cloth in the "shaded" style, "#rrggbb". Default "#d9d2c5" (linen).
  std::string cloth_color = "#d9d2c5";
  // Where the cloth has turned over (a triangle's winding flipped), "#rrggbb", or "" for
  // the front (cloth_color or the texture) darkened by kBackDarkening. Default "".
  std::string back_color;
  // How dark a fully compressed triangle gets: brightness = 1 - fold_shading ×
  // (1 - area / rest area), for area below the rest area. 0 = flat color. Default 0.6.
  float fold_shading = 0.6f;
  static constexpr sim::ValueRange fold_shading_range{0, 1};
  // The largest image side accepted, px: what Mesa's llvmpipe and common desktop GPUs take
  // as a texture (GL_MAX_TEXTURE_SIZE); the window also refuses an image larger than its
  // own GPU's limit.
  static constexpr int kMaxImageSide = 16384;
  // The most pixels (width × height) render.texture or render.backdrop may have, read from
  // the header before any pixel is decoded; a decode may also use at most 20 bytes per
  // pixel of it (render/include/curtain/render/image_check.hpp). Default 16,777,216 (4096 × 4096, 335 MB for a
  // decode): twice the 8.3 M pixels of a 4K UHD projector, and either image is stretched
  // over at most the window, so more pixels than the display has are never seen.
  std::int64_t max_image_pixels = 16'777'216;
  static constexpr sim::ValueRange max_image_pixels_range{1, 268'435'456};  // up to 16384²
  // Draw positions interpolated between the last two substeps (smooth motion when the
  // display rate and h differ). Never changes the sim. Default false.
  bool interpolate = false;
  // Show the HUD (the 'h' key toggles) and pointer markers. Defaults false and true.
  bool hud = false;
  bool markers = true;
  // The window corner the HUD sits in: "bottom_left", "bottom_right", "top_left" or
  // "top_right". Default "bottom_left": below the default cloth, never over the top rows
  // a hand sweeps.
  std::string hud_corner = "bottom_left";
  // Show the tuning panel (the 'p' key toggles). Default false.
  bool panel = false;
  // Show the raw-input overlay (the 'i' key toggles): each source's raw point, where the
  // mapping puts it, its gate reading and why its last sample did nothing. Default false.
  bool raw_overlay = false;
  // Key that quits: "escape", "q", or "none" (galleries). Default "escape".
  std::string quit_key = "escape";
  // [[render.output]] tables: none = one letterboxed window, as without projection mapping.
  std::vector<OutputDef> outputs;
  static constexpr std::size_t kMaxOutputs = 8;
};

}  // namespace curtain::render
