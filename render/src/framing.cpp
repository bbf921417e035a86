#include "framing.hpp"

#include <algorithm>
#include <cmath>

namespace curtain::render {

Letterbox Letterbox::fit(float world_w, float world_h, int framebuffer_w, int framebuffer_h) {
  Letterbox box;
  box.world_width = world_w > 0.0f ? world_w : 1.0f;
  box.world_height = world_h > 0.0f ? world_h : 1.0f;
  if (framebuffer_w <= 0 || framebuffer_h <= 0) return box;  // minimised: nothing to draw

  const float fb_w = static_cast<float>(framebuffer_w);
  const float fb_h = static_cast<float>(framebuffer_h);
  const float scale = std::min(fb_w / box.world_width, fb_h / box.world_height);
  box.width = std::clamp(static_cast<int>(std::lround(box.world_width * scale)), 1, framebuffer_w);
  box.height = std::clamp(static_cast<int>(std::lround(box.world_height * scale)), 1, framebuffer_h);
  box.left = (framebuffer_w - box.width) / 2;
  box.top = (framebuffer_h - box.height) / 2;
  return box;
}

WorldPoint Letterbox::to_world(float pixel_x, float pixel_y) const {
  if (empty()) return {};
  return WorldPoint{(pixel_x - static_cast<float>(left)) / scale_x(), (pixel_y - static_cast<float>(top)) / scale_y()};
}

}  // namespace curtain::render
