#include "cloth_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace curtain::render {

float triangle_shade(float cross, float rest_cross, float fold_shading) {
  // Below this a triangle is as dark as it gets; keeps the sign meaningful.
  constexpr float kDarkest = 1.0f / 1024.0f;
  const bool back = cross < 0.0f;
  float ratio = 1.0f;
  if (rest_cross > 0.0f && std::isfinite(rest_cross)) ratio = std::fabs(cross) / rest_cross;
  const float compression = std::clamp(1.0f - ratio, 0.0f, 1.0f);
  const float b = std::max(kDarkest, 1.0f - std::clamp(fold_shading, 0.0f, 1.0f) * compression);
  return back ? -b : b;
}

void ClothMesh::build(const sim::ClothView& view, bool interpolate, float fold_shading) {
  vertices_.clear();
  const int C = view.columns, R = view.rows;
  const std::size_t particles = view.positions.size() / 2;
  if (C < 2 || R < 2 || static_cast<std::size_t>(C) * static_cast<std::size_t>(R) != particles) return;
  const auto Cz = static_cast<std::size_t>(C), Rz = static_cast<std::size_t>(R);

  // Which links are alive, from the view's list of live links.
  horizontal_.assign((Cz - 1) * Rz, 0);
  vertical_.assign(Cz * (Rz - 1), 0);
  for (std::size_t l = 0; l + 1 < view.links.size(); l += 2) {
    const std::size_t a = std::min(view.links[l], view.links[l + 1]);
    const std::size_t b = std::max(view.links[l], view.links[l + 1]);
    if (b >= particles) continue;
    const std::size_t r = a / Cz, c = a % Cz;
    if (b == a + 1 && c + 1 < Cz)
      horizontal_[r * (Cz - 1) + c] = 1;
    else if (b == a + Cz)
      vertical_[a] = 1;
  }

  // Drawn positions, interpolated as build_link_segments does.
  const bool blend = interpolate && view.previous.size() == view.positions.size();
  const float alpha = std::clamp(view.alpha, 0.0f, 1.0f);
  const float* p = view.positions.data();
  if (blend) {
    points_.resize(view.positions.size());
    for (std::size_t i = 0; i < points_.size(); ++i) {
      points_[i] = view.previous[i] + (view.positions[i] - view.previous[i]) * alpha;
    }
    p = points_.data();
  }

  const float rest_cross = view.rest_dx * view.rest_dy;  // twice a rest triangle's area
  const float du = 1.0f / static_cast<float>(C - 1), dv = 1.0f / static_cast<float>(R - 1);
  vertices_.reserve(2 * (Cz - 1) * (Rz - 1) * 3 * kMeshFloatsPerVertex);

  auto emit = [&](std::size_t i0, std::size_t i1, std::size_t i2) {
    const float x0 = p[2 * i0], y0 = p[2 * i0 + 1];
    const float x1 = p[2 * i1], y1 = p[2 * i1 + 1];
    const float x2 = p[2 * i2], y2 = p[2 * i2 + 1];
    const float cross = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
    if (!std::isfinite(cross)) return;  // a non-finite corner (or an overflow)
    const float shade = triangle_shade(cross, rest_cross, fold_shading);
    for (const std::size_t i : {i0, i1, i2}) {
      vertices_.push_back(p[2 * i]);
      vertices_.push_back(p[2 * i + 1]);
      vertices_.push_back(static_cast<float>(i % Cz) * du);
      vertices_.push_back(static_cast<float>(i / Cz) * dv);
      vertices_.push_back(shade);
    }
  };

  for (std::size_t r = 0; r + 1 < Rz; ++r) {
    for (std::size_t c = 0; c + 1 < Cz; ++c) {
      const std::size_t p00 = r * Cz + c, p10 = p00 + 1, p01 = p00 + Cz, p11 = p01 + 1;
      if (horizontal_[r * (Cz - 1) + c] != 0 && vertical_[p00] != 0) emit(p00, p10, p01);
      if (horizontal_[(r + 1) * (Cz - 1) + c] != 0 && vertical_[p10] != 0) emit(p11, p01, p10);
    }
  }
}

}  // namespace curtain::render
