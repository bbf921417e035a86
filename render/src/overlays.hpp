// Dear ImGui on top of the cloth: pointer markers, the HUD and the tuning panel. Uses the
// SDL2 and OpenGL3 backends that Debian's libimgui.a ships prebuilt. Owns its own ImGui
// context and makes it current in every call, so nothing depends on ImGui's global
// "current context" having been left alone by someone else.
#pragma once

#include <SDL.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "curtain/render/window.hpp"
#include "curtain/sim/cloth_view.hpp"
#include "framing.hpp"
#include "style.hpp"

struct ImGuiContext;

namespace curtain::render {

// Which overlays are up. The panel's close button clears `panel`.
struct OverlayVisibility {
  bool hud = false;
  bool panel = false;
};

// TOML text for a set_value event: floats always carry a '.' or an exponent (so TOML
// reads them as floats), in the shortest form that reads back to the same float.
std::string toml_float(float value);
std::string toml_int(int value);

class Overlays {
 public:
  // Needs the GL context current. nullptr + `error` if a backend fails to start.
  static std::unique_ptr<Overlays> create(SDL_Window* window, SDL_GLContext context, std::string& error);
  ~Overlays();
  Overlays(const Overlays&) = delete;
  Overlays& operator=(const Overlays&) = delete;

  // Hands the event to ImGui, and follows the pointer from motion and button events:
  // ImGui 1.86's SDL backend reads the position from SDL's global mouse state, which on
  // X11 stops following the pointer while a button holds it (SDL captures the mouse), so
  // a slider or the panel's title bar would never see the drag. The events always do.
  void process_event(const SDL_Event& event);
  // Whether a button pressed at (x, y), window points, is a click on the overlays: on the
  // panel as it was last drawn, or while one of its widgets is in use (a value being
  // typed). Such a press, and the drag it starts, is never curtain input.
  bool owns_press(int x, int y) const;
  // Whether ImGui takes the keyboard (a value is being typed): keys are then not commands.
  bool wants_keyboard() const;

  // Lays out this frame: markers for `view.pointers` (when `style.markers`), then the HUD
  // and the panel if visible. Each panel edit appends a set_value (or restart/save_config) to `edits`.
  // `extra` draws more (the outputs' handles and warped overlays) in the same frame.
  void build(const sim::ClothView& view, const HudInfo& hud, const TuningValues& tuning, const Letterbox& box,
             const Style& style, OverlayVisibility& visible, std::vector<WindowEvent>& edits,
             const std::function<void()>& extra = {});
  // Draws what the last build() laid out; calling it again draws the same thing.
  void render() const;

 private:
  explicit Overlays(ImGuiContext* context) : context_(context) {}
  void activate() const;
  void feed_pointer();
  void draw_panel(const TuningValues& tuning, bool& open, std::vector<WindowEvent>& edits);
  // What one slider did this frame.
  struct SliderState {
    bool typing = false;    // a value is being typed into it (ctrl+click), this frame or the last
    bool changed = false;   // its value changed
    bool released = false;  // let go after a change (the end of a drag or click)
    void after_widget();
  };
  // One slider's change: a dragged or clicked value goes out at once (not settled) and
  // once more, settled, when it is let go; a typed one waits until the typing ends
  // (Enter, or a click elsewhere), then goes out once, settled, if it differs from the
  // value shown (Escape restores that value: nothing goes out).
  void slider_edit(unsigned id, const SliderState& state, const char* key, std::string value, const std::string& shown,
                   std::vector<WindowEvent>& edits);

  ImGuiContext* context_ = nullptr;
  bool sdl_backend_ = false, gl_backend_ = false;
  bool has_frame_ = false;
  // The pointer as the events left it, window points; the press position until the
  // frame that sees the press (so a press and a move within one frame click where the
  // button went down).
  float pointer_x_ = 0.0f, pointer_y_ = 0.0f;
  bool pointer_known_ = false;
  bool press_pending_ = false;
  float press_x_ = 0.0f, press_y_ = 0.0f;
  // The panel's rectangle as last drawn (points); empty while it is hidden.
  float panel_x0_ = 0.0f, panel_y0_ = 0.0f, panel_x1_ = 0.0f, panel_y1_ = 0.0f;
  // Typed values not yet applied, by slider: key and TOML text.
  std::map<unsigned, std::pair<std::string, std::string>> typed_;
};

}  // namespace curtain::render
