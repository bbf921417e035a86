#include "overlays.hpp"

#include <backends/imgui_impl_opengl3.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>
#include <imgui_internal.h>  // TempInputIsActive: whether a slider is being typed into

#include <algorithm>
#include <array>
#include <cfloat>
#include <charconv>
#include <cmath>

#include "imgui_color.hpp"
#include "input_overlay_draw.hpp"

namespace curtain::render {
namespace {

// A panel slider for one float of TuningValues and the config key it edits. The ranges
// are what is useful to drag through on site; ctrl+click types any value, which the
// config then validates against the key's real range.
struct FloatSlider {
  const char* label;
  const char* key;
  float TuningValues::*field;
  float min, max;
  const char* format;
  ImGuiSliderFlags flags;
};

constexpr std::array<FloatSlider, 6> kFloatSliders = {{
    {"force scale", "pointer.force_scale", &TuningValues::force_scale, 0.0f, 10.0f, "%.2f",
     ImGuiSliderFlags_Logarithmic},
    {"influence radius (px)", "pointer.influence_radius", &TuningValues::influence_radius, 0.0f, 100.0f, "%.1f", 0},
    {"tear radius (px)", "pointer.tear_radius", &TuningValues::tear_radius, 0.0f, 100.0f, "%.1f", 0},
    {"tear distance (px)", "tear.distance", &TuningValues::tear_distance, 5.0f, 500.0f, "%.1f",
     ImGuiSliderFlags_Logarithmic},
    {"timestep (ms)", "sim.timestep_ms", &TuningValues::timestep_ms, 1.0f, 50.0f, "%.2f", 0},
    {"gravity (px/s^2)", "sim.gravity", &TuningValues::gravity, -1000.0f, 1000.0f, "%.0f", 0},
}};

constexpr float kOverlayMargin = 8.0f;             // points from the window edge
constexpr Color kWarningColor{1.0f, 0.9f, 0.45f};  // the HUD's line for dropped time

WindowEvent set_value(const char* key, std::string value, bool settled) {
  WindowEvent event;
  event.kind = WindowEvent::Kind::set_value;
  event.key = key;
  event.value = std::move(value);
  event.settled = settled;
  return event;
}

unsigned long long u64(std::uint64_t value) { return static_cast<unsigned long long>(value); }

void draw_markers(const sim::ClothView& view, const Letterbox& box, const ImVec2& px_per_point) {
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  // The letterbox is in framebuffer px, ImGui in window points.
  const auto point = [&](float px, float py) { return ImVec2(px / px_per_point.x, py / px_per_point.y); };
  draw->PushClipRect(point(static_cast<float>(box.left), static_cast<float>(box.top)),
                     point(static_cast<float>(box.left + box.width), static_cast<float>(box.top + box.height)));
  for (const sim::PointerMarker& marker : view.pointers) {
    const MarkerLook look = marker_look(marker.action, view.influence_radius, view.tear_radius);
    const ImVec2 centre = point(box.to_pixel_x(marker.x), box.to_pixel_y(marker.y));
    if (!std::isfinite(centre.x) || !std::isfinite(centre.y)) continue;
    const float ring = std::max(look.radius_world * box.scale_x() / px_per_point.x, kMarkerMinRingPx);
    draw->AddCircle(centre, ring, to_imgui(look.color), 0, kMarkerRingThicknessPx);
    draw->AddCircleFilled(centre, kMarkerDotRadiusPx, to_imgui(look.color));
  }
  draw->PopClipRect();
}

// Where the HUD goes: a corner of the window, anchored by its own matching corner.
struct CornerAnchor {
  float x = 0.0f, y = 0.0f;  // fraction of the window, and of the HUD, at the anchor
};
CornerAnchor corner_anchor(HudCorner corner) {
  switch (corner) {
    case HudCorner::top_left:
      return {0.0f, 0.0f};
    case HudCorner::top_right:
      return {1.0f, 0.0f};
    case HudCorner::bottom_right:
      return {1.0f, 1.0f};
    case HudCorner::bottom_left:
      break;
  }
  return {0.0f, 1.0f};
}

// The dialects with an active source, "tuio 2  mouse 1", or "none".
std::string active_text(const std::vector<SourceCount>& kinds) {
  std::string text;
  for (const SourceCount& kind : kinds) {
    if (kind.active == 0) continue;
    text += (text.empty() ? "" : "  ") + kind.kind + " " + std::to_string(kind.active);
  }
  return text.empty() ? "none" : text;
}

// A few short lines in a translucent box in one corner (render.hud_corner; by default
// the bottom left, below the cloth, so it never hides the top rows a hand sweeps).
void draw_hud(const HudInfo& hud, HudCorner corner) {
  const ImGuiIO& io = ImGui::GetIO();
  const CornerAnchor a = corner_anchor(corner);
  ImGui::SetNextWindowPos(ImVec2(kOverlayMargin + a.x * (io.DisplaySize.x - 2.0f * kOverlayMargin),
                                 kOverlayMargin + a.y * (io.DisplaySize.y - 2.0f * kOverlayMargin)),
                          ImGuiCond_Always, ImVec2(a.x, a.y));
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(6.0f, 4.0f));
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(4.0f, 1.0f));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
  constexpr ImGuiWindowFlags kFlags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                      ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                      ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoMove;
  if (ImGui::Begin("HUD", nullptr, kFlags)) {
    ImGui::Text("%.0f fps  %.1f substeps %.2f ms/frame  t %.1f s%s", hud.fps, hud.substeps_per_frame,
                hud.sim_ms_per_frame, hud.sim_time_s, hud.asleep ? "  asleep" : "");
    if (hud.dropped_s > 0.0) {
      // Dropped time breaks a replay's match: say so, and what the machine lacked.
      ImGui::TextColored(ImVec4(kWarningColor.r, kWarningColor.g, kWarningColor.b, 1.0f), "dropped %.2f s%s%s",
                         hud.dropped_s, hud.dropped_why.empty() ? "" : ": ", hud.dropped_why.c_str());
    }
    ImGui::Text("torn %llu/%llu  gravity %s", u64(hud.links_torn), u64(hud.links_total), hud.gravity ? "on" : "off");
    if (hud.quality_level >= 0) {
      ImGui::Text("quality level %d of 0..%d%s", hud.quality_level, hud.quality_levels - 1,
                  hud.quality_level > 0 ? " (stepped down to keep up)" : "");
    }
    ImGui::Text("sources %s  OSC %llu (%llu bad)", active_text(hud.active_sources).c_str(), u64(hud.osc_datagrams),
                u64(hud.osc_malformed));
    if (hud.latency_measured) {
      ImGui::Text("latency p99 ms: substep %.0f  frame %.0f", hud.latency_substep_ms[1], hud.latency_frame_ms[1]);
    }
    if (hud.frame_ms_measured) {
      ImGui::Text("frame ms p50 %.1f  p99 %.1f  max %.0f", hud.frame_ms[0], hud.frame_ms[1], hud.frame_ms[2]);
    }
    // Full-strength text: the disabled grey was unreadable over the translucent box on
    // the default white background.
    ImGui::TextUnformatted("r restart g gravity s save p panel i input f full h HUD");
  }
  ImGui::End();
  ImGui::PopStyleVar(3);
}

}  // namespace

