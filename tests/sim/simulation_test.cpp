#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include "curtain/sim/cloth_view.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/simd.hpp"
#include "curtain/sim/simulation.hpp"
#include "curtain/sim/step.hpp"
#include "tests/sim/scene.hpp"

namespace curtain::sim {
namespace {

using testing::default_scene;
using testing::kMs;
using testing::run_frames;
using testing::SplitExecutor;
using testing::sweep;

// A pointer timeline that pushes, grabs, tears and leaves: the canonical scripted scene.
std::vector<PointerSample> scripted_timeline() {
  auto t = sweep(0, 100 * kMs, 800 * kMs, 150.0f, 140.0f, 500.0f);  // a push across
  auto tear = sweep(1, 1200 * kMs, 300 * kMs, 220.0f, 480.0f, 160.0f, PointerAction::tear);
  t.insert(t.end(), tear.begin(), tear.end());
  PointerSample end = tear.back();
  end.kind = SampleKind::end;
  end.time_ns += 1;
  t.push_back(end);
  auto grab = sweep(2, 1700 * kMs, 1000 * kMs, 260.0f, 300.0f, 310.0f);  // a slow, still-ish hand
  t.insert(t.end(), grab.begin(), grab.end());
  std::stable_sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.time_ns < b.time_ns; });
  return t;
}

std::uint64_t run_with_frames(const std::function<std::int64_t()>& frame, std::int64_t substeps) {
  Simulation sim(default_scene(), 8);
  InlineExecutor exec;
  run_frames(sim, exec, scripted_timeline(), substeps, frame);
  return state_hash(sim.cloth());
}

// samples_applied counts positions; a source's explicit end is counted apart, so a bridge
// that sent 380 positions and ended 2 users shows 380 applied and 2 ended.
TEST(Counters, EndSamplesAreCountedApartFromPositions) {
  Simulation sim(default_scene(), 8);
  InlineExecutor exec;
  std::vector<PointerSample> t = scripted_timeline();
  std::uint64_t moves = 0, ends = 0;
  for (const PointerSample& s : t) {
    ++(s.kind == SampleKind::end ? ends : moves);
    sim.push(s);
  }
  ASSERT_GT(ends, 0u);
  for (int i = 0; i < 300; ++i) sim.substep(exec);
  EXPECT_EQ(sim.counters().samples_applied, moves);
  EXPECT_EQ(sim.counters().samples_ended, ends);
}

TEST(FrameRateIndependence, SameTimelineGivesSameHashForAnyFrameLength) {
  const std::int64_t substeps = 300;  // 4.5 s of sim time
  const std::uint64_t at_33 = run_with_frames([] { return 33 * kMs; }, substeps);
  const std::uint64_t at_16_7 = run_with_frames([] { return 16'700'000; }, substeps);
  const std::uint64_t at_7 = run_with_frames([] { return 7 * kMs; }, substeps);
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<std::int64_t> jitter(1 * kMs, 70 * kMs);
  const std::uint64_t at_random = run_with_frames([&] { return jitter(rng); }, substeps);
  EXPECT_EQ(at_33, at_16_7);
  EXPECT_EQ(at_33, at_7);
  EXPECT_EQ(at_33, at_random);

  // And the timeline really did something: without it the hash differs.
  Simulation idle(default_scene(), 8);
  InlineExecutor exec;
  for (int i = 0; i < substeps; ++i) idle.substep(exec);
  EXPECT_NE(state_hash(idle.cloth()), at_33);
}

