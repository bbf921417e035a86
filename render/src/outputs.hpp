// The window's side of [[render.output]] tables: where each output is on the displays
// (one borderless window over all of them, each output a rectangle of it), the passes the
// OutputRenderer draws, the mouse mapped back through the warp to the world, the
// calibration screen and raw-input overlay drawn through the warp, each output's pixels for
// the screenshot, and warp mode ('w'): handles on the corners and grid points of the
// output under the mouse, dragged with the mouse or nudged with the arrow keys (1 px, 10
// with Shift), with the test pattern shown; each change goes to the app as a set_value of
// render.output.<n>.corners or .grid, so `s` saves it with the rest of the config.
#pragma once

#include <SDL.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "curtain/render/input_overlay.hpp"
#include "curtain/render/png_file.hpp"
#include "curtain/render/render_def.hpp"
#include "curtain/render/warp.hpp"
#include "curtain/render/window.hpp"
#include "framing.hpp"
#include "output_renderer.hpp"

namespace curtain::render {

// Each output's rectangle in screen points, from SDL's displays; false with an error that
// names the output and lists the displays when one is missing or its display_rect does not
// fit its display.
bool place_outputs(const std::vector<OutputDef>& outputs, std::vector<SDL_Rect>& rects, std::string& error);

// TOML text of a list of numbers, as set_value carries it ("[1.0, 2.5]").
std::string toml_number_list(const std::vector<double>& values);

class Outputs {
 public:
  // `rects`: place_outputs's, screen points.
  Outputs(const std::vector<OutputDef>& defs, std::vector<SDL_Rect> rects, float world_w, float world_h);

  // Takes changed tables (from the config) and their places; what warp mode itself just
  // sent comes back equal and changes nothing (the selected handle stays). The caller
  // places the window over bounds() again.
  void apply(const std::vector<OutputDef>& defs, std::vector<SDL_Rect> rects);
  // The window's rectangle: the union of the outputs', screen points.
  SDL_Rect bounds() const;
  // The passes, for `px_per_point` framebuffer px per point.
  std::vector<OutputPass> passes(double px_per_point) const;

  // A world point's place in the window, framebuffer px, in output `i` (nothing when it
  // is outside that output's world rectangle).
  std::optional<Point2> world_to_window(std::size_t i, Point2 world, double px_per_point) const;
  // The world point under a window position (framebuffer px), through the output under it.
  std::optional<Point2> window_to_world(Point2 px, double px_per_point) const;
  std::size_t count() const { return defs_.size(); }

  // Warp mode. toggle() starts it on the output under `mouse_px` (framebuffer px).
  bool warp_mode() const { return warp_mode_; }
  void toggle_warp_mode(Point2 mouse_px, double px_per_point);
  // An SDL event in warp mode; true when it was warp mode's (then not the curtain's).
  // Changes go into `out` as set_value events.
  bool handle(const SDL_Event& event, double px_per_point, std::vector<WindowEvent>& out);
  // Handles, the active output's outline and a line of help, on ImGui's foreground list.
  void draw_handles(double px_per_point) const;
  // The raw-input overlay and calibration screen, each point drawn through the warp of
  // every output that shows it.
  void draw_input_overlay(const InputOverlay& overlay, double px_per_point) const;

  // Output `i`'s pixels cut from a top-down RGB frame of the framebuffer.
  RgbImage crop(const RgbImage& frame, std::size_t i, double px_per_point) const;

 private:
  struct Handle {
    bool corner = true;
    int index = 0;  // corner 0..3, or grid point j * columns + i
  };
  std::optional<Warp> warp_of(std::size_t i, double px_per_point) const;
  std::optional<std::size_t> output_at(Point2 px, double px_per_point) const;
  std::vector<std::pair<Handle, Point2>> handles(std::size_t i, double px_per_point) const;
  // Moves the selected handle of the active output to `px` (framebuffer px); false when the
  // warp would be refused (a folded pin, a grid point outside the output).
  bool move_handle(Point2 px, double px_per_point, std::vector<WindowEvent>& out, bool send);
  void send(std::vector<WindowEvent>& out, bool corners) const;

  std::vector<OutputDef> defs_;
  std::vector<SDL_Rect> rects_;  // screen points
  float world_w_, world_h_;
  bool warp_mode_ = false;
  std::size_t active_ = 0;
  std::optional<Handle> selected_;
  bool dragging_ = false;
  bool dragged_ = false;  // the handle moved since the press: sent at the release
  Point2 grab_{};         // handle minus mouse, framebuffer px
};

}  // namespace curtain::render