std::string toml_float(float value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0.0f ? "inf" : "-inf";
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  std::string out(text, result.ptr);
  if (out.find_first_of(".e") == std::string::npos) out += ".0";
  return out;
}

std::string toml_int(int value) { return std::to_string(value); }

std::unique_ptr<Overlays> Overlays::create(SDL_Window* window, SDL_GLContext context, std::string& error) {
  IMGUI_CHECKVERSION();
  std::unique_ptr<Overlays> overlays(new Overlays(ImGui::CreateContext()));
  overlays->activate();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // nothing written to the working directory of an installation
  io.LogFilename = nullptr;
  // The panel moves by its title bar only: a drag that misses a slider by a pixel must
  // not carry the panel off.
  io.ConfigWindowsMoveFromTitleBarOnly = true;
  ImGui::StyleColorsDark();
  overlays->sdl_backend_ = ImGui_ImplSDL2_InitForOpenGL(window, context);
  if (!overlays->sdl_backend_) {
    error = "Dear ImGui: the SDL2 backend did not start";
    return nullptr;
  }
  overlays->gl_backend_ = ImGui_ImplOpenGL3_Init("#version 330");
  if (!overlays->gl_backend_) {
    error = "Dear ImGui: the OpenGL 3 backend did not start";
    return nullptr;
  }
  return overlays;
}

Overlays::~Overlays() {
  activate();
  if (gl_backend_) ImGui_ImplOpenGL3_Shutdown();
  if (sdl_backend_) ImGui_ImplSDL2_Shutdown();
  ImGui::DestroyContext(context_);
}

void Overlays::activate() const { ImGui::SetCurrentContext(context_); }

void Overlays::process_event(const SDL_Event& event) {
  activate();
  ImGui_ImplSDL2_ProcessEvent(&event);
  switch (event.type) {
    case SDL_MOUSEMOTION:
      pointer_x_ = static_cast<float>(event.motion.x);
      pointer_y_ = static_cast<float>(event.motion.y);
      pointer_known_ = true;
      break;
    case SDL_MOUSEBUTTONDOWN:
      pointer_x_ = static_cast<float>(event.button.x);
      pointer_y_ = static_cast<float>(event.button.y);
      pointer_known_ = true;
      if (!press_pending_) {
        press_pending_ = true;
        press_x_ = pointer_x_;
        press_y_ = pointer_y_;
      }
      break;
    case SDL_MOUSEBUTTONUP:
      pointer_x_ = static_cast<float>(event.button.x);
      pointer_y_ = static_cast<float>(event.button.y);
      pointer_known_ = true;
      break;
    case SDL_WINDOWEVENT:
      // Gone from the window: nothing is hovered (unless a held button drags on outside).
      if (event.window.event == SDL_WINDOWEVENT_LEAVE && SDL_GetMouseState(nullptr, nullptr) == 0) {
        pointer_known_ = false;
      }
      break;
    default:
      break;
  }
}

