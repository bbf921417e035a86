// The renderer's one color type, and the bytes a color is stored as. Shading, the style,
// the markers and GL's uniforms all take a Color (0..1 per channel); Rgb8 is only where a
// color is stored as bytes (a "#rrggbb" config value, an image's pixel), and to_color and
// to_rgb8 are the one way between the two.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace curtain::render {

struct Color {
  float r = 0.0f, g = 0.0f, b = 0.0f;  // 0..1
  friend bool operator==(const Color&, const Color&) = default;
};

// A color as bytes store it: 0..255 per channel.
struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

constexpr Color to_color(Rgb8 c) {
  return Color{static_cast<float>(c.r) / 255.0f, static_cast<float>(c.g) / 255.0f, static_cast<float>(c.b) / 255.0f};
}

// One channel to the nearest byte, clamped to 0..1 first.
inline std::uint8_t to_byte(float channel) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(channel, 0.0f, 1.0f) * 255.0f));
}

// The nearest bytes; to_rgb8(to_color(c)) == c for every c.
inline Rgb8 to_rgb8(Color c) { return Rgb8{to_byte(c.r), to_byte(c.g), to_byte(c.b)}; }

// Parses "#rrggbb" (case-insensitive). Returns false and leaves `out` unchanged otherwise.
bool parse_color(const std::string& text, Rgb8& out);

}  // namespace curtain::render
