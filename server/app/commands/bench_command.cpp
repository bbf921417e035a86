#include "bench_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "curtain/app/thread_pool.hpp"
#include "curtain/sim/simd.hpp"
#include "curtain/sim/simulation.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

namespace {

// The peers' scene: a fresh flat cloth, top row pinned, rest length 5, h = 16 ms, in a
// box scaled from the original 640×480 window to the grid as the peers scale it.
sim::SimDef bench_scene(const BenchOptions& o) {
  sim::SimDef def;
  def.cloth.columns = o.width;
  def.cloth.rows = o.height;
  def.cloth.spacing = 5.0f;
  def.cloth.pin = sim::PinMode::top;
  def.cloth.top = 25.0f;
  def.world.width = 1.6f * static_cast<float>(o.width - 1) * 5.0f + 2.0f;
  def.world.height = (480.0f / 280.0f) * static_cast<float>(o.height - 1) * 5.0f + 25.0f;
  def.step.timestep_ns = 16'000'000;
  def.step.iterations = o.iterations;
  // The peers' "gravity 980" enters their update as 0.5·a·dt², so the cloth accelerates
  // at 490 px/s²; this sim's gravity is the acceleration itself.
  def.step.gravity = 490.0f;
  def.step.sleep = false;
  def.tear.enabled = true;
  def.tear.distance = 50.0f;
  def.step.simd = o.simd;
  def.step.link_solve = o.link_solve;
  return def;
}

// `--pointers N`: N hands, each on its own circle, the circles' centres on a grid spread
// over the cloth at rest. One sample per hand per substep, stamped at the boundary, so
// every substep moves every hand (a 30 px circle once every 64 substeps, about 190 px/s
// at h = 16 ms, a brisk hand that does not tear the bench cloth). The positions are a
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
      for (int p = 0; p < kPeriod; ++p) {
        // Each hand starts at its own phase, so they are never all in step.
        const float a = 2.0f * kPi * static_cast<float>(p + 5 * i) / static_cast<float>(kPeriod);
        path_.push_back({cx + kRadius * std::cos(a), cy + kRadius * std::sin(a)});
      }
    }
  }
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
  static constexpr int kPeriod = 64;
  static constexpr float kRadius = 30.0f;
  struct Point {
    float x, y;
  };
  int count_;
  std::vector<Point> path_;
};

}  // namespace

int list_simd_targets() {
  for (const sim::SimdTarget t : sim::available_simd_targets()) std::printf("%s\n", sim::simd_target_name(t).data());
  return 0;
}

int run_bench(const BenchOptions& o) {
  if (!sim::simd_target_available(o.simd)) {
    std::fprintf(stderr, "curtain bench: --simd %s is not available here; this machine runs:",
                 sim::simd_target_name(o.simd).data());
    for (const sim::SimdTarget t : sim::available_simd_targets())
      std::fprintf(stderr, " %s", sim::simd_target_name(t).data());
    std::fprintf(stderr, "\n");
    return 2;
  }
  const sim::SimDef def = bench_scene(o);
  sim::Simulation simulation(def, static_cast<std::size_t>(std::max(o.pointers, 1)));
  const BenchHands hands(simulation.cloth(), o.pointers);
  std::unique_ptr<sim::Executor> executor;
  if (o.threads > 1) {
    executor = std::make_unique<ThreadPool>(o.threads);
  } else {
    executor = std::make_unique<sim::InlineExecutor>();
  }
  const long long links = static_cast<long long>(simulation.cloth().link_count());
  const int steps = o.steps > 0 ? o.steps : static_cast<int>(std::max(10LL, 1300000LL / links));

  std::int64_t substep = 0;
  auto one_substep = [&] {
    hands.push(simulation, substep++);
    simulation.substep(*executor);
  };
  for (int i = 0; i < 10; ++i) one_substep();
  std::vector<double> blocks;
  for (int b = 0; b < 5; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) one_substep();
    const auto t1 = std::chrono::steady_clock::now();
    blocks.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / steps);
  }
  std::sort(blocks.begin(), blocks.end());
  const double ns_per_step = blocks[2];
  std::printf("curtain,%d,%d,%d,%d,%.1f,%.3f\n", o.width, o.height, o.iterations, steps, ns_per_step,
              ns_per_step / (static_cast<double>(links) * o.iterations));
  std::fprintf(
      stderr,
      "# curtain %dx%d K=%d threads=%d pointers=%d simd=%s link_solve=%s: links %lld -> %zu live (tears %llu), "
      "steps run %lld, blocks ns/step min %.0f max %.0f\n",
      o.width, o.height, o.iterations, o.threads, o.pointers, sim::simd_target_name(simulation.simd_target()).data(),
      o.link_solve == sim::LinkSolve::approximate ? "approximate" : "exact", links, simulation.cloth().links_alive(),
      static_cast<unsigned long long>(simulation.counters().tears_total),
      static_cast<long long>(simulation.counters().substeps), blocks.front(), blocks.back());
  return 0;
}

}  // namespace curtain::app
