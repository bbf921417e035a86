// Google Benchmark microbenchmarks of each sim stage, on the bench scene (a flat cloth,
// top row pinned, h = 16 ms) after 10 warm-up steps, once per vector target this CPU runs
// (named Stage<name>/<target>/<columns>/<rows>). Counters report ns per particle or per
// link so grids compare. Run: build/bin/curtain_bench --benchmark_filter='Stage.*/avx2/'
// (bench/simd_targets.sh runs every target and prints a table per target).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "curtain/sim/simd.hpp"
#include "curtain/sim/simulation.hpp"
#include "curtain/sim/step.hpp"

namespace {

using namespace curtain::sim;

SimDef scene(int w, int h, int k, SimdTarget simd) {
  SimDef d;
  d.step.simd = simd;
  d.cloth.columns = w;
  d.cloth.rows = h;
  d.world.width = 1.6f * static_cast<float>(w - 1) * 5.0f + 2.0f;
  d.world.height = (480.0f / 280.0f) * static_cast<float>(h - 1) * 5.0f + 25.0f;
  d.step.timestep_ns = 16'000'000;
  d.step.iterations = k;
  d.step.gravity = 490.0f;
  d.step.sleep = false;
  return d;
}

struct Fixture {
  Fixture(const benchmark::State& state, int k, SimdTarget simd)
      : Fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), k, simd) {}
  Fixture(int w, int h, int k, SimdTarget simd)
      : def(scene(w, h, k, simd)), sim(def, 2), constants(StepConstants::from(def)) {
    for (int i = 0; i < 10; ++i) sim.substep(exec);
    cloth = sim.cloth();
  }
  SimDef def;
  InlineExecutor exec;
  Simulation sim;
  Cloth cloth = Cloth(ClothDef{}, WorldDef{}, 0.0f);
  StepConstants constants;
};

