// Draws an InputOverlay with Dear ImGui (inside Overlays::build, between NewFrame and
// Render). Internal to render/.
#pragma once

#include <imgui.h>

#include "curtain/render/input_overlay.hpp"
#include "framing.hpp"

namespace curtain::render {

// `px_per_point`: framebuffer px per ImGui point (the letterbox is in framebuffer px).
void draw_input_overlay(const InputOverlay& overlay, const Letterbox& box, const ImVec2& px_per_point);

}  // namespace curtain::render
