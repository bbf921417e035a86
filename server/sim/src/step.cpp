// The substep: pointers, integrate, relax, bounds, in that order, over the flat arrays of
// Cloth. docs/architecture.md, "The step", describes each stage, the storage order and
// the wavefront, and why the bits are the same for any thread count. Every stage only
// reads the constants derived at setup (StepConstants) and the segments handed in by the
// caller: no clock, no allocation, no global state.
#include "curtain/sim/step.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "curtain/sim/assert.hpp"
#include "curtain/sim/simd.hpp"
#include "kernels.hpp"
#include "step_checks.hpp"

namespace curtain::sim {

StepConstants StepConstants::from(const SimDef& def) {
  CURTAIN_VALIDATE(def.problem());
  StepConstants k{};
  const double h = static_cast<double>(def.step.timestep_ns) * 1e-9;
  k.iterations = def.step.iterations;
  const double c = def.step.damping;
  const double keep = std::exp(-c * h);
  k.damping_factor = static_cast<float>(keep);
  // The per-substep gain that makes x' = x + (x - x_prev)·e^(-c·h) + G exact for
  // y'' = g - c·y': G = g·h·(1 - e^(-c·h))/c, which tends to g·h² as c -> 0. So a free
  // particle falls the same at any h, damped or not.
  const double gain = c > 0.0 ? h * (1.0 - keep) / c : h * h;
  k.gravity_h2 = def.step.gravity_enabled ? static_cast<float>(def.step.gravity * gain) : 0.0f;
  k.rest = def.cloth.spacing;
  k.stiffness = def.cloth.stiffness;
  k.tear = def.tear.enabled && std::isfinite(def.tear.distance);
  k.tear_distance = def.tear.distance;
  k.bounds = def.world.bounds;
  k.lo_x = def.world.margin;
  k.hi_x = def.world.width - def.world.margin;
  k.lo_y = def.world.margin;
  k.hi_y = def.world.height - def.world.margin;
  k.influence_radius2 = def.pointer.influence_radius * def.pointer.influence_radius;
  k.tear_radius2 = def.pointer.tear_radius * def.pointer.tear_radius;
  k.influence_radius = def.pointer.influence_radius;
  k.tear_radius = def.pointer.tear_radius;
  k.smooth_influence = def.pointer.profile == InfluenceProfile::smooth;
  k.smooth_follow = static_cast<float>(
      1.0 - std::exp(-static_cast<double>(def.step.timestep_ns) / static_cast<double>(PointerDef::kSmoothFollowNs)));
  k.sleep_motion = static_cast<float>(def.step.sleep_speed * h);
  k.simd = resolve_simd_target(def.step.simd);
  k.kernels = &kernels_for(k.simd);
  return k;
}

namespace {

// The box kernel (auto-vectorised: its selects are plain element-wise min and max) stays
// out of line: inlined into its caller, GCC 12 loses the __restrict guarantees.
#define CURTAIN_KERNEL [[gnu::noinline]]

constexpr int kMaxTasks = 64;
using TaskOutputs = std::array<StepOutput, kMaxTasks>;

int task_count(Executor& executor, int work_items) {
  return std::clamp(std::min(executor.concurrency(), work_items), 1, kMaxTasks);
}

// Runs body(task, range) over `items` split into contiguous ranges, one per task.
template <class Body>
void for_ranges(Executor& executor, int items, Body&& body) {
  const int tasks = task_count(executor, items);
  if (tasks == 1) {
    body(0, Range{0, items});
    return;
  }
  CURTAIN_VALIDATE(split_problem(items, tasks));
  auto task = [&](int t) { body(t, split_range(items, tasks, t)); };
#if CURTAIN_SIM_ASSERTS
  // The executor's contract (executor.hpp): every task run, each exactly once.
  std::array<std::atomic<int>, kMaxTasks> runs{};
  auto counted = [&](int t) {
    CURTAIN_ASSERT(t >= 0 && t < tasks, "the executor ran a task it was not given");
    runs[static_cast<std::size_t>(t)].fetch_add(1, std::memory_order_relaxed);
    task(t);
  };
  executor.run(tasks, TaskRef(counted));
  for (int t = 0; t < tasks; ++t) {
    CURTAIN_ASSERT(runs[static_cast<std::size_t>(t)].load(std::memory_order_relaxed) == 1,
                   "the executor must run every task exactly once");
  }
#else
  executor.run(tasks, TaskRef(task));
#endif
}

// ---- stage 1: pointers --------------------------------------------------------------

// A particle is hit only when distance2() < radius²; distance2() measures to a point of
// the segment (t clamped to [0, 1]; a NaN t hits nothing), so every particle it can hit
// lies within the radius of the segment's bounding box. The reach is that box grown by
// the radius plus a slack far above float rounding (1e-4 of the magnitudes involved,
// where rounding is ~1e-7; the smooth profile's 1 - d²·(1/r²) > 0 may hold a rounding
// beyond d² < r²), so no particle the kernels would change lies outside it. The bounded
// stage skips the cells outside it, the kernels the vectors outside it: the bits are the
// same as testing every particle.

struct Reach {
  float lo_x, hi_x, lo_y, hi_y;
};

Reach reach_of(const PointerSegment& s, float radius) {
  const float slack =
      radius + 1e-4f * (radius + std::fabs(s.from_x) + std::fabs(s.from_y) + std::fabs(s.to_x) + std::fabs(s.to_y));
  return Reach{std::min(s.from_x, s.to_x) - slack, std::max(s.from_x, s.to_x) + slack,
               std::min(s.from_y, s.to_y) - slack, std::max(s.from_y, s.to_y) + slack};
}

// Squared distance from (px, py) to the segment: the serial tear scan's copy of the
// kernels' distance2 (kernels-inl.hpp), the same operations in the same order.
inline float distance2(const SegmentGeometry& g, float px, float py) {
  const float qx = px - g.ax;
  const float qy = py - g.ay;
  float t = (qx * g.ex + qy * g.ey) * g.inv_len2;
  t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
  const float cx = qx - t * g.ex;
  const float cy = qy - t * g.ey;
  return cx * cx + cy * cy;
}

ParticleArrays arrays_of(Cloth& c) {
  return ParticleArrays{c.x.data(), c.y.data(), c.prev_x.data(), c.prev_y.data(), c.inv_mass.data()};
}

// The influence of one pointer on `range`, by the configured profile.
inline void influence(Cloth& cloth, const SegmentGeometry& g, const StepConstants& k, Range range) {
  if (k.smooth_influence) {
    k.kernels->influence_smooth(arrays_of(cloth), range.begin, range.end, g, k.influence_radius2, k.smooth_follow);
  } else {
    k.kernels->influence(arrays_of(cloth), range.begin, range.end, g, k.influence_radius2);
  }
}

// Breaks one link if it is alive and records it.
inline void cut(LinkFlag& alive, float mx, float my, StepOutput& out) {
  if (alive != 0.0f) {
    alive = 0.0f;
    ++out.links_torn;
    out.torn_sum_x += mx;
    out.torn_sum_y += my;
  }
}

// Cuts the four links of the particle in storage slot i, recorded at its position.
void tear_particle(Cloth& cloth, std::size_t i, StepOutput& out) {
  const int columns = cloth.columns();
  const int even = cloth.even_count();
  const int r = static_cast<int>(i / columns);
  const int j = static_cast<int>(i % columns);
  const int c = j < even ? 2 * j : 2 * (j - even) + 1;
  const float px = cloth.x[i], py = cloth.y[i];
  if (c > 0) cut(cloth.horizontal_alive[cloth.horizontal_link_slot(r, c - 1)], px, py, out);
  if (c < columns - 1) cut(cloth.horizontal_alive[cloth.horizontal_link_slot(r, c)], px, py, out);
  if (r > 0) cut(cloth.vertical_alive[cloth.vertical_link_slot(r - 1, c)], px, py, out);
  if (r < cloth.rows() - 1) cut(cloth.vertical_alive[cloth.vertical_link_slot(r, c)], px, py, out);
}

// The reference: every particle tested, serially (cutting a particle's four links writes
// to its neighbours' links).
void tear_particles(Cloth& cloth, const SegmentGeometry& g, float radius2, StepOutput& out) {
  const std::size_t n = cloth.particle_count();
  for (std::size_t i = 0; i < n; ++i) {
    if (distance2(g, cloth.x[i], cloth.y[i]) < radius2) tear_particle(cloth, i, out);
  }
}

// The reference pointer stage: every pointer tests every particle.
void stage_pointers_full_scan(Cloth& cloth, const StepContext& ctx, StepOutput& out) {
  const int n = static_cast<int>(cloth.particle_count());
  for (const PointerSegment& s : ctx.pointers) {
    const float radius = s.action == PointerAction::tear ? ctx.constants.tear_radius : ctx.constants.influence_radius;
    const SegmentGeometry g = segment_geometry(s, radius);
    if (s.action == PointerAction::influence) {
      for_ranges(ctx.executor, n, [&](int, Range r) { influence(cloth, g, ctx.constants, r); });
    } else if (s.action == PointerAction::tear) {
      tear_particles(cloth, g, ctx.constants.tear_radius2, out);
    }
  }
}

// ---- stage 1, bounded: only the cells a pointer can reach ---------------------------
//
// (The reach, reach_of(), is defined with the segment's geometry above.)

using Box = StepScratch::Box;

// False for a NaN reach (such a segment hits nothing) and for a box of NaN.
inline bool meets(const Box& b, const Reach& reach) {
  return b.max_x >= reach.lo_x && b.min_x <= reach.hi_x && b.max_y >= reach.lo_y && b.min_y <= reach.hi_y;
}

// Lane-wise running minima and maxima: element-wise, so GCC vectorises them without the
// reassociation a plain float min reduction would need. `v < m ? v : m` keeps m for a NaN v.
constexpr int kBoxLanes = 16;
struct BoxLanes {
  std::array<float, kBoxLanes> min_x, max_x, min_y, max_y;
  // Not a constructor: keep_boxes holds room for the widest cloth's cells on the stack
  // and empties only the ones this cloth has (filling all 128 cost 1 µs a substep).
  void clear() {
    min_x.fill(std::numeric_limits<float>::infinity());
    min_y.fill(std::numeric_limits<float>::infinity());
    max_x.fill(-std::numeric_limits<float>::infinity());
    max_y.fill(-std::numeric_limits<float>::infinity());
  }
  // The lanes folded into one box: four shuffle-and-compare steps on whole vectors (a
  // scalar fold was 60 dependent compares per cell, most of the cost of keeping boxes).
  Box fold() const { return Box{fold_min(min_x), fold_max(max_x), fold_min(min_y), fold_max(max_y)}; }

