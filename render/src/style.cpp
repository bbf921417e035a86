#include "style.hpp"

namespace curtain::render {
namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool parse_colour(const std::string& text, Rgb& out) {
  if (text.size() != 7 || text[0] != '#') return false;
  std::uint8_t channel[3];
  for (int i = 0; i < 3; ++i) {
    const int hi = hex_digit(text[1 + 2 * i]);
    const int lo = hex_digit(text[2 + 2 * i]);
    if (hi < 0 || lo < 0) return false;
    channel[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  out = Rgb{channel[0], channel[1], channel[2]};
  return true;
}

ClothStyle parse_cloth_style(const std::string& text) {
  if (text == "shaded") return ClothStyle::shaded;
  if (text == "textured") return ClothStyle::textured;
  return ClothStyle::lines;
}

HudCorner parse_hud_corner(const std::string& text) {
  if (text == "bottom_right") return HudCorner::bottom_right;
  if (text == "top_left") return HudCorner::top_left;
  if (text == "top_right") return HudCorner::top_right;
  return HudCorner::bottom_left;
}

Colour3 shade_colour(const Style& style, Colour3 base, float shade) {
  const float b = shade < 0.0f ? -shade : shade;
  if (shade < 0.0f) {
    if (style.back_is_colour) {
      base = Colour3{static_cast<float>(style.back.r) / 255.0f, static_cast<float>(style.back.g) / 255.0f,
                     static_cast<float>(style.back.b) / 255.0f};
    } else {
      base = Colour3{base.r * kBackDarkening, base.g * kBackDarkening, base.b * kBackDarkening};
    }
  }
  return Colour3{base.r * b, base.g * b, base.b * b};
}

Style resolve_style(const RenderDef& def) {
  Style style;
  parse_colour(def.background, style.background);
  parse_colour(def.letterbox_color, style.letterbox);
  parse_colour(def.line_color, style.line);
  style.cloth = parse_cloth_style(def.style);
  parse_colour(def.cloth_color, style.front);
  style.back_is_colour = parse_colour(def.back_color, style.back);
  style.fold_shading = def.fold_shading >= 0.0f && def.fold_shading <= 1.0f ? def.fold_shading : 0.6f;
  style.line_width = def.line_width > 0.0f ? def.line_width : 1.0f;
  style.interpolate = def.interpolate;
  style.markers = def.markers;
  style.hud_corner = parse_hud_corner(def.hud_corner);
  return style;
}

MarkerLook marker_look(sim::PointerAction action, float influence_radius, float tear_radius) {
  switch (action) {
    case sim::PointerAction::influence:
      return MarkerLook{Rgb{40, 110, 230}, influence_radius};
    case sim::PointerAction::tear:
      return MarkerLook{Rgb{225, 40, 35}, tear_radius};
    case sim::PointerAction::none:
      break;
  }
  return MarkerLook{Rgb{150, 150, 150}, influence_radius};
}

}  // namespace curtain::render
