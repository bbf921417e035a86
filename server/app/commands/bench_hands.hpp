// The hands `curtain bench --pointers N` moves over the cloth (bench_command.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "curtain/sim/cloth.hpp"
#include "curtain/sim/simulation.hpp"

namespace curtain::app {

// `--pointers N`: N hands, each on its own circle, the circles' centres on a grid spread
// over the cloth at rest. One sample per hand per substep, stamped at the boundary, so
// every substep moves every hand (a 30 px circle once every 64 substeps, about 190 px/s
// at h = 16 ms, a brisk hand: a few do not tear the bench cloth, hundreds on a small one
// do). The positions are a
// table made up front: the timed loop pays for the sim's work, not for cos and sin.
class BenchHands {
 public:
  BenchHands(const sim::Cloth& cloth, int count) : count_(count) {
    const int across = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(std::max(count, 1)))));
    const int down = (count + across - 1) / std::max(across, 1);
    const float left = cloth.rest_x[cloth.slot(0, 0)];
    const float right = cloth.rest_x[cloth.slot(0, cloth.columns() - 1)];
    const float top = cloth.rest_y[cloth.slot(0, 0)];
    const float bottom = cloth.rest_y[cloth.slot(cloth.rows() - 1, 0)];
    constexpr float kPi = 3.14159265f;
    for (int i = 0; i < count; ++i) {
      const float cx = left + (right - left) * (static_cast<float>(i % across) + 0.5f) / static_cast<float>(across);
      const float cy = top + (bottom - top) * (static_cast<float>(i / across) + 0.5f) / static_cast<float>(down);
      centers_.push_back({cx, cy});
      for (int p = 0; p < kPeriod; ++p) {
        // Each hand starts at its own phase, so they are never all in step.
        const float a = 2.0f * kPi * static_cast<float>(p + 5 * i) / static_cast<float>(kPeriod);
        path_.push_back({cx + kRadius * std::cos(a), cy + kRadius * std::sin(a)});
      }
    }
  }
  struct Point {
    float x, y;
  };
  static constexpr int kPeriod = 64;  // substeps a hand takes to go round its circle
  static constexpr float kRadius = 30.0f;

  // Hand i's circle's centre, world px.
  Point center(int i) const { return centers_[static_cast<std::size_t>(i)]; }

  // The samples of the substep that starts at the simulation's current time.
  void push(sim::Simulation& simulation, std::int64_t substep) const {
    for (int i = 0; i < count_; ++i) {
      const Point& p = path_[static_cast<std::size_t>(i * kPeriod + substep % kPeriod)];
      sim::PointerSample s;
      s.source = static_cast<std::uint32_t>(i);
      s.time_ns = simulation.time_ns();
      s.x = p.x;
      s.y = p.y;
      s.action = sim::PointerAction::influence;
      simulation.push(s);
    }
  }

 private:
  int count_;
  std::vector<Point> centers_;
  std::vector<Point> path_;
};

}  // namespace curtain::app