// A counter of ns per item (link, particle) per iteration, `items` of them an iteration.
benchmark::Counter ns_per(double items) {
  return benchmark::Counter(items, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void stage_integrate(benchmark::State& state, SimdTarget simd) {
  Fixture f(state, 3, simd);
  StepContext ctx{f.constants, {}, f.exec};
  for (auto _ : state) {
    StepOutput out;
    stages::integrate(f.cloth, ctx, out);
    benchmark::DoNotOptimize(out);
  }
  state.counters["ns_per_particle"] = ns_per(static_cast<double>(f.cloth.particle_count()));
}

// One relaxation pass (K = 1), with the tear test (the first pass of a substep) or without.
void relax_pass(benchmark::State& state, SimdTarget simd, bool tear) {
  Fixture f(state, 1, simd);
  f.constants.tear = tear;
  StepContext ctx{f.constants, {}, f.exec};
  for (auto _ : state) {
    StepOutput out;
    stages::relax(f.cloth, ctx, out);
    benchmark::DoNotOptimize(out);
  }
  state.counters["ns_per_link"] = ns_per(static_cast<double>(f.cloth.link_count()));
}
void stage_relax_pass(benchmark::State& state, SimdTarget simd) { relax_pass(state, simd, false); }
void stage_relax_pass_with_tear_test(benchmark::State& state, SimdTarget simd) { relax_pass(state, simd, true); }

void stage_bounds(benchmark::State& state, SimdTarget simd) {
  Fixture f(state, 3, simd);
  StepContext ctx{f.constants, {}, f.exec};
  for (auto _ : state) stages::bounds(f.cloth, ctx);
  state.counters["ns_per_particle"] = ns_per(static_cast<double>(f.cloth.particle_count()));
}

// One influencing pointer: the pass over the particles that the pointer stage costs.
void stage_pointer_influence(benchmark::State& state, SimdTarget simd) {
  Fixture f(state, 3, simd);
  const PointerSegment seg{300.0f, 100.0f, 320.0f, 110.0f, 20.0f, 10.0f, PointerAction::influence, 0};
  StepContext ctx{f.constants, std::span<const PointerSegment>(&seg, 1), f.exec};
  for (auto _ : state) {
    StepOutput out;
    stages::pointers(f.cloth, ctx, out);
    benchmark::DoNotOptimize(out);
  }
  state.counters["ns_per_particle"] = ns_per(static_cast<double>(f.cloth.particle_count()));
}

// Sixteen influencing pointers spread over the cloth (4 × 4 centres, short strokes):
// the bounded stage (cells met only, boxes measured once up front, as the previous
// substep's bounds stage leaves them) against the full scan (every pointer, every particle).
std::vector<PointerSegment> sixteen(const Cloth& c) {
  std::vector<PointerSegment> out;
  const float left = c.rest_x[c.slot(0, 0)], right = c.rest_x[c.slot(0, c.columns() - 1)];
  const float top = c.rest_y[c.slot(0, 0)], bottom = c.rest_y[c.slot(c.rows() - 1, 0)];
  for (int i = 0; i < 16; ++i) {
    const float x = left + (right - left) * (static_cast<float>(i % 4) + 0.5f) / 4.0f;
    const float y = top + (bottom - top) * (static_cast<float>(i / 4) + 0.5f) / 4.0f;
    out.push_back(
        PointerSegment{x, y, x + 3.0f, y + 1.0f, 3.0f, 1.0f, PointerAction::influence, static_cast<std::uint32_t>(i)});
  }
  return out;
}

void pointers16(benchmark::State& state, SimdTarget simd, bool bounded) {
  Fixture f(state, 3, simd);
  const std::vector<PointerSegment> segs = sixteen(f.cloth);
  StepScratch scratch;
  scratch.fit(f.cloth);
  StepContext ctx{f.constants, segs, f.exec, nullptr, bounded ? &scratch : nullptr};
  StepOutput warm;
  stages::pointers(f.cloth, ctx, warm);  // measures the boxes
  for (auto _ : state) {
    StepOutput out;
    stages::pointers(f.cloth, ctx, out);
    benchmark::DoNotOptimize(out);
  }
  state.counters["ns_per_particle"] = ns_per(static_cast<double>(f.cloth.particle_count()));
}
void stage_pointers16_bounded(benchmark::State& state, SimdTarget simd) { pointers16(state, simd, true); }
void stage_pointers16_full_scan(benchmark::State& state, SimdTarget simd) { pointers16(state, simd, false); }

// The bounds stage keeping the boxes (after a substep with pointers), against bounds alone.
void stage_bounds_keeping_boxes(benchmark::State& state, SimdTarget simd) {
  Fixture f(state, 3, simd);
  StepScratch scratch;
  scratch.fit(f.cloth);
  StepContext ctx{f.constants, {}, f.exec, nullptr, &scratch};
  for (auto _ : state) {
    scratch.pointers_seen = true;
    stages::bounds(f.cloth, ctx);
  }
  state.counters["ns_per_particle"] = ns_per(static_cast<double>(f.cloth.particle_count()));
}

// A whole substep, as `curtain bench` times it, K = 3 and 10.
void full_step(benchmark::State& state, SimdTarget simd) {
  const int k = static_cast<int>(state.range(2));
  Fixture f(state, k, simd);
  for (auto _ : state) f.sim.substep(f.exec);
  state.counters["ns_per_link_iter"] = ns_per(static_cast<double>(f.sim.cloth().link_count()) * k);
}

// Every stage for every target this CPU runs, targets interleaved within a stage and grid
// order kept, so a filter on one stage compares the targets side by side.
bool register_stages() {
  using Stage = void (*)(benchmark::State&, SimdTarget);
  struct Named {
    const char* name;
    Stage stage;
  };
  const Named stages[] = {
      {"StageIntegrate", stage_integrate},
      {"StageRelaxPass", stage_relax_pass},
      {"StageRelaxPassWithTearTest", stage_relax_pass_with_tear_test},
      {"StageBounds", stage_bounds},
      {"StagePointerInfluence", stage_pointer_influence},
      {"StagePointers16Bounded", stage_pointers16_bounded},
      {"StagePointers16FullScan", stage_pointers16_full_scan},
      {"StageBoundsKeepingBoxes", stage_bounds_keeping_boxes},
  };
  for (const Named& s : stages) {
    for (const SimdTarget t : available_simd_targets()) {
      const std::string name = std::string(s.name) + "/" + std::string(simd_target_name(t));
      benchmark::RegisterBenchmark(name.c_str(), s.stage, t)
          ->Args({81, 57})
          ->Args({256, 256})
          ->Args({512, 512})
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (const SimdTarget t : available_simd_targets()) {
    const std::string name = "FullStep/" + std::string(simd_target_name(t));
    benchmark::RegisterBenchmark(name.c_str(), full_step, t)
        ->Args({80, 56, 3})
        ->Args({256, 256, 3})
        ->Args({256, 256, 10})
        ->Args({512, 512, 3})
        ->Args({512, 512, 10})
        ->Unit(benchmark::kMicrosecond);
  }
  return true;
}
// Registered before main, as BENCHMARK() registers (benchmark_main runs them).
const bool kStagesRegistered = register_stages();

}  // namespace
