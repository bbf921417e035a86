#include "curtain/sim/metrics.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace curtain::sim {

namespace {

// A small multiply-rotate hash over 32-bit words (murmur-style mixing, final avalanche).
class WordHash {
 public:
  void add(std::uint32_t word) {
    std::uint64_t k = word * 0x87c37b91114253d5ULL;
    k = std::rotl(k, 31) * 0x4cf5ad432745937fULL;
    h_ = std::rotl(h_ ^ k, 27) * 5 + 0x52dce729;
  }
  void add(float v) { add(std::bit_cast<std::uint32_t>(v)); }
  std::uint64_t finish() const {
    std::uint64_t h = h_;
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ULL;
    h ^= h >> 33;
    return h;
  }

 private:
  std::uint64_t h_ = 0x6375727461696e31ULL;  // "curtain1"
};

}  // namespace

std::uint64_t state_hash(const Cloth& c) {
  WordHash h;
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      const std::size_t i = c.slot(r, col);
      h.add(c.x[i]);
      h.add(c.y[i]);
      h.add(c.prev_x[i]);
      h.add(c.prev_y[i]);
    }
  }
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col + 1 < c.columns(); ++col) {
      h.add(std::uint32_t{c.horizontal_alive[c.horizontal_link_slot(r, col)] != 0.0f});
    }
  }
  for (int r = 0; r + 1 < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      h.add(std::uint32_t{c.vertical_alive[c.vertical_link_slot(r, col)] != 0.0f});
    }
  }
  return h.finish();
}

ClothMetrics measure(const Cloth& c) {
  ClothMetrics m;
  m.particles = c.particle_count();
  m.pinned = c.pinned_count();
  m.links_total = c.link_count();
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  double displacement = 0.0;
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      const std::size_t i = c.slot(r, col);
      const double x = c.x[i], y = c.y[i];
      if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i]) || !std::isfinite(c.prev_x[i]) ||
          !std::isfinite(c.prev_y[i])) {
        m.finite = false;
        continue;
      }
      min_x = std::min(min_x, x);
      min_y = std::min(min_y, y);
      max_x = std::max(max_x, x);
      max_y = std::max(max_y, y);
      displacement += std::hypot(x - c.rest_x[i], y - c.rest_y[i]);
    }
  }
  m.bbox = {min_x, min_y, max_x, max_y};
  if (m.particles > 0) m.mean_displacement = displacement / static_cast<double>(m.particles);

  const double rest = c.spacing();
  double sum2 = 0.0;
  std::size_t measured = 0;
  auto link = [&](std::size_t a, std::size_t b) {
    const double d = std::hypot(static_cast<double>(c.x[a]) - c.x[b], static_cast<double>(c.y[a]) - c.y[b]);
    const double strain = std::fabs(d - rest) / rest;
    if (!std::isfinite(strain)) return;
    m.max_strain = std::max(m.max_strain, strain);
    sum2 += strain * strain;
    ++measured;
  };
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col + 1 < c.columns(); ++col) {
      if (c.horizontal_alive[c.horizontal_link_slot(r, col)] != 0.0f) link(c.slot(r, col), c.slot(r, col + 1));
    }
  }
  for (int r = 0; r + 1 < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      if (c.vertical_alive[c.vertical_link_slot(r, col)] != 0.0f) link(c.slot(r, col), c.slot(r + 1, col));
    }
  }
  if (measured > 0) m.rms_strain = std::sqrt(sum2 / static_cast<double>(measured));
  m.links_alive = c.links_alive();
  return m;
}

}  // namespace curtain::sim