bool Overlays::owns_press(int x, int y) const {
  activate();
  const auto px = static_cast<float>(x), py = static_cast<float>(y);
  const bool on_panel = px >= panel_x0_ && px < panel_x1_ && py >= panel_y0_ && py < panel_y1_;
  return on_panel || ImGui::IsAnyItemActive();
}

bool Overlays::wants_keyboard() const {
  activate();
  return ImGui::GetIO().WantCaptureKeyboard;
}

void Overlays::feed_pointer() {
  ImGuiIO& io = ImGui::GetIO();
  if (press_pending_) {
    io.MousePos = ImVec2(press_x_, press_y_);
    press_pending_ = false;
  } else if (pointer_known_) {
    io.MousePos = ImVec2(pointer_x_, pointer_y_);
  } else {
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
  }
}

void Overlays::SliderState::after_widget() {
  // The frame that ends the typing (Enter) still counts as typing: its value goes out
  // from the next frame, once.
  typing = typing || ImGui::TempInputIsActive(ImGui::GetItemID());
  released = ImGui::IsItemDeactivatedAfterEdit();
}

void Overlays::slider_edit(unsigned id, const SliderState& state, const char* key, std::string value,
                           const std::string& shown, std::vector<WindowEvent>& edits) {
  if (state.typing) {
    if (state.changed) typed_[id] = {key, std::move(value)};
    return;
  }
  if (const auto it = typed_.find(id); it != typed_.end()) {
    // The typing just ended: its last value, once.
    if (it->second.second != shown) edits.push_back(set_value(it->second.first.c_str(), it->second.second, true));
    typed_.erase(it);
    return;
  }
  if (state.changed) edits.push_back(set_value(key, value, false));
  if (state.released) edits.push_back(set_value(key, std::move(value), true));
}

void Overlays::draw_panel(const TuningValues& tuning, bool& open, std::vector<WindowEvent>& edits) {
  const ImGuiIO& io = ImGui::GetIO();
  // Placed top right when first shown; from then on where the technician dragged it.
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - kOverlayMargin, kOverlayMargin), ImGuiCond_Once,
                          ImVec2(1.0f, 0.0f));
  constexpr ImGuiWindowFlags kFlags = ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings;
  const bool expanded = ImGui::Begin("Tuning", &open, kFlags);
  const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  panel_x0_ = at.x, panel_y0_ = at.y, panel_x1_ = at.x + size.x, panel_y1_ = at.y + size.y;
  if (expanded) {
    // Sliders edit a copy: the app applies the change and shows it back next frame.
    TuningValues edited = tuning;
    ImGui::PushItemWidth(180.0f);
    for (const FloatSlider& slider : kFloatSliders) {
      const ImGuiID id = ImGui::GetID(slider.label);
      SliderState state{ImGui::TempInputIsActive(id)};
      state.changed = ImGui::SliderFloat(slider.label, &(edited.*slider.field), slider.min, slider.max, slider.format,
                                         slider.flags);
      state.after_widget();
      slider_edit(id, state, slider.key, toml_float(edited.*slider.field), toml_float(tuning.*slider.field), edits);
    }
    const ImGuiID id = ImGui::GetID("iterations");
    SliderState state{ImGui::TempInputIsActive(id)};
    state.changed = ImGui::SliderInt("iterations", &edited.iterations, 1, 50);
    state.after_widget();
    slider_edit(id, state, "sim.iterations", toml_int(edited.iterations), toml_int(tuning.iterations), edits);
    ImGui::PopItemWidth();
    if (ImGui::Button("save to config (s)")) {
      WindowEvent save;
      save.kind = WindowEvent::Kind::save_config;
      edits.push_back(save);
    }
    ImGui::SameLine();
    if (ImGui::Button("restart (r)")) {
      WindowEvent restart;
      restart.kind = WindowEvent::Kind::restart;
      edits.push_back(restart);
    }
  }
  ImGui::End();
}

void Overlays::build(const sim::ClothView& view, const HudInfo& hud, const TuningValues& tuning, const Letterbox& box,
                     const Style& style, OverlayVisibility& visible, std::vector<WindowEvent>& edits,
                     const std::function<void()>& extra) {
  activate();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplSDL2_NewFrame();
  feed_pointer();
  ImGui::NewFrame();
  if (style.markers && !box.empty()) {
    draw_markers(view, box, ImGui::GetIO().DisplayFramebufferScale);
  }
  draw_input_overlay(hud.input, box, ImGui::GetIO().DisplayFramebufferScale);
  if (visible.hud) draw_hud(hud, style.hud_corner);
  panel_x0_ = panel_y0_ = panel_x1_ = panel_y1_ = 0.0f;
  if (visible.panel) {
    draw_panel(tuning, visible.panel, edits);
  } else {
    typed_.clear();  // a value being typed into a panel that was closed is dropped
  }
  if (extra) extra();
  ImGui::Render();
  has_frame_ = true;
}

void Overlays::render() const {
  if (!has_frame_) return;
  activate();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace curtain::render