TEST(FrameRateIndependence, SampleTakesEffectAtFirstBoundaryAtOrAfterItsStamp) {
  // One sample stamped just after boundary 10 must not act in substep 10 but in 11.
  for (std::int64_t offset : {std::int64_t{0}, std::int64_t{1}}) {
    SimDef def = default_scene();
    Simulation sim(def, 2);
    InlineExecutor exec;
    PointerSample s;
    s.time_ns = 10 * def.step.timestep_ns + offset;
    s.x = 300.0f;
    s.y = 100.0f;
    sim.push(s);
    for (int i = 0; i < 10; ++i) sim.substep(exec);
    EXPECT_EQ(sim.pointers().active_count(), 0u);
    sim.substep(exec);  // boundary 10
    EXPECT_EQ(sim.pointers().active_count(), offset == 0 ? 1u : 0u);
    sim.substep(exec);  // boundary 11
    EXPECT_EQ(sim.pointers().active_count(), 1u);
  }
}

TEST(FreeFall, UndampedParticleFollowsHalfGTSquared) {
  SimDef def = default_scene();
  def.cloth.columns = 2;
  def.cloth.rows = 2;
  def.cloth.pin = PinMode::none;
  def.world.bounds = false;
  def.step.damping = 0.0f;
  def.step.gravity = 196.0f;
  Simulation sim(def, 1);
  InlineExecutor exec;
  const std::size_t i = sim.cloth().slot(1, 1);
  const double y0 = sim.cloth().y[i];
  for (int n = 1; n <= 200; ++n) {
    sim.substep(exec);
    const double t = static_cast<double>(sim.time_ns()) * 1e-9;
    const double expected = 0.5 * 196.0 * t * t;
    ASSERT_NEAR(sim.cloth().y[i] - y0, expected, 1e-3 * expected) << "substep " << n;
  }
}

TEST(FreeFall, DampedParticleFollowsTheDampedSolution) {
  SimDef def = default_scene();
  def.cloth.columns = 2;
  def.cloth.rows = 2;
  def.cloth.pin = PinMode::none;
  def.world.bounds = false;
  def.step.damping = 0.15f;
  for (std::int64_t h : {5 * kMs, 15 * kMs, 40 * kMs}) {
    def.step.timestep_ns = h;
    Simulation sim(def, 1);
    InlineExecutor exec;
    const std::size_t i = sim.cloth().slot(0, 0);
    const double y0 = sim.cloth().y[i];
    while (sim.time_ns() < 5'000 * kMs) sim.substep(exec);
    // y'' = g - c·y', y(0) = y0, y'(0) = 0.
    const double g = 196.0, c = 0.15, t = static_cast<double>(sim.time_ns()) * 1e-9;
    const double expected = g / c * (t - (1.0 - std::exp(-c * t)) / c);
    EXPECT_NEAR(sim.cloth().y[i] - y0, expected, 1e-3 * expected) << "h = " << h / kMs << " ms";
  }
}

void expect_pins_exactly_at_rest(const Cloth& c);

// A level of adaptive quality changes h, K and the link solve between two substeps: the
// cloth goes on at the same speed (x - x_prev rescaled to the new h), pins stay exactly
// put, and the same values change nothing at all.
TEST(StepLevel, ANewTimestepKeepsEveryParticlesSpeed) {
  SimDef def = default_scene();
  Simulation sim(def, 1);
  InlineExecutor exec;
  for (int i = 0; i < 40; ++i) sim.substep(exec);  // falling and swinging
  const Cloth before = sim.cloth();
  const std::int64_t time = sim.time_ns();
  sim.set_step(20 * kMs, 2, LinkSolve::approximate);
  EXPECT_EQ(sim.def().step.timestep_ns, 20 * kMs);
  EXPECT_EQ(sim.def().step.iterations, 2);
  EXPECT_EQ(sim.def().step.link_solve, LinkSolve::approximate);
  EXPECT_EQ(sim.time_ns(), time);
  const Cloth& after = sim.cloth();
  double fastest = 0.0;
  for (std::size_t i = 0; i < after.particle_count(); ++i) {
    ASSERT_EQ(after.x[i], before.x[i]);
    const double v_before = (before.x[i] - before.prev_x[i]) / 15.0, v_after = (after.x[i] - after.prev_x[i]) / 20.0;
    const double w_before = (before.y[i] - before.prev_y[i]) / 15.0, w_after = (after.y[i] - after.prev_y[i]) / 20.0;
    EXPECT_NEAR(v_after, v_before, 1e-5 + 1e-5 * std::fabs(v_before)) << i;
    EXPECT_NEAR(w_after, w_before, 1e-5 + 1e-5 * std::fabs(w_before)) << i;
    fastest = std::max(fastest, std::fabs(w_before));
  }
  EXPECT_GT(fastest, 0.01) << "the cloth was moving (px per ms)";
  expect_pins_exactly_at_rest(after);
  sim.substep(exec);
  EXPECT_EQ(sim.time_ns(), time + 20 * kMs) << "the next substep is of the new length";
  expect_pins_exactly_at_rest(sim.cloth());
}

TEST(StepLevel, TheSameLevelAgainChangesNoBit) {
  Simulation changed(default_scene(), 1), untouched(default_scene(), 1);
  InlineExecutor exec;
  for (int i = 0; i < 30; ++i) {
    changed.substep(exec);
    untouched.substep(exec);
  }
  changed.set_step(15 * kMs, 3, LinkSolve::exact);
  for (int i = 0; i < 30; ++i) {
    changed.substep(exec);
    untouched.substep(exec);
  }
  EXPECT_EQ(state_hash(changed.cloth()), state_hash(untouched.cloth()));
}

void expect_pins_exactly_at_rest(const Cloth& c) {
  std::size_t pinned = 0;
  for (std::size_t i = 0; i < c.particle_count(); ++i) {
    if (c.inv_mass[i] != 0.0f) continue;
    ++pinned;
    ASSERT_EQ(std::bit_cast<std::uint32_t>(c.x[i]), std::bit_cast<std::uint32_t>(c.rest_x[i]));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(c.y[i]), std::bit_cast<std::uint32_t>(c.rest_y[i]));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(c.prev_x[i]), std::bit_cast<std::uint32_t>(c.rest_x[i]));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(c.prev_y[i]), std::bit_cast<std::uint32_t>(c.rest_y[i]));
  }
  EXPECT_EQ(pinned, c.pinned_count());
}

