// What the picture looks like, resolved once from RenderDef: parsed colours and the
// pointer markers' colours and sizes. Shared by the GL overlays and the CPU rasteriser
// so both draw the same markers.
#pragma once

#include <cstdint>
#include <string>

#include "render/defs.hpp"
#include "server/sim/pointer.hpp"

namespace curtain::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// Parses "#rrggbb" (case-insensitive). Returns false and leaves `out` unchanged otherwise.
bool parse_colour(const std::string& text, Rgb& out);

struct Style {
  Rgb background{255, 255, 255};
  Rgb line{0, 0, 0};
  float line_width = 1.0f;  // px
  bool interpolate = false;
  bool markers = true;
};

// The config validates the colours; a colour that still fails to parse keeps the
// default (black on white) rather than failing the window.
Style resolve_style(const RenderDef& def);

// Pointer markers: a ring of the radius the pointer acts with (influence radius for
// pushing and gated-off pointers, tear radius for tearing ones) and a dot at its centre.
struct MarkerLook {
  Rgb colour;
  float radius_world = 0.0f;
};
MarkerLook marker_look(sim::PointerAction action, float influence_radius, float tear_radius);
// A ring never shrinks below this on screen, so a zero radius still shows where the hand is.
inline constexpr float kMarkerMinRingPx = 4.0f;
inline constexpr float kMarkerDotRadiusPx = 2.0f;
inline constexpr float kMarkerRingThicknessPx = 1.5f;

}  // namespace curtain::render
