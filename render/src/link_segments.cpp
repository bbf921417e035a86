#include "link_segments.hpp"

#include <algorithm>
#include <cstddef>

namespace curtain::render {

void build_link_segments(const sim::ClothView& view, bool interpolate, std::vector<float>& out) {
  const std::size_t particles = view.positions.size() / 2;
  const std::size_t link_count = view.links.size() / 2;
  out.resize(4 * link_count);  // reuses the capacity: no allocation once warmed up

  const float* now = view.positions.data();
  const bool blend = interpolate && view.previous.size() == view.positions.size();
  const float* before = blend ? view.previous.data() : nullptr;
  const float alpha = std::clamp(view.alpha, 0.0f, 1.0f);

  std::size_t written = 0;
  for (std::size_t l = 0; l < link_count; ++l) {
    const std::size_t ends[2] = {view.links[2 * l], view.links[2 * l + 1]};
    if (ends[0] >= particles || ends[1] >= particles) continue;
    for (const std::size_t p : ends) {
      const float x = now[2 * p], y = now[2 * p + 1];
      if (before != nullptr) {
        out[written++] = before[2 * p] + (x - before[2 * p]) * alpha;
        out[written++] = before[2 * p + 1] + (y - before[2 * p + 1]) * alpha;
      } else {
        out[written++] = x;
        out[written++] = y;
      }
    }
  }
  out.resize(written);
}

}  // namespace curtain::render
