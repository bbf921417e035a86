// A Color in ImGui's packed form, which its draw lists take: the bytes of to_rgb8 and an
// alpha, 0..1.
#pragma once

#include <imgui.h>

#include "color.hpp"

namespace curtain::render {

inline ImU32 to_imgui(Color color, float alpha = 1.0f) {
  const Rgb8 bytes = to_rgb8(color);
  return IM_COL32(bytes.r, bytes.g, bytes.b, to_byte(alpha));
}

}  // namespace curtain::render
