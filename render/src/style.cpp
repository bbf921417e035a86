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

bool parse_color(const std::string& text, Rgb8& out) {
  if (text.size() != 7 || text[0] != '#') return false;
  std::uint8_t channel[3];
  for (int i = 0; i < 3; ++i) {
    const int hi = hex_digit(text[1 + 2 * i]);
    const int lo = hex_digit(text[2 + 2 * i]);
    if (hi < 0 || lo < 0) return false;
    channel[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  out = Rgb8{channel[0], channel[1], channel[2]};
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

Color shade_color(const Style& style, Color base, float shade) {
  const float b = shade < 0.0f ? -shade : shade;
  if (shade < 0.0f) {
    if (style.back_is_color) {
      base = style.back;
    } else {
      base = Color{base.r * kBackDarkening, base.g * kBackDarkening, base.b * kBackDarkening};
    }
  }
  return Color{base.r * b, base.g * b, base.b * b};
}

namespace {

// `text` parsed into `out`; false, and `out` unchanged, when it is not "#rrggbb".
bool parse_into(const std::string& text, Color& out) {
  Rgb8 bytes;
  if (!parse_color(text, bytes)) return false;
  out = to_color(bytes);
  return true;
}

}  // namespace

Style resolve_style(const RenderDef& def) {
  Style style;
  parse_into(def.background, style.background);
  parse_into(def.letterbox_color, style.letterbox);
  parse_into(def.line_color, style.line);
  style.cloth = parse_cloth_style(def.style);
  parse_into(def.cloth_color, style.front);
  style.back_is_color = parse_into(def.back_color, style.back);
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
      return MarkerLook{to_color({40, 110, 230}), influence_radius};
    case sim::PointerAction::tear:
      return MarkerLook{to_color({225, 40, 35}), tear_radius};
    case sim::PointerAction::none:
      break;
  }
  return MarkerLook{to_color({150, 150, 150}), influence_radius};
}

}  // namespace curtain::render
