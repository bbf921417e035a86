// Dear ImGui on top of the cloth: pointer markers, the HUD and the tuning panel. Uses the
// SDL2 and OpenGL3 backends that Debian's libimgui.a ships prebuilt. Owns its own ImGui
// context and makes it current in every call, so nothing depends on ImGui's global
// "current context" having been left alone by someone else.
#pragma once

#include <SDL.h>

#include <functional>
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

  void process_event(const SDL_Event& event);
  // Whether ImGui used the mouse or keyboard last frame (pointer over the panel, a slider
  // being dragged or typed into). Such input is then not also curtain input.
  bool wants_mouse() const;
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

  ImGuiContext* context_ = nullptr;
  bool sdl_backend_ = false, gl_backend_ = false;
  bool has_frame_ = false;
};

}  // namespace curtain::render