TEST(Pins, PinnedParticlesNeverMoveUnderPointersAndGravity) {
  for (PinMode mode : {PinMode::top, PinMode::bottom, PinMode::top_bottom, PinMode::corners}) {
    SimDef def = default_scene();
    def.cloth.pin = mode;
    def.step.gravity = 2000.0f;
    Simulation sim(def, 4);
    InlineExecutor exec;
    // Drag right along the pinned rows, then tear along them.
    for (const auto& s : sweep(0, 0, 1000 * kMs, 25.0f, 100.0f, 540.0f)) sim.push(s);
    for (const auto& s : sweep(1, 0, 1000 * kMs, 305.0f, 540.0f, 100.0f)) sim.push(s);
    for (const auto& s : sweep(2, 1000 * kMs, 500 * kMs, 26.0f, 540.0f, 100.0f, PointerAction::tear)) sim.push(s);
    for (int i = 0; i < 200; ++i) sim.substep(exec);
    EXPECT_GT(measure(sim.cloth()).mean_displacement, 1.0) << "the pointers must have moved the cloth";
    expect_pins_exactly_at_rest(sim.cloth());
  }
}

TEST(Pins, BottomPinKeepsTheBottomRowOnItsRestPositions) {
  SimDef def = default_scene();
  def.cloth.pin = PinMode::bottom;
  Simulation sim(def, 2);
  InlineExecutor exec;
  for (const auto& s : sweep(0, 0, 2000 * kMs, 300.0f, 120.0f, 520.0f)) sim.push(s);
  for (int i = 0; i < 300; ++i) sim.substep(exec);
  const Cloth& c = sim.cloth();
  EXPECT_EQ(c.pinned_count(), static_cast<std::size_t>(def.cloth.columns));
  for (int col = 0; col < c.columns(); ++col) {
    const std::size_t i = c.slot(c.rows() - 1, col);
    EXPECT_EQ(c.inv_mass[i], 0.0f);
    EXPECT_EQ(c.x[i], c.rest_x[i]);
    EXPECT_EQ(c.y[i], c.rest_y[i]);
  }
  // Without a top pin the cloth above folds down under gravity.
  EXPECT_GT(measure(c).mean_displacement, 10.0);
}