 private:
  // Whole vectors only inside these two functions: a vector passed or returned by value
  // would change the ABI between -march=native and portable builds (-Wpsabi).
  using V = float __attribute__((vector_size(kBoxLanes * sizeof(float))));
  // Lanes never hold NaN (widen() skips it), so plain selects are exact min and max.
  static float fold_min(const std::array<float, kBoxLanes>& a) {
    V v;
    std::memcpy(&v, a.data(), sizeof v);
    V s = __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7);
    v = s < v ? s : v;
    s = __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11);
    v = s < v ? s : v;
    s = __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13);
    v = s < v ? s : v;
    s = __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14);
    v = s < v ? s : v;
    return v[0];
  }
  static float fold_max(const std::array<float, kBoxLanes>& a) {
    V v;
    std::memcpy(&v, a.data(), sizeof v);
    V s = __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7);
    v = s > v ? s : v;
    s = __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11);
    v = s > v ? s : v;
    s = __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13);
    v = s > v ? s : v;
    s = __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14);
    v = s > v ? s : v;
    return v[0];
  }
};

inline void widen(BoxLanes& b, int l, float x, float y) {
  b.min_x[l] = x < b.min_x[l] ? x : b.min_x[l];
  b.max_x[l] = x > b.max_x[l] ? x : b.max_x[l];
  b.min_y[l] = y < b.min_y[l] ? y : b.min_y[l];
  b.max_y[l] = y > b.max_y[l] ? y : b.max_y[l];
}

