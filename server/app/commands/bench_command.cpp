#include "bench_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "bench_hands.hpp"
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
