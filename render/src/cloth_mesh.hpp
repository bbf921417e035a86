// The "shaded" and "textured" styles' geometry: every grid cell as two triangles, built
// once per frame from the ClothView. Both the GL renderer (as its VBO) and the CPU
// rasteriser draw exactly this, as both draw link_segments.hpp's lines in "lines".
#pragma once

#include <cstdint>
#include <vector>

#include "curtain/sim/cloth_view.hpp"

namespace curtain::render {

// Floats per vertex: x, y (world px), u, v (0..1 over the cloth's rest rectangle, v down,
// so the image's top row is on the cloth's top row), shade (see below).
inline constexpr int kMeshFloatsPerVertex = 5;

// Shade of a triangle: its brightness b in (0, 1], negated where the cloth shows its
// back (the triangle's winding flipped). b = 1 - fold_shading × (1 - a / a_rest) for a
// triangle of area a smaller than its rest area a_rest, else 1; a turned-over triangle
// is shaded by |a| the same way. Never 0, so the sign always says the side.
float triangle_shade(float cross, float rest_cross, float fold_shading);

// Cell (r, c) has corners p00 = (r, c), p10 = (r, c+1), p01 = (r+1, c), p11 = (r+1, c+1):
// triangle A = (p00, p10, p01) with the links p00–p10 and p00–p01, triangle B = (p11,
// p01, p10) with the links p01–p11 and p10–p11. A triangle is drawn only while both of
// its links are alive (the diagonal is no link), so a tear opens a hole; both wind the
// same way at rest.
class ClothMesh {
 public:
  // Replaces vertices() with three vertices per drawn triangle of `view` (interpolated
  // like the lines when `interpolate`). Triangles with a non-finite corner are left out.
  // Reuses its buffers: no allocation once warmed up.
  void build(const sim::ClothView& view, bool interpolate, float fold_shading);

  const std::vector<float>& vertices() const { return vertices_; }
  std::size_t triangles() const { return vertices_.size() / (3 * kMeshFloatsPerVertex); }

 private:
  std::vector<float> vertices_;
  std::vector<float> points_;             // drawn positions, x, y per particle
  std::vector<std::uint8_t> horizontal_;  // alive flag of link (r, c)–(r, c+1) at r·(C-1) + c
  std::vector<std::uint8_t> vertical_;    // alive flag of link (r, c)–(r+1, c) at r·C + c
};

}  // namespace curtain::render