TEST(Pins, PinEveryPinsRingsAndBothEnds) {
  SimDef def = default_scene();
  def.cloth.pin_every = 10;
  Simulation sim(def, 1);
  const Cloth& c = sim.cloth();
  // Columns 0, 10, ..., 80 of 81: 9 rings, the last column is one of them.
  EXPECT_EQ(c.pinned_count(), 9u);
  EXPECT_EQ(c.inv_mass[c.slot(0, 80)], 0.0f);
  EXPECT_EQ(c.inv_mass[c.slot(0, 5)], 1.0f);
  def.cloth.columns = 84;  // 0..80 step 10, plus the last (83)
  Simulation other(def, 1);
  EXPECT_EQ(other.cloth().pinned_count(), 10u);
}

TEST(Tearing, FastPointerTearsAndAliveCountOnlyDecreases) {
  SimDef def = default_scene();
  Simulation sim(def, 2);
  InlineExecutor exec;
  // A mouse flick (influence, about 4600 px/s) across the middle: the stretch tears
  // links, as in the original.
  for (const auto& s : sweep(0, 0, 100 * kMs, 150.0f, 100.0f, 560.0f)) sim.push(s);
  std::size_t alive = sim.cloth().links_alive();
  const std::size_t total = sim.cloth().link_count();
  EXPECT_EQ(alive, total);
  for (int i = 0; i < 100; ++i) {
    sim.substep(exec);
    const std::size_t now = sim.cloth().links_alive();
    ASSERT_LE(now, alive);
    alive = now;
  }
  EXPECT_LT(alive, total);
  EXPECT_EQ(sim.counters().tears_total, total - alive);  // the tear count is exact
}

TEST(Tearing, TearingPointerCutsEveryLinkOfTheParticlesItCrosses) {
  SimDef def = default_scene();
  def.step.gravity_enabled = false;
  Simulation sim(def, 1);
  InlineExecutor exec;
  // A vertical cut through column 40 (x = 320) from the top to the bottom of the cloth.
  for (const auto& s : sweep(0, 0, 1000 * kMs, 0.0f, 0.0f, 0.0f, PointerAction::tear)) {
    PointerSample v = s;
    v.x = 320.0f;
    v.y = 20.0f + 300.0f * static_cast<float>(s.time_ns) / 1e9f;
    sim.push(v);
  }
  for (int i = 0; i < 80; ++i) sim.substep(exec);
  const Cloth& c = sim.cloth();
  // Column 40 sits at x = 320 exactly; every row below the first ones the cut passed is torn.
  int cut_rows = 0;
  for (int r = 5; r < c.rows(); ++r) {
    const bool left = c.horizontal_alive[c.horizontal_link_slot(r, 39)] != 0.0f;
    const bool right = c.horizontal_alive[c.horizontal_link_slot(r, 40)] != 0.0f;
    cut_rows += !left && !right;
  }
  EXPECT_EQ(cut_rows, c.rows() - 5);
  EXPECT_EQ(sim.counters().tears_total, c.link_count() - c.links_alive());
}