inline void widen(Box& b, const Box& o) {
  b.min_x = o.min_x < b.min_x ? o.min_x : b.min_x;
  b.max_x = o.max_x > b.max_x ? o.max_x : b.max_x;
  b.min_y = o.min_y < b.min_y ? o.min_y : b.min_y;
  b.max_y = o.max_y > b.max_y ? o.max_y : b.max_y;
}

constexpr int kMaxCells = 2048 / StepScratch::kCellSlots;  // 4096 columns: 2048 even slots
using CellFlags = std::array<bool, kMaxCells>;

// Widens cells[g] by the slots [g·kCellSlots, (g+1)·kCellSlots) of one run of n slots
// (a row's even or odd half): one pass, one call per half row. A box may hold more than
// its cell (see the last cell), never less.
static_assert(StepScratch::kCellSlots == kBoxLanes, "box_cells maps a cell's slots onto the lanes");
CURTAIN_KERNEL void box_cells(const float* __restrict x, const float* __restrict y, int n, BoxLanes* __restrict cells) {
  const int full = n / kBoxLanes;
  for (int g = 0; g < full; ++g) {
    BoxLanes& b = cells[g];
    const float* cx = x + g * kBoxLanes;
    const float* cy = y + g * kBoxLanes;
    for (int l = 0; l < kBoxLanes; ++l) widen(b, l, cx[l], cy[l]);
  }
  if (full * kBoxLanes == n) return;
  if (full > 0) {
    // The last, partial cell as a whole vector ending at the run's end: the slots it
    // shares with the cell before only widen its box (still a bound), and it avoids a
    // scalar tail in every row.
    BoxLanes& b = cells[full];
    const float* cx = x + (n - kBoxLanes);
    const float* cy = y + (n - kBoxLanes);
    for (int l = 0; l < kBoxLanes; ++l) widen(b, l, cx[l], cy[l]);
    return;
  }
  for (int i = 0; i < n; ++i) widen(cells[0], i, x[i], y[i]);
}

