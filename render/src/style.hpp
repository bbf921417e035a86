// What the picture looks like, resolved once from RenderDef: parsed colors and the
// pointer markers' colors and sizes. Shared by the GL overlays and the CPU rasteriser
// so both draw the same markers.
#pragma once

#include <cstdint>
#include <string>

#include "color.hpp"
#include "curtain/render/render_def.hpp"
#include "curtain/sim/pointer.hpp"

namespace curtain::render {

// RenderDef::style, parsed.
enum class ClothStyle : std::uint8_t { lines, shaded, textured };
// "lines", "shaded" or "textured"; anything else is lines (the config refuses it first).
ClothStyle parse_cloth_style(const std::string& text);

// RenderDef::hud_corner, parsed.
enum class HudCorner : std::uint8_t { bottom_left, bottom_right, top_left, top_right };
// "bottom_left", "bottom_right", "top_left" or "top_right"; anything else is bottom_left
// (the config refuses it first).
HudCorner parse_hud_corner(const std::string& text);

// The back of the cloth, when render.back_color is "": the front times this.
inline constexpr float kBackDarkening = 0.45f;

struct Style {
  Color background = to_color({255, 255, 255});
  Color letterbox = to_color({48, 48, 48});  // the window outside the world box
  Color line = to_color({0, 0, 0});
  float line_width = 1.0f;  // px
  bool interpolate = false;
  bool markers = true;
  ClothStyle cloth = ClothStyle::lines;
  Color front = to_color({217, 210, 197});  // "shaded": the front's color
  bool back_is_color = false;               // false: the front darkened by kBackDarkening
  Color back = to_color({0, 0, 0});
  float fold_shading = 0.6f;  // 0..1
  HudCorner hud_corner = HudCorner::bottom_left;
};

// The color of a shaded or textured triangle's pixel: `base` (the front color or the
// texture's sample, 0..1 per channel) times |shade|, or the back's color where shade < 0
// (cloth_mesh.hpp). The CPU rasteriser calls this; the GL fragment shader does the same
// sums, so the two differ by rounding only.
Color shade_color(const Style& style, Color base, float shade);

// The config validates the colors; a color that still fails to parse keeps the
// default (black on white) rather than failing the window.
Style resolve_style(const RenderDef& def);

// Pointer markers: a ring of the radius the pointer acts with (influence radius for
// pushing and gated-off pointers, tear radius for tearing ones) and a dot at its centre.
struct MarkerLook {
  Color color;
  float radius_world = 0.0f;
};
MarkerLook marker_look(sim::PointerAction action, float influence_radius, float tear_radius);
// A ring never shrinks below this on screen, so a zero radius still shows where the hand is.
inline constexpr float kMarkerMinRingPx = 4.0f;
inline constexpr float kMarkerDotRadiusPx = 2.0f;
inline constexpr float kMarkerRingThicknessPx = 1.5f;

}  // namespace curtain::render
