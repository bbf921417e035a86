// Draws an InputOverlay with Dear ImGui (inside Overlays::build, between NewFrame and
// Render). Internal to render/.
#pragma once

#include <imgui.h>

#include <array>
#include <functional>

#include "curtain/render/input_overlay.hpp"
#include "framing.hpp"

namespace curtain::render {

// `px_per_point`: framebuffer px per ImGui point (the letterbox is in framebuffer px).
void draw_input_overlay(const InputOverlay& overlay, const Letterbox& box, const ImVec2& px_per_point);
// The same through any map of world px to ImGui points (a non-finite point is not drawn),
// for an output's warp; `with_message` draws the calibration's line of text (once).
using WorldToScreen = std::function<ImVec2(const std::array<float, 2>&)>;
void draw_input_overlay(const InputOverlay& overlay, const WorldToScreen& to_screen, bool with_message);

}  // namespace curtain::render
