// The SDL side of the window: creating the window and its GL 3.3 core context, fullscreen,
// display choice, cursor and vsync, and turning SDL's key and mouse events into the app's
// WindowEvents. No GL drawing happens here.
#pragma once

#include <SDL.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "curtain/render/render_def.hpp"
#include "curtain/render/window.hpp"
#include "framing.hpp"

namespace curtain::render {

enum class QuitKey { escape, q, none };
// "escape", "q" or "none" (RenderDef.quit_key). The config rejects anything else; an
// unknown name here keeps the default, escape.
QuitKey parse_quit_key(const std::string& name);

// What a key press means. The app acts on the first four; the window on the toggles.
enum class KeyCommand {
  none,
  quit,
  restart,
  toggle_gravity,
  save_config,
  toggle_hud,
  toggle_panel,
  toggle_fullscreen,
  toggle_raw_overlay,
  toggle_warp_mode  // 'w': aiming the outputs ([[render.output]])
};
// Auto-repeats and chords with Ctrl, Alt or the system key mean nothing, so holding 'r'
// does not restart over and over and desktop shortcuts pass by.
KeyCommand key_command(const SDL_KeyboardEvent& key, QuitKey quit);

// Mouse buttons → the app's mouse events. While a button that was pressed on the curtain
// is held, every poll emits one `mouse` at the current position (a held, still mouse
// keeps holding the cloth, as in the original); releasing every button emits one
// `mouse_up`. Right or middle → tear, left alone → influence.
class MouseGesture {
 public:
  // `ui_owns_press`, for a button press: the overlays own it (Overlays::owns_press: it is
  // on the panel), so it and the drag it starts are the panel's, never the curtain's.
  // Motion is tracked either way.
  void handle(const SDL_Event& event, bool ui_owns_press);
  // The window lost focus: the release may never arrive, so end the gesture now.
  void cancel();
  // Emits this poll's events. `px_per_point` converts SDL's window coordinates to
  // framebuffer pixels (2 on a high-density screen), `box` those to world px.
  void finish_poll(const Letterbox& box, float px_per_point, std::vector<WindowEvent>& out);
  // The same through any map of framebuffer px to world px (the outputs' warps).
  void finish_poll(const std::function<WorldPoint(float, float)>& to_world, float px_per_point,
                   std::vector<WindowEvent>& out);
  // The last position, window points.
  std::array<int, 2> position() const { return {x_, y_}; }

 private:
  std::uint32_t held_ = 0;               // SDL_BUTTON_*MASK of curtain buttons still down
  std::uint32_t pressed_this_poll_ = 0;  // so a click shorter than a frame still counts
  bool gesture_open_ = false;            // a `mouse` went out and its `mouse_up` has not
  int x_ = 0, y_ = 0;                    // last known position, window points
};

// "0 \"Virtual-1\" 1280x800 at 0,0; 1 ..." for every display SDL knows, for the log
// lines that name a display that is not there.
std::string list_displays();

class Platform {
 public:
  // Initialises SDL video, creates the window on `def.display` and a GL 3.3 core context
  // (a debug context when `gl_debug`), and makes it current. nullptr + `error` when there
  // is no display or no such context.
  static std::unique_ptr<Platform> open(const RenderDef& def, bool gl_debug, std::string& error);
  ~Platform();
  Platform(const Platform&) = delete;
  Platform& operator=(const Platform&) = delete;

  SDL_Window* window() const { return window_; }
  SDL_GLContext gl_context() const { return context_; }
  // SDL's loader, for GlApi and anything else that needs GL entry points.
  static void* gl_proc(const char* name) { return SDL_GL_GetProcAddress(name); }
  std::string video_driver() const;

  std::array<int, 2> framebuffer_size() const;
  // Framebuffer px per window point (mouse coordinates are in points).
  float px_per_point() const;

  // Applies what changed between `previous` and `def`: vsync, cursor, fullscreen,
  // display and window size.
  void apply(const RenderDef& def, const RenderDef& previous);
  // Desktop fullscreen on render.display: the window is first made borderless on that
  // display's bounds, so it fills the display with a window manager and without one.
  // Leaving it restores the windowed size and border explicitly: not every SDL driver
  // does (X11 without a window manager, offscreen).
  void set_fullscreen(bool on);
  bool fullscreen() const;
  // False while the window is minimised or hidden (nothing to draw for).
  bool visible() const;
  // The bounds of display `display`, or false with an `error` that lists the displays
  // there are (index, name, bounds). Needs SDL video initialised.
  static bool display_bounds(int display, SDL_Rect& bounds, std::string& error);
  void swap() { SDL_GL_SwapWindow(window_); }
  // True once the X server died or closed the connection (Xlib's I/O error, which would
  // otherwise exit the process, is caught for this display; or the socket hung up). Then
  // nothing may call SDL or GL for this window again, not even to destroy it.
  bool display_lost();
  // A borderless window over `rect` (screen points): the outputs' displays, one window.
  void cover(const SDL_Rect& rect);

 private:
  Platform() = default;
  void apply_vsync(bool on);
  void watch_x11_connection();

  SDL_Window* window_ = nullptr;
  SDL_GLContext context_ = nullptr;
  bool video_initialised_ = false;
  std::array<int, 2> windowed_size_{};  // points; what leaving fullscreen goes back to
  int display_ = 0;                     // render.display, checked to exist
  int x11_fd_ = -1;                     // the X connection, when the driver is x11
  bool display_lost_ = false;           // set by Xlib's I/O error exit handler too
};

}  // namespace curtain::render
