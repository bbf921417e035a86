#include "input_overlay_draw.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "imgui_color.hpp"

namespace curtain::render {
namespace {

constexpr Color kRawColor = to_color({255, 170, 0});     // amber: what the bridge sent
constexpr Color kWorldColor = to_color({0, 200, 255});   // cyan: where the mapping puts it
constexpr Color kRejectColor = to_color({255, 60, 60});  // red: it did nothing
constexpr Color kTargetColor = to_color({220, 0, 140});  // magenta: the target to hold (on any background)
constexpr Color kDoneColor = to_color({40, 180, 40});    // green: taken, and the hold's ring
constexpr Color kOtherTargetColor = to_color({150, 150, 150});
constexpr Color kTextColor = to_color({255, 255, 255});
constexpr Color kTextBack = to_color({0, 0, 0});
constexpr float kTextBackAlpha = 170.0f / 255.0f;

using Mapper = WorldToScreen;

bool finite(const ImVec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

constexpr float kEdge = 3.0f;  // points between a label and the window's edge

// Where a label of `size` goes: at `at` (to the right of what it names) when it fits in
// the window, else on the other side of `anchor_x` (its left), and never past an edge:
// a label at the right edge (a long TUIO source name, the top right target) stays
// readable.
ImVec2 keep_inside(ImVec2 at, ImVec2 size, float anchor_x) {
  const ImVec2 window = ImGui::GetIO().DisplaySize;
  if (at.x + size.x + kEdge > window.x) at.x = anchor_x - (at.x - anchor_x) - size.x;
  at.x = std::max(kEdge, std::min(at.x, window.x - size.x - kEdge));
  at.y = std::max(kEdge, std::min(at.y, window.y - size.y - kEdge));
  return at;
}

// The text on a dark box, moved inside the window (keep_inside) around `anchor_x`.
void text_with_back(ImDrawList* draw, ImVec2 at, Color color, const std::string& text, float anchor_x) {
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  at = keep_inside(at, size, anchor_x);
  draw->AddRectFilled(ImVec2(at.x - 2, at.y - 1), ImVec2(at.x + size.x + 2, at.y + size.y + 1),
                      to_imgui(kTextBack, kTextBackAlpha));
  draw->AddText(at, to_imgui(color), text.c_str());
}

void draw_markers(ImDrawList* draw, const InputOverlay& overlay, const Mapper& to_screen) {
  for (const InputMarker& m : overlay.markers) {
    const ImVec2 raw = to_screen(m.raw);
    const bool rejected = !m.reason.empty();
    if (finite(raw))
      draw->AddRect(ImVec2(raw.x - 5, raw.y - 5), ImVec2(raw.x + 5, raw.y + 5), to_imgui(kRawColor), 0, 0, 2);
    ImVec2 label_at = raw;
    if (m.has_world) {
      const ImVec2 world = to_screen(m.world);
      if (finite(world)) {
        if (finite(raw)) draw->AddLine(raw, world, to_imgui(kRawColor), 1);
        draw->AddCircleFilled(world, 6, to_imgui(rejected ? kRejectColor : kWorldColor));
        label_at = world;
      }
    }
    if (!finite(label_at)) continue;
    std::string text = m.label;
    if (!m.gate.empty()) text += "\n" + m.gate;
    if (rejected) text += "\nignored: " + m.reason;
    text_with_back(draw, ImVec2(label_at.x + 10, label_at.y + 6), rejected ? kRejectColor : kTextColor, text,
                   label_at.x);
  }
}

void draw_calibration(ImDrawList* draw, const CalibrationScreen& c, const Mapper& to_screen, bool with_message) {
  for (std::size_t i = 0; i < c.targets.size(); ++i) {
    const ImVec2 p = to_screen(c.targets[i]);
    if (!finite(p)) continue;
    const bool done = i < c.taken, current = i == c.taken;
    const ImU32 color = to_imgui(done ? kDoneColor : current ? kTargetColor : kOtherTargetColor);
    const float arm = current ? 24.0f : 12.0f;
    draw->AddLine(ImVec2(p.x - arm, p.y), ImVec2(p.x + arm, p.y), color, 2);
    draw->AddLine(ImVec2(p.x, p.y - arm), ImVec2(p.x, p.y + arm), color, 2);
    draw->AddCircle(p, arm * 0.6f, color, 0, 2);
    if (current) {
      // The progress ring: a hold fills it clockwise from the top.
      constexpr float kPi = std::numbers::pi_v<float>;
      const float start = -0.5f * kPi, end = start + 2.0f * kPi * c.progress;
      draw->PathClear();
      if (c.progress > 0.0f) {
        draw->PathArcTo(p, arm + 10.0f, start, end, 48);
        draw->PathStroke(to_imgui(kDoneColor), 0, 6);
      }
      char number[32];
      std::snprintf(number, sizeof number, "%zu of %zu", i + 1, c.targets.size());
      text_with_back(draw, ImVec2(p.x + arm + 16, p.y - 8), kTextColor, number, p.x);
    }
  }
  for (const auto& hand : c.hands) {
    const ImVec2 p = to_screen(hand);
    if (finite(p)) draw->AddCircleFilled(p, 8, to_imgui(kRawColor));
  }
  if (with_message && !c.message.empty()) {
    const ImVec2 size = ImGui::CalcTextSize(c.message.c_str());
    const ImGuiIO& io = ImGui::GetIO();
    const float x = 0.5f * (io.DisplaySize.x - size.x);
    text_with_back(draw, ImVec2(x, 0.5f * io.DisplaySize.y - size.y), kTextColor, c.message, x);
  }
}

}  // namespace

void draw_input_overlay(const InputOverlay& overlay, const Letterbox& box, const ImVec2& px_per_point) {
  if (box.empty() || (!overlay.visible && !overlay.calibration.active)) return;
  const Mapper to_screen = [&box, px_per_point](const std::array<float, 2>& world) {
    return ImVec2(box.to_pixel_x(world[0]) / px_per_point.x, box.to_pixel_y(world[1]) / px_per_point.y);
  };
  draw_input_overlay(overlay, to_screen, true);
}

void draw_input_overlay(const InputOverlay& overlay, const WorldToScreen& to_screen, bool with_message) {
  if (!overlay.visible && !overlay.calibration.active) return;
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  if (overlay.visible) draw_markers(draw, overlay, to_screen);
  if (with_message && overlay.visible && overlay.markers.empty()) {
    // On, with nothing heard, must not look like off: say so at the top, above the cloth.
    const std::string text = overlay.no_sources.empty() ? "raw input: no sources heard" : overlay.no_sources;
    const float x = 0.5f * (ImGui::GetIO().DisplaySize.x - ImGui::CalcTextSize(text.c_str()).x);
    text_with_back(draw, ImVec2(x, kEdge + 1), kTextColor, text, x);
  }
  if (overlay.calibration.active) draw_calibration(draw, overlay.calibration, to_screen, with_message);
}

}  // namespace curtain::render