inline Range band_rows(const Cloth& c, int band) {
  return Range{band * StepScratch::kBandRows, std::min(c.rows(), (band + 1) * StepScratch::kBandRows)};
}

void bounds_range(Cloth& cloth, const StepConstants& k, Range range);

// Keeps the boxes of every band and cell, after applying the bounds to each band when
// `bounds`.
void keep_boxes(Cloth& cloth, const StepContext& ctx, StepScratch& s, bool bounds) {
  const int cells = StepScratch::cells_per_band(cloth);
  CURTAIN_ASSERT(cells <= kMaxCells, "a cloth wider than the boxes' stack room (4096 columns)");
  for_ranges(ctx.executor, StepScratch::bands_of(cloth), [&](int, Range bands) {
    // At most 4096 columns: 2048 even slots in 64 cells.
    std::array<BoxLanes, kMaxCells> lanes;
    for (int b = bands.begin; b < bands.end; ++b) {
      for (int g = 0; g < cells; ++g) lanes[static_cast<std::size_t>(g)].clear();
      const Range rows = band_rows(cloth, b);
      // The band's rows are contiguous: bounds in one call, then the boxes while the band
      // is still in L1.
      if (bounds) bounds_range(cloth, ctx.constants, Range{rows.begin * cloth.columns(), rows.end * cloth.columns()});
      for (int r = rows.begin; r < rows.end; ++r) {
        const std::size_t first = static_cast<std::size_t>(r) * static_cast<std::size_t>(cloth.columns());
        const std::size_t even = static_cast<std::size_t>(cloth.even_count());
        box_cells(&cloth.x[first], &cloth.y[first], cloth.even_count(), lanes.data());
        box_cells(&cloth.x[first + even], &cloth.y[first + even], cloth.columns() - cloth.even_count(), lanes.data());
      }
      Box band{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
               std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
      for (int g = 0; g < cells; ++g) {
        const Box cell = lanes[static_cast<std::size_t>(g)].fold();
        s.cells[static_cast<std::size_t>(b * cells + g)] = cell;
        widen(band, cell);
      }
      s.bands[static_cast<std::size_t>(b)] = band;
    }
  });
  s.boxes_valid = true;
}

// Which cells of `band` meet `reach`; false when none does.
bool cells_met(const Cloth& c, const StepScratch& s, int band, const Reach& reach, CellFlags& met) {
  if (!meets(s.bands[static_cast<std::size_t>(band)], reach)) return false;
  const int cells = StepScratch::cells_per_band(c);
  bool any = false;
  for (int g = 0; g < cells; ++g) {
    met[static_cast<std::size_t>(g)] = meets(s.cells[static_cast<std::size_t>(band * cells + g)], reach);
    any = any || met[static_cast<std::size_t>(g)];
  }
  return any;
}

// Calls f(run) for the storage runs of row r inside the met cells, in storage order:
// the even slots, then the odd ones; adjacent cells make one run (fewer, longer calls).
template <class F>
void for_met_runs(const Cloth& c, int r, const CellFlags& met, F&& f) {
  const int cells = StepScratch::cells_per_band(c);
  const int first = r * c.columns();
  const int even = c.even_count();
  const int odd = c.columns() - even;
  constexpr int S = StepScratch::kCellSlots;
  for (const bool odd_half : {false, true}) {
    const int base = odd_half ? first + even : first;
    const int count = odd_half ? odd : even;
    for (int g = 0; g < cells;) {
      if (!met[static_cast<std::size_t>(g)]) {
        ++g;
        continue;
      }
      int end = g;
      while (end < cells && met[static_cast<std::size_t>(end)]) ++end;
      const int lo = std::min(g * S, count), hi = std::min(end * S, count);
      if (hi > lo) f(Range{base + lo, base + hi});
      g = end;
    }
  }
}

// One tearing pointer: the cells it reaches are tested in parallel into the hit mask,
// then the hits are cut serially in storage order (row by row, even slots then odd), as
// the full scan cuts them, so even the order of the midpoint sums is the same.
void tear_bounded(Cloth& cloth, const StepContext& ctx, StepScratch& s, const PointerSegment& seg, StepOutput& out) {
  const float radius2 = ctx.constants.tear_radius2;
  if (!(radius2 > 0.0f)) return;  // distance2 < 0 never holds
  const SegmentGeometry g = segment_geometry(seg, ctx.constants.tear_radius);
  const Reach reach = reach_of(seg, ctx.constants.tear_radius);
  const int bands = StepScratch::bands_of(cloth);
  for_ranges(ctx.executor, bands, [&](int, Range task_bands) {
    CellFlags met;
    for (int b = task_bands.begin; b < task_bands.end; ++b) {
      if (!cells_met(cloth, s, b, reach, met)) continue;
      const Range rows = band_rows(cloth, b);
      for (int r = rows.begin; r < rows.end; ++r) {
        for_met_runs(cloth, r, met, [&](Range run) {
          ctx.constants.kernels->mark_tear_hits(cloth.x.data(), cloth.y.data(), s.hit.data(), run.begin, run.end, g,
                                                radius2);
        });
      }
    }
  });
  CellFlags met;
  for (int b = 0; b < bands; ++b) {
    if (!cells_met(cloth, s, b, reach, met)) continue;
    const Range rows = band_rows(cloth, b);
    for (int r = rows.begin; r < rows.end; ++r) {
      for_met_runs(cloth, r, met, [&](Range run) {
        for (int i = run.begin; i < run.end; ++i) {
          if (s.hit[static_cast<std::size_t>(i)] == 0) continue;
          s.hit[static_cast<std::size_t>(i)] = 0;
          tear_particle(cloth, static_cast<std::size_t>(i), out);
        }
      });
    }
  }
}

// Influence writes only prev_x/prev_y and tearing only link flags, and both read only
// positions (and masses), so the influencing pointers (in their order) and the tearing
// ones (in theirs) commute: each group runs as one pass, as the full scan's interleaving
// would give.
void stage_pointers_bounded(Cloth& cloth, const StepContext& ctx, StepScratch& s, StepOutput& out) {
  if (!s.boxes_valid) keep_boxes(cloth, ctx, s, false);
  s.pointers_seen = true;
  const float radius2 = ctx.constants.influence_radius2;
  const bool any_influence =
      radius2 > 0.0f && std::any_of(ctx.pointers.begin(), ctx.pointers.end(),
                                    [](const PointerSegment& p) { return p.action == PointerAction::influence; });
  if (any_influence) {
    // Bands in parallel; within a band every pointer in order, so each particle sees
    // the pointers in the full scan's order.
    for_ranges(ctx.executor, StepScratch::bands_of(cloth), [&](int, Range bands) {
      for (const PointerSegment& p : ctx.pointers) {
        if (p.action != PointerAction::influence) continue;
        const SegmentGeometry g = segment_geometry(p, ctx.constants.influence_radius);
        const Reach reach = reach_of(p, ctx.constants.influence_radius);
        CellFlags met;
        for (int b = bands.begin; b < bands.end; ++b) {
          if (!cells_met(cloth, s, b, reach, met)) continue;
          const Range rows = band_rows(cloth, b);
          for (int r = rows.begin; r < rows.end; ++r) {
            for_met_runs(cloth, r, met, [&](Range run) { influence(cloth, g, ctx.constants, run); });
          }
        }
      }
    });
  }
  for (const PointerSegment& p : ctx.pointers) {
    if (p.action == PointerAction::tear) tear_bounded(cloth, ctx, s, p, out);
  }
}

void stage_pointers(Cloth& cloth, const StepContext& ctx, StepOutput& out) {
  if (ctx.scratch != nullptr && ctx.scratch->fits(cloth)) {
    stage_pointers_bounded(cloth, ctx, *ctx.scratch, out);
  } else {
    stage_pointers_full_scan(cloth, ctx, out);
  }
}

// ---- stage 2: integrate -------------------------------------------------------------

// ---- stage 3: relax -----------------------------------------------------------------

// Solves the run a = slot a0.., b = slot b0.., with the weighted kernel when the rows
// involved hold pins. Returns whether a link broke (Tear only).
template <bool Tear>
bool relax_run(Cloth& c, std::size_t a0, std::size_t b0, LinkFlag* alive, int n, bool weighted,
               const StepConstants& k) {
  if (n <= 0) return false;
  const RelaxConstants rk{k.rest, k.stiffness, k.tear_distance};
  const Kernels& kernels = *k.kernels;
  if (weighted) {
    const LinkRun run{&c.x[a0], &c.y[a0], &c.inv_mass[a0], &c.x[b0], &c.y[b0], &c.inv_mass[b0], alive, n};
    return Tear ? kernels.relax_tear_weighted(run, rk) : kernels.relax_weighted(run, rk);
  }
  const LinkRun run{&c.x[a0], &c.y[a0], nullptr, &c.x[b0], &c.y[b0], nullptr, alive, n};
  return Tear ? kernels.relax_tear(run, rk) : kernels.relax(run, rk);
}

// Counts the links a run just tore, sums their midpoints and marks them dead (rare: only
// when the run tore).
void record_torn_run(const Cloth& c, std::size_t a0, std::size_t b0, LinkFlag* alive, int n, StepOutput& out) {
  for (int i = 0; i < n; ++i) {
    if (alive[i] == kJustTorn) {
      alive[i] = 0.0f;
      ++out.links_torn;
      out.torn_sum_x += 0.5 * (static_cast<double>(c.x[a0 + i]) + c.x[b0 + i]);
      out.torn_sum_y += 0.5 * (static_cast<double>(c.y[a0 + i]) + c.y[b0 + i]);
    }
  }
}

template <bool Tear>
void relax_set_rows(Cloth& c, LinkSet set, Range rows, const StepConstants& k, StepOutput& out) {
  const int columns = c.columns();
  const int even = c.even_count();
  const std::size_t C = static_cast<std::size_t>(columns);
  for (int r = rows.begin; r < rows.end; ++r) {
    std::size_t a0 = 0, b0 = 0;
    LinkFlag* alive = nullptr;
    int n = 0;
    bool weighted = false;
    switch (set) {
      case LinkSet::horizontal_even:
        a0 = r * C;
        b0 = r * C + even;
        alive = &c.horizontal_alive[r * (C - 1)];
        n = columns / 2;
        weighted = c.row_has_pin(r);
        break;
      case LinkSet::horizontal_odd:
        a0 = r * C + even;
        b0 = r * C + 1;
        // Pointer arithmetic, not operator[]: with 2 columns the odd run is empty and,
        // on the last row, starts one past the end of the array.
        alive = c.horizontal_alive.data() + (r * (C - 1) + columns / 2);
        n = (columns - 1) / 2;
        weighted = c.row_has_pin(r);
        break;
      case LinkSet::vertical_even:
      case LinkSet::vertical_odd: {
        // `rows` counts row pairs of this parity: pair p joins rows q and q+1.
        const int q = 2 * r + (set == LinkSet::vertical_odd ? 1 : 0);
        a0 = q * C;
        b0 = (q + 1) * C;
        alive = &c.vertical_alive[q * C];
        n = columns;
        weighted = c.row_has_pin(q) || c.row_has_pin(q + 1);
        break;
      }
    }
    CURTAIN_VALIDATE(run_problem(c, set, r, a0, b0, alive, n));
    if (relax_run<Tear>(c, a0, b0, alive, n, weighted, k)) record_torn_run(c, a0, b0, alive, n, out);
  }
}

int rows_in_set(const Cloth& c, LinkSet set) {
  switch (set) {
    case LinkSet::horizontal_even:
    case LinkSet::horizontal_odd:
      return c.rows();
    case LinkSet::vertical_even:
      return c.rows() / 2;  // pairs (0,1), (2,3), ...
    case LinkSet::vertical_odd:
      return (c.rows() - 1) / 2;  // pairs (1,2), (3,4), ...
  }
  return 0;
}

constexpr std::array<LinkSet, 4> kSetOrder = {LinkSet::horizontal_even, LinkSet::horizontal_odd, LinkSet::vertical_even,
                                              LinkSet::vertical_odd};

// Adds the tasks' tear counts and midpoint sums to `out`, in task order.
void add_tears(const TaskOutputs& outs, StepOutput& out) {
  for (const StepOutput& o : outs) {
    out.links_torn += o.links_torn;
    out.torn_sum_x += o.torn_sum_x;
    out.torn_sum_y += o.torn_sum_y;
  }
}

// One pass, set after set, each set split across the executor's tasks.
void relax_pass_by_sets(Cloth& cloth, const StepContext& ctx, bool tear, StepOutput& out) {
  const StepConstants& k = ctx.constants;
  for (LinkSet set : kSetOrder) {
    TaskOutputs outs{};
    for_ranges(ctx.executor, rows_in_set(cloth, set), [&](int t, Range rows) {
      if (tear) {
        relax_set_rows<true>(cloth, set, rows, k, outs[static_cast<std::size_t>(t)]);
      } else {
        relax_set_rows<false>(cloth, set, rows, k, outs[static_cast<std::size_t>(t)]);
      }
    });
    if (tear) add_tears(outs, out);
  }
}

// One pass over the band of rows [band.begin, band.end) as a wavefront down the rows:
// each link runs as soon as every link of an earlier set that shares a particle with it
// has run. Every particle therefore sees its links in the same order as in
// relax_pass_by_sets (horizontal even, odd, vertical even, odd), so the bits are the same,
// but a few rows stay in L1 instead of the whole cloth streaming through the cache four
// times. band.begin is even, so the vertical even pairs (2p, 2p+1) never cross a band's
// edge; the one link row that does, the odd pair (band.begin - 1, band.begin), is left
// to the caller (relax_pass_banded), since it needs the band above as well.
template <bool Tear>
void relax_band_wavefront(Cloth& cloth, const StepConstants& k, Range band, StepOutput& out) {
  const int rows = cloth.rows();
  int next_even = band.begin / 2;          // pair p joins rows 2p and 2p+1
  const int end_even = band.end / 2;       // the pairs whose rows are both in the band
  int next_odd = band.begin / 2;           // pair p joins rows 2p+1 and 2p+2
  const int end_odd = (band.end - 1) / 2;  // ... both in the band
  CURTAIN_ASSERT(band.begin >= 0 && band.begin % 2 == 0 && band.begin < band.end && band.end <= rows,
                 "a wavefront band must start on an even row and lie inside the cloth");
  auto flush = [&](int done_rows) {
    // Vertical even pair p needs rows 2p and 2p+1 through both horizontal sets.
    while (next_even < end_even && 2 * next_even + 1 < done_rows) {
      relax_set_rows<Tear>(cloth, LinkSet::vertical_even, Range{next_even, next_even + 1}, k, out);
      ++next_even;
    }
    // Vertical odd pair p joins rows q = 2p+1 and q+1; it needs both rows through the
    // horizontal sets and the vertical even pairs (q-1, q) and (q+1, q+2) if that exists.
    while (next_odd < end_odd) {
      const int q = 2 * next_odd + 1;
      const bool rows_ready = q + 1 < done_rows;
      const bool below_ready = q + 2 >= rows || (q + 1) / 2 < next_even;
      if (!rows_ready || !below_ready) break;
      relax_set_rows<Tear>(cloth, LinkSet::vertical_odd, Range{next_odd, next_odd + 1}, k, out);
      ++next_odd;
    }
  };
  for (int r = band.begin; r < band.end; ++r) {
    relax_set_rows<Tear>(cloth, LinkSet::horizontal_even, Range{r, r + 1}, k, out);
    relax_set_rows<Tear>(cloth, LinkSet::horizontal_odd, Range{r, r + 1}, k, out);
    flush(r + 1);
  }
  flush(band.end);
  CURTAIN_ASSERT(next_even == end_even && next_odd == end_odd,
                 "the wavefront left vertical links of its band unsolved");
}

// One pass on several threads: each task runs the wavefront over its own band of rows
// (the row pairs split evenly, the last band running to the end), then the odd link rows
// joining neighbouring bands run (they are the last links of the pass for both rows they
// join, so nothing waits on them). Same bits as by sets.
template <bool Tear>
void relax_pass_banded(Cloth& cloth, const StepContext& ctx, StepOutput& out) {
  const StepConstants& k = ctx.constants;
  const int rows = cloth.rows();
  const int pairs = rows / 2;
  TaskOutputs outs{};
  for_ranges(ctx.executor, pairs, [&](int t, Range band_pairs) {
    const Range band{2 * band_pairs.begin, band_pairs.end == pairs ? rows : 2 * band_pairs.end};
    relax_band_wavefront<Tear>(cloth, k, band, outs[static_cast<std::size_t>(t)]);
  });
  const int bands = task_count(ctx.executor, pairs);  // as for_ranges split them
  for (int t = 1; t < bands; ++t) {
    const int edge = 2 * split_range(pairs, bands, t).begin;  // the odd pair (edge-1, edge)
    if (edge <= 0 || edge >= rows) continue;
    const int pair = (edge - 2) / 2;
    relax_set_rows<Tear>(cloth, LinkSet::vertical_odd, Range{pair, pair + 1}, k, out);
  }
  if constexpr (Tear) add_tears(outs, out);
}

void stage_relax(Cloth& cloth, const StepContext& ctx, StepOutput& out) {
  const StepConstants& k = ctx.constants;
  // The wavefront pays off once the positions no longer fit in L2 with room to spare;
  // below that the plain set order has less bookkeeping (0.53 vs 0.64 ns at 80×56).
  constexpr std::size_t kWavefrontBytes = 256 * 1024;
  static_assert(static_cast<std::size_t>(kAutoThreadsParticles) * 2 * sizeof(float) == kWavefrontBytes,
                "sim.threads = \"auto\" adds threads where relaxation turns to wavefronts (cloth.hpp)");
  const bool wavefront = cloth.particle_count() * 2 * sizeof(float) > kWavefrontBytes;
  for (int pass = 0; pass < k.iterations; ++pass) {
    if (ctx.abandon != nullptr && ctx.abandon->load(std::memory_order_relaxed)) {
      out.abandoned = true;
      return;
    }
    const bool tear = k.tear && pass == 0;
    if (!wavefront) {
      relax_pass_by_sets(cloth, ctx, tear, out);
    } else if (tear) {
      relax_pass_banded<true>(cloth, ctx, out);
    } else {
      relax_pass_banded<false>(cloth, ctx, out);
    }
    if (pass == 0 && ctx.observer != nullptr) ctx.observer->stage_done(StageMark::first_pass);
  }
}

// ---- stage 4: bounds ----------------------------------------------------------------

void bounds_range(Cloth& cloth, const StepConstants& k, Range range) {
  k.kernels->bounds(arrays_of(cloth), range.begin, range.end, Walls{k.lo_x, k.hi_x, k.lo_y, k.hi_y});
}

}  // namespace