// A tearing pointer over one particle cuts exactly the links that particle has (two at a
// corner, three on an edge, four inside), records each at the particle's position, and
// cuts nothing twice: for every particle of a cloth with an odd and one with an even
// column count (the storage order differs), on the full scan and on the bounded stage.
TEST(Tearing, APointerOnOneParticleCutsExactlyItsOwnLinksAtEveryCornerEdgeAndInside) {
  for (const auto& [columns, rows] : {std::pair{5, 4}, std::pair{6, 3}}) {
    SimDef def;
    def.cloth.columns = columns;
    def.cloth.rows = rows;
    def.pointer.tear_radius = 0.3f * def.cloth.spacing;  // reaches no neighbour
    const StepConstants k = StepConstants::from(def);
    for (const bool bounded : {false, true}) {
      for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < columns; ++c) {
          Cloth cloth(def.cloth, def.world, k.gravity_h2);
          StepScratch scratch;
          scratch.fit(cloth);
          const std::size_t i = cloth.slot(r, c);
          const float px = cloth.x[i], py = cloth.y[i];
          const PointerSegment cut{px - 0.1f, py, px + 0.1f, py, 0.0f, 0.0f, PointerAction::tear, 0};
          InlineExecutor exec;
          const StepContext ctx{k, std::span(&cut, 1), exec, nullptr, bounded ? &scratch : nullptr};
          StepOutput out;
          stages::pointers(cloth, ctx, out);
          const std::string at = std::to_string(columns) + "x" + std::to_string(rows) +
                                 (bounded ? " bounded" : " full") + ", particle (" + std::to_string(r) + ", " +
                                 std::to_string(c) + ")";
          std::size_t expected = 0;
          for (int lr = 0; lr < rows; ++lr) {
            for (int lc = 0; lc + 1 < columns; ++lc) {
              const bool touches = lr == r && (lc == c || lc + 1 == c);
              expected += touches;
              EXPECT_EQ(cloth.horizontal_alive[cloth.horizontal_link_slot(lr, lc)] == 0.0f, touches)
                  << at << ", horizontal link (" << lr << ", " << lc << ")";
            }
          }
          for (int lr = 0; lr + 1 < rows; ++lr) {
            for (int lc = 0; lc < columns; ++lc) {
              const bool touches = lc == c && (lr == r || lr + 1 == r);
              expected += touches;
              EXPECT_EQ(cloth.vertical_alive[cloth.vertical_link_slot(lr, lc)] == 0.0f, touches)
                  << at << ", vertical link (" << lr << ", " << lc << ")";
            }
          }
          const bool corner = (r == 0 || r == rows - 1) && (c == 0 || c == columns - 1);
          const bool edge = r == 0 || r == rows - 1 || c == 0 || c == columns - 1;
          EXPECT_EQ(expected, corner ? 2u : edge ? 3u : 4u) << at;
          EXPECT_EQ(out.links_torn, expected) << at;
          EXPECT_EQ(cloth.links_alive(), cloth.link_count() - expected) << at;
          EXPECT_DOUBLE_EQ(out.torn_sum_x, static_cast<double>(expected) * px) << at;
          EXPECT_DOUBLE_EQ(out.torn_sum_y, static_cast<double>(expected) * py) << at;
          StepOutput again;
          stages::pointers(cloth, ctx, again);
          EXPECT_EQ(again.links_torn, 0u) << at << ": its links are already cut";
          EXPECT_EQ(cloth.links_alive(), cloth.link_count() - expected) << at;
        }
      }
    }
  }
}

TEST(Tearing, RestartRestoresEverything) {
  SimDef def = default_scene();
  Simulation sim(def, 2);
  InlineExecutor exec;
  const std::uint64_t fresh = state_hash(sim.cloth());
  for (const auto& s : sweep(0, 0, 300 * kMs, 150.0f, 100.0f, 560.0f, PointerAction::tear)) sim.push(s);
  for (int i = 0; i < 60; ++i) sim.substep(exec);
  ASSERT_LT(sim.cloth().links_alive(), sim.cloth().link_count());
  sim.restart();
  EXPECT_EQ(state_hash(sim.cloth()), fresh);
  EXPECT_EQ(sim.cloth().links_alive(), sim.cloth().link_count());
  EXPECT_EQ(sim.counters().restarts, 1);
  EXPECT_EQ(sim.def().cloth.columns, def.cloth.columns);  // the config is kept
}

