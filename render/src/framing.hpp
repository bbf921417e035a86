// Where the world box goes in a framebuffer: scaled uniformly to fit, centred, with bars
// on the two sides (or top and bottom) it does not fill. The GL renderer, the CPU
// rasteriser, the markers and the mouse all use this one mapping, so a mouse click lands
// on the particle drawn under it and the headless PNG frames the cloth like the window.
#pragma once

namespace curtain::render {

struct WorldPoint {
  float x = 0.0f, y = 0.0f;
};

struct Letterbox {
  // The world box's rectangle in framebuffer pixels, origin at the top left.
  int left = 0, top = 0, width = 0, height = 0;
  float world_width = 1.0f, world_height = 1.0f;

  // The largest centred rectangle of the world's aspect that fits `framebuffer_*`.
  // Its size is rounded to whole pixels, so the GL viewport matches it exactly.
  static Letterbox fit(float world_w, float world_h, int framebuffer_w, int framebuffer_h);

  bool empty() const { return width <= 0 || height <= 0; }
  // Framebuffer px per world px, per axis (equal up to the rounding of the size).
  float scale_x() const { return static_cast<float>(width) / world_width; }
  float scale_y() const { return static_cast<float>(height) / world_height; }

  // World px → framebuffer px (continuous: pixel (i, j) covers [i, i+1) × [j, j+1)).
  float to_pixel_x(float world_x) const { return static_cast<float>(left) + world_x * scale_x(); }
  float to_pixel_y(float world_y) const { return static_cast<float>(top) + world_y * scale_y(); }
  // The inverse, for the mouse. A position in the bars maps outside [0, world size]:
  // it is passed on as is, since a pointer may leave the box.
  WorldPoint to_world(float pixel_x, float pixel_y) const;
};

}  // namespace curtain::render