SegmentGeometry segment_geometry(const PointerSegment& s, float radius) {
  const float ex = s.to_x - s.from_x;
  const float ey = s.to_y - s.from_y;
  const float len2 = ex * ex + ey * ey;
  const Reach r = reach_of(s, radius);
  return SegmentGeometry{s.from_x, s.from_y, ex,     ey,    len2 > 0.0f ? 1.0f / len2 : 0.0f, s.disp_x, s.disp_y,
                         r.lo_x,   r.hi_x,   r.lo_y, r.hi_y};
}

namespace stages {

void pointers(Cloth& cloth, const StepContext& ctx, StepOutput& out) {
  if (!ctx.pointers.empty()) stage_pointers(cloth, ctx, out);
}

void integrate(Cloth& cloth, const StepContext& ctx, StepOutput& out) {
  std::array<std::uint32_t, kMaxTasks> moving{};
  for_ranges(ctx.executor, static_cast<int>(cloth.particle_count()), [&](int t, Range r) {
    const StepConstants& k = ctx.constants;
    moving[static_cast<std::size_t>(t)] = k.kernels->integrate(
        arrays_of(cloth), r.begin, r.end, IntegrateConstants{k.damping_factor, k.gravity_h2, k.sleep_motion});
  });
  for (std::uint32_t m : moving) out.moving_particles += m;
}

void relax(Cloth& cloth, const StepContext& ctx, StepOutput& out) { stage_relax(cloth, ctx, out); }

void bounds(Cloth& cloth, const StepContext& ctx) {
  StepScratch* scratch = ctx.scratch != nullptr && ctx.scratch->fits(cloth) ? ctx.scratch : nullptr;
  const bool keep = scratch != nullptr && scratch->pointers_seen;
  if (scratch != nullptr) {
    scratch->invalidate();
    scratch->pointers_seen = false;
  }
  if (!ctx.constants.bounds) return;
  if (keep) {
    keep_boxes(cloth, ctx, *scratch, true);
    return;
  }
  for_ranges(ctx.executor, static_cast<int>(cloth.particle_count()),
             [&](int, Range r) { bounds_range(cloth, ctx.constants, r); });
}

}  // namespace stages