TEST(Tearing, TearDisabledNeverTears) {
  SimDef def = default_scene();
  def.tear.enabled = false;
  Simulation sim(def, 1);
  InlineExecutor exec;
  for (const auto& s : sweep(0, 0, 300 * kMs, 150.0f, 100.0f, 560.0f)) sim.push(s);
  for (int i = 0; i < 100; ++i) sim.substep(exec);
  EXPECT_EQ(sim.cloth().links_alive(), sim.cloth().link_count());
  EXPECT_TRUE(measure(sim.cloth()).finite);
}

TEST(Gravity, ToggleStopsTheFallAndRestartUsesTheCurrentSetting) {
  SimDef def = default_scene();
  def.cloth.pin = PinMode::none;
  def.world.bounds = false;
  Simulation sim(def, 1);
  InlineExecutor exec;
  sim.set_gravity_enabled(false);
  sim.restart();
  for (int i = 0; i < 100; ++i) sim.substep(exec);
  EXPECT_EQ(measure(sim.cloth()).mean_displacement, 0.0);
  sim.set_gravity_enabled(true);
  for (int i = 0; i < 100; ++i) sim.substep(exec);
  EXPECT_GT(measure(sim.cloth()).mean_displacement, 1.0);
}

TEST(Stability, CoincidentParticlesNeverProduceNaN) {
  SimDef def = default_scene();
  Simulation sim(def, 1);
  InlineExecutor exec;
  // Force d = 0 on links by stacking particles exactly (through a still-hand grab of
  // the whole cloth onto one point would be slow; write the state directly).
  Cloth& c = const_cast<Cloth&>(sim.cloth());
  for (int r = 10; r < 20; ++r) {
    for (int col = 10; col < 30; ++col) {
      const std::size_t i = c.slot(r, col);
      c.x[i] = c.prev_x[i] = 300.0f;
      c.y[i] = c.prev_y[i] = 150.0f;
    }
  }
  for (int i = 0; i < 500; ++i) sim.substep(exec);
  EXPECT_TRUE(measure(sim.cloth()).finite);
}

