#include "overlays.hpp"

#include <backends/imgui_impl_opengl3.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include "input_overlay_draw.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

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

constexpr float kOverlayMargin = 8.0f;  // points from the window edge

ImU32 to_imgui(Rgb colour, float alpha = 1.0f) {
  return IM_COL32(colour.r, colour.g, colour.b, static_cast<int>(std::lround(alpha * 255.0f)));
}

WindowEvent set_value(const char* key, std::string value) {
  WindowEvent event;
  event.kind = WindowEvent::Kind::set_value;
  event.key = key;
  event.value = std::move(value);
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
    draw->AddCircle(centre, ring, to_imgui(look.colour), 0, kMarkerRingThicknessPx);
    draw->AddCircleFilled(centre, kMarkerDotRadiusPx, to_imgui(look.colour));
  }
  draw->PopClipRect();
}

void draw_hud(const HudInfo& hud, const sim::ClothView& view) {
  ImGui::SetNextWindowPos(ImVec2(kOverlayMargin, kOverlayMargin));
  ImGui::SetNextWindowBgAlpha(0.65f);
  constexpr ImGuiWindowFlags kFlags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                      ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                      ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoMove;
  if (ImGui::Begin("HUD", nullptr, kFlags)) {
    ImGui::Text("%.1f fps   sim %.2f ms/frame   %.2f substeps/frame", hud.fps, hud.sim_ms_per_frame,
                hud.substeps_per_frame);
    ImGui::Text("sim time %.2f s   dropped %.3f s   %s   gravity %s", hud.sim_time_s, hud.dropped_s,
                hud.asleep ? "asleep" : "awake", hud.gravity ? "on" : "off");
    ImGui::Text("links torn %llu / %llu   live %zu", u64(hud.links_torn), u64(hud.links_total), view.links.size() / 2);
    ImGui::TextUnformatted("active sources:");
    for (const SourceCount& kind : hud.active_sources) {
      ImGui::SameLine();
      ImGui::Text("%s %llu", kind.kind.c_str(), u64(kind.active));
    }
    ImGui::Text("OSC datagrams %llu   malformed %llu", u64(hud.osc_datagrams), u64(hud.osc_malformed));
    if (hud.latency_measured) {
      ImGui::Text("latency ms p50/p99/max: to substep %.1f/%.1f/%.1f   to frame %.1f/%.1f/%.1f",
                  hud.latency_substep_ms[0], hud.latency_substep_ms[1], hud.latency_substep_ms[2],
                  hud.latency_frame_ms[0], hud.latency_frame_ms[1], hud.latency_frame_ms[2]);
    }
    // Full-strength text: the disabled grey was unreadable over the translucent window on
    // the default white background.
    ImGui::TextUnformatted("r restart  g gravity  s save  h HUD  p panel  i raw input  f fullscreen");
  }
  ImGui::End();
}

void draw_panel(const TuningValues& tuning, bool& open, std::vector<WindowEvent>& edits) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - kOverlayMargin, kOverlayMargin), ImGuiCond_Appearing,
                          ImVec2(1.0f, 0.0f));
  constexpr ImGuiWindowFlags kFlags = ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings;
  if (ImGui::Begin("Tuning", &open, kFlags)) {
    // Sliders edit a copy: the app applies the change and shows it back next frame.
    TuningValues edited = tuning;
    for (const FloatSlider& slider : kFloatSliders) {
      ImGui::PushItemWidth(180.0f);
      if (ImGui::SliderFloat(slider.label, &(edited.*slider.field), slider.min, slider.max, slider.format,
                             slider.flags)) {
        edits.push_back(set_value(slider.key, toml_float(edited.*slider.field)));
      }
      ImGui::PopItemWidth();
    }
    ImGui::PushItemWidth(180.0f);
    if (ImGui::SliderInt("iterations", &edited.iterations, 1, 50)) {
      edits.push_back(set_value("sim.iterations", toml_int(edited.iterations)));
    }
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
}

bool Overlays::wants_mouse() const {
  activate();
  return ImGui::GetIO().WantCaptureMouse;
}

bool Overlays::wants_keyboard() const {
  activate();
  return ImGui::GetIO().WantCaptureKeyboard;
}

void Overlays::build(const sim::ClothView& view, const HudInfo& hud, const TuningValues& tuning, const Letterbox& box,
                     const Style& style, OverlayVisibility& visible, std::vector<WindowEvent>& edits,
                     const std::function<void()>& extra) {
  activate();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplSDL2_NewFrame();
  ImGui::NewFrame();
  if (style.markers && !box.empty()) {
    draw_markers(view, box, ImGui::GetIO().DisplayFramebufferScale);
  }
  draw_input_overlay(hud.input, box, ImGui::GetIO().DisplayFramebufferScale);
  if (visible.hud) draw_hud(hud, view);
  if (visible.panel) draw_panel(tuning, visible.panel, edits);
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