void StepScratch::fit(const Cloth& cloth) {
  const std::size_t b = static_cast<std::size_t>(bands_of(cloth));
  bands.assign(b, Box{});
  cells.assign(b * static_cast<std::size_t>(cells_per_band(cloth)), Box{});
  hit.assign(cloth.particle_count(), 0);
  boxes_valid = false;
  pointers_seen = false;
}

StepOutput step(Cloth& cloth, const StepContext& ctx) {
  CURTAIN_VALIDATE(step_entry_problem(cloth, ctx));
#if CURTAIN_SIM_ASSERTS
  const SubstepBefore before = SubstepBefore::of(cloth, ctx.pointers);
#endif
  StepOutput out;
  StageObserver* observer = ctx.observer;
  if (observer != nullptr) observer->stage_done(StageMark::begin);
  stages::pointers(cloth, ctx, out);
  if (observer != nullptr) observer->stage_done(StageMark::pointers);
  stages::integrate(cloth, ctx, out);
  if (observer != nullptr) observer->stage_done(StageMark::integrate);
  stages::relax(cloth, ctx, out);
  if (observer != nullptr) observer->stage_done(StageMark::other_passes);
  stages::bounds(cloth, ctx);
  if (observer != nullptr) observer->stage_done(StageMark::bounds);
#if CURTAIN_SIM_ASSERTS
  CURTAIN_VALIDATE(substep_problem(before, cloth, ctx.constants));
#endif
  return out;
}

}  // namespace curtain::sim