TEST(Stability, StaysFiniteFor10000SubstepsWithExtremeValidSettings) {
  SimDef def = default_scene();
  def.step.timestep_ns = 100 * kMs;
  def.step.iterations = 1;
  def.step.gravity = 100.0f * 196.0f;
  def.step.damping = 0.0f;
  def.tear.enabled = false;
  def.cloth.pin = PinMode::corners;
  Simulation sim(def, 2);
  InlineExecutor exec;
  for (const auto& s : sweep(0, 0, 10'000 * kMs, 150.0f, 0.0f, 640.0f)) sim.push(s);
  for (int i = 0; i < 10000; ++i) sim.substep(exec);
  const ClothMetrics m = measure(sim.cloth());
  EXPECT_TRUE(m.finite);
  EXPECT_GE(m.bbox[0], 1.0);  // and inside the box walls
  EXPECT_LE(m.bbox[2], 639.0);
  EXPECT_LE(m.bbox[3], 479.0);
}

TEST(Sleep, StillClothSleepsAndAPointerWakesIt) {
  SimDef def = default_scene();
  def.step.sleep = true;
  def.step.sleep_delay_ns = 1000 * kMs;
  def.tear.enabled = false;
  Simulation sim(def, 2);
  InlineExecutor exec;
  int steps = 0;
  while (!sim.asleep() && steps < 20000) {
    sim.substep(exec);
    ++steps;
  }
  ASSERT_TRUE(sim.asleep()) << "a hanging cloth comes to rest";
  const std::uint64_t asleep_hash = state_hash(sim.cloth());
  for (int i = 0; i < 100; ++i) sim.substep(exec);
  EXPECT_EQ(state_hash(sim.cloth()), asleep_hash) << "a sleeping cloth does not change";
  EXPECT_EQ(sim.counters().sleeping_substeps, 100);
  PointerSample s;
  s.time_ns = sim.time_ns();
  s.x = 320.0f;
  s.y = 150.0f;
  sim.push(s);
  s.time_ns += 33 * kMs;
  s.x += 20.0f;
  sim.push(s);
  for (int i = 0; i < 5; ++i) sim.substep(exec);
  EXPECT_FALSE(sim.asleep());
  EXPECT_NE(state_hash(sim.cloth()), asleep_hash);
}

TEST(Determinism, SplitWorkGivesTheSameBitsAsOneTask) {
  // 200×200 and 181×199 are large enough for the wavefront: one task runs it over the
  // whole cloth, split executors over bands of rows with the odd link rows between bands
  // last (an odd row count leaves the last band a row longer). Small cloths take the
  // set-by-set path, split or not. All must agree bit for bit with one task.
  struct Grid {
    int columns, rows;
  };
  for (const Grid g : {Grid{200, 200}, Grid{181, 199}, Grid{81, 57}}) {
    SimDef def = default_scene();
    def.cloth.columns = g.columns;
    def.cloth.rows = g.rows;
    def.world.width = 1700;
    def.world.height = 1800;
    const float right = 5.0f * static_cast<float>(g.columns);
    auto run = [&](Executor& exec) {
      Simulation sim(def, 2);
      for (const auto& s : sweep(0, 0, 600 * kMs, 300.0f, 200.0f, 200.0f + right)) sim.push(s);
      for (const auto& s : sweep(1, 200 * kMs, 400 * kMs, 200.0f, 700.0f + right, 500.0f, PointerAction::tear)) {
        sim.push(s);
      }
      for (int i = 0; i < 60; ++i) sim.substep(exec);
      EXPECT_GT(sim.counters().tears_total, 0u) << g.columns << "x" << g.rows;
      return state_hash(sim.cloth());
    };
    InlineExecutor one;
    SplitExecutor two(2), three(3), seven(7);
    const std::uint64_t a = run(one);
    EXPECT_EQ(a, run(two)) << g.columns << "x" << g.rows;
    EXPECT_EQ(a, run(three)) << g.columns << "x" << g.rows;
    EXPECT_EQ(a, run(seven)) << g.columns << "x" << g.rows;
  }
}

// The golden hash of the canonical scripted scene. It pins the physics: any change to
// the step, its order or its arithmetic changes it. Identical in Debug, Release and the
// sanitizer build, on x86-64 and aarch64, and for every vector target this CPU runs,
// since the sim uses only exact IEEE operations in one order, no FMA contraction and no
// reassociation.
TEST(Determinism, GoldenStateHashOfTheCanonicalScene) {
  for (const SimdTarget target : available_simd_targets()) {
    SimDef def = default_scene();
    def.step.simd = target;
    Simulation sim(def, 8);
    ASSERT_EQ(sim.simd_target(), target);
    InlineExecutor exec;
    run_frames(sim, exec, scripted_timeline(), 400, [] { return 16'700'000; });
    const ClothMetrics m = measure(sim.cloth());
    EXPECT_TRUE(m.finite);
    EXPECT_GT(sim.counters().tears_total, 0u);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(state_hash(sim.cloth())));
    EXPECT_STREQ(hex, "bee39d6c04ab719a") << simd_target_name(target);
  }
}

TEST(ClothView, SnapshotHoldsOnlyLiveLinksInRowMajorOrder) {
  SimDef def = default_scene();
  Simulation sim(def, 2);
  InlineExecutor exec;
  for (const auto& s : sweep(0, 0, 300 * kMs, 150.0f, 100.0f, 560.0f, PointerAction::tear)) sim.push(s);
  for (int i = 0; i < 30; ++i) sim.substep(exec);
  ClothView view;
  capture(sim, view);
  EXPECT_EQ(view.links.size(), 2 * sim.cloth().links_alive());
  EXPECT_EQ(view.positions.size(), 2 * sim.cloth().particle_count());
  const Cloth& c = sim.cloth();
  EXPECT_EQ(view.positions[2 * (3 * 81 + 7)], c.x[c.slot(3, 7)]);
  EXPECT_EQ(view.positions[2 * (3 * 81 + 7) + 1], c.y[c.slot(3, 7)]);
}

}  // namespace
}  // namespace curtain::sim

namespace curtain::sim {
namespace {

TEST(Threads, AutoIsOneThreadBelowTheCrossoverAndEveryHardwareThreadAbove) {
  SimDef def;
  ASSERT_EQ(def.step.threads, StepDef::kAutoThreads);
  EXPECT_EQ(auto_threads(def, 8), 1) << "81x57 runs on one thread";
  def.cloth.columns = 181;
  def.cloth.rows = 181;
  EXPECT_EQ(auto_threads(def, 2), 1) << "32761 particles: the last size relaxed set by set";
  def.cloth.columns = 182;
  def.cloth.rows = 182;
  EXPECT_EQ(auto_threads(def, 2), 2);
  def.cloth.columns = 512;
  def.cloth.rows = 512;
  EXPECT_EQ(auto_threads(def, 2), 2);
  EXPECT_EQ(auto_threads(def, 0), 1) << "an unknown hardware count is taken as one";
  EXPECT_EQ(auto_threads(def, 1000), 64);
  // The floor modes derive the rows: counted as built, not as cloth.rows says.
  def.cloth.rows = 2;
  EXPECT_EQ(auto_threads(def, 2), 1);
  def.cloth.pin = PinMode::floor;
  def.world.height = 5000.0f;
  EXPECT_EQ(auto_threads(def, 2), 2) << cloth_rows(def.cloth, def.world) << " rows";
  // A count is a count.
  def.step.threads = 3;
  EXPECT_EQ(auto_threads(def, 2), 3);
  def.cloth = ClothDef{};
  EXPECT_EQ(auto_threads(def, 2), 3);
}

// Each field that lays the cloth out rebuilds it on its own; a field the step reads each
// substep (stiffness, gravity, the world's height outside the floor modes) keeps the cloth.
TEST(RebuildsCloth, EachLayoutFieldAloneRebuildsAndAStepFieldDoesNot) {
  const SimDef def = default_scene();
  EXPECT_FALSE(rebuilds_cloth(def, def));
  const std::vector<std::pair<const char*, std::function<void(SimDef&)>>> layout{
      {"columns", [](SimDef& d) { d.cloth.columns += 1; }},
      {"rows", [](SimDef& d) { d.cloth.rows += 1; }},
      {"spacing", [](SimDef& d) { d.cloth.spacing += 0.5f; }},
      {"pin", [](SimDef& d) { d.cloth.pin = PinMode::corners; }},
      {"pin_every", [](SimDef& d) { d.cloth.pin_every = 2; }},
      {"top", [](SimDef& d) { d.cloth.top += 1.0f; }},
      {"world width", [](SimDef& d) { d.world.width += 1.0f; }},
  };
  for (const auto& [name, change] : layout) {
    SimDef to = def;
    change(to);
    EXPECT_TRUE(rebuilds_cloth(def, to)) << name;
    EXPECT_TRUE(rebuilds_cloth(to, def)) << name;
  }
  const std::vector<std::pair<const char*, std::function<void(SimDef&)>>> step{
      {"stiffness", [](SimDef& d) { d.cloth.stiffness = 0.5f; }},
      {"gravity", [](SimDef& d) { d.step.gravity += 100.0f; }},
      {"world height", [](SimDef& d) { d.world.height += 10.0f; }},
      {"margin", [](SimDef& d) { d.world.margin += 1.0f; }},
  };
  for (const auto& [name, change] : step) {
    SimDef to = def;
    change(to);
    EXPECT_FALSE(rebuilds_cloth(def, to)) << name;
  }
  SimDef floor = def;
  floor.cloth.pin = PinMode::top_floor;
  SimDef stiffer = floor;
  stiffer.cloth.stiffness = 0.5f;
  EXPECT_FALSE(rebuilds_cloth(floor, stiffer)) << "a floor mode whose floor line stays put";
}

}  // namespace
}  // namespace curtain::sim
