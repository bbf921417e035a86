// Properties a golden hash alone would only report as "the hash moved": each test states
// one, so a wrong change fails here with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "curtain/sim/simd.hpp"
#include "curtain/sim/step.hpp"
#include "tests/sim/scene.hpp"

namespace curtain::sim::testing {
namespace {

// Strain the relaxation leaves: a cloth pulled down hard by one pointer, then K passes.
double rms_strain_after(float stiffness, int iterations) {
  SimDef def = default_scene();
  def.cloth.stiffness = stiffness;
  def.step.iterations = iterations;
  def.tear.enabled = false;
  Simulation sim(def, 2);
  InlineExecutor exec;
  for (const auto& s : sweep(0, 0, 300 * kMs, 100.0f, 320.0f, 320.0f)) {
    PointerSample moving = s;
    moving.y = 100.0f + static_cast<float>(s.time_ns / kMs);  // drag down 1 px/ms
    sim.push(moving);
  }
  for (int i = 0; i < 20; ++i) sim.substep(exec);
  return measure(sim.cloth()).rms_strain;
}

TEST(Relaxation, StifferLinksLeaveLessStrainAfterTheSamePasses) {
  const double full = rms_strain_after(1.0f, 3);
  const double half = rms_strain_after(0.5f, 3);
  const double soft = rms_strain_after(0.1f, 3);
  EXPECT_LT(full, half);
  EXPECT_LT(half, soft);
  EXPECT_GT(soft, 1.5 * full) << "stiffness must matter, not just nudge the last bits";
}

TEST(Relaxation, MorePassesLeaveLessStrain) { EXPECT_LT(rms_strain_after(1.0f, 10), rms_strain_after(1.0f, 1)); }

// One relaxation pass on a single stretched link moves both ends by stiffness·error/2.
TEST(Relaxation, OnePassCorrectsExactlyTheStiffnessFractionOfTheError) {
  SimDef def;
  def.cloth.columns = 2;
  def.cloth.rows = 2;
  def.cloth.pin = PinMode::none;
  def.cloth.stiffness = 0.5f;
  def.step.iterations = 1;
  def.step.gravity_enabled = false;
  def.world.bounds = false;
  def.tear.enabled = false;
  Simulation sim(def, 1);
  Cloth& c = const_cast<Cloth&>(sim.cloth());
  // Stretch both horizontal links from 5 to 9 px: move the right column 4 px right, at
  // rest, so the vertical links stay vertical and at their rest length.
  for (int r = 0; r < 2; ++r) {
    const std::size_t right = c.slot(r, 1);
    c.x[right] += 4.0f;
    c.prev_x[right] = c.x[right];
  }
  InlineExecutor exec;
  sim.substep(exec);
  for (int r = 0; r < 2; ++r) {
    // Error 4 px, half of it corrected, split between the two ends.
    EXPECT_FLOAT_EQ(c.x[c.slot(r, 1)] - c.x[c.slot(r, 0)], 9.0f - 0.5f * 4.0f) << "row " << r;
    EXPECT_FLOAT_EQ(c.x[c.slot(r, 0)], c.rest_x[c.slot(r, 0)] + 1.0f);
  }
}

// Every array the hash claims to cover changes it.
TEST(StateHash, FlippingAnyArrayOrLinkChangesTheHash) {
  SimDef def = default_scene();
  Simulation sim(def, 1);
  const Cloth& base = sim.cloth();
  const std::uint64_t h = state_hash(base);
  auto flipped = [&](auto&& mutate) {
    Cloth c = base;
    mutate(c);
    return state_hash(c);
  };
  const std::size_t i = base.slot(30, 40);
  EXPECT_NE(h, flipped([&](Cloth& c) { c.x[i] = std::nextafter(c.x[i], 1e9f); }));
  EXPECT_NE(h, flipped([&](Cloth& c) { c.y[i] = std::nextafter(c.y[i], 1e9f); }));
  EXPECT_NE(h, flipped([&](Cloth& c) { c.prev_x[i] = std::nextafter(c.prev_x[i], 1e9f); }));
  EXPECT_NE(h, flipped([&](Cloth& c) { c.prev_y[i] = std::nextafter(c.prev_y[i], 1e9f); }));
  EXPECT_NE(h, flipped([&](Cloth& c) { c.horizontal_alive[c.horizontal_link_slot(30, 40)] = 0.0f; }));
  EXPECT_NE(h, flipped([&](Cloth& c) { c.vertical_alive[c.vertical_link_slot(30, 40)] = 0.0f; }));
  // The last particle and the last links too (a loop that stops one short would miss them).
  const std::size_t last = base.slot(base.rows() - 1, base.columns() - 1);
  EXPECT_NE(h, flipped([&](Cloth& c) { c.x[last] += 1.0f; }));
  EXPECT_NE(h, flipped([&](Cloth& c) { c.prev_y[last] += 1.0f; }));
  EXPECT_NE(h, flipped([&](Cloth& c) {
              c.horizontal_alive[c.horizontal_link_slot(base.rows() - 1, base.columns() - 2)] = 0.0f;
            }));
  EXPECT_NE(h, flipped([&](Cloth& c) {
              c.vertical_alive[c.vertical_link_slot(base.rows() - 2, base.columns() - 1)] = 0.0f;
            }));
  // Swapping two particles' positions changes it (order matters, not just the sum).
  EXPECT_NE(h, flipped([&](Cloth& c) { std::swap(c.x[i], c.x[i + 1]); }));
}

// Tearing by stretch alone: influence pointers, no tearing action, so every torn link
// broke because it grew longer than tear.distance.
Simulation stretch_scene(SimdTarget simd = SimdTarget::automatic) {
  SimDef def = default_scene();
  def.step.simd = simd;
  def.tear.distance = 9.0f;
  Simulation sim(def, 4);
  for (const auto& s : sweep(0, 0, 150 * kMs, 200.0f, 100.0f, 560.0f)) sim.push(s);  // 3,000 px/s
  for (const auto& s : sweep(1, 100 * kMs, 150 * kMs, 120.0f, 560.0f, 80.0f)) sim.push(s);
  return sim;
}

TEST(Tearing, LinksStretchedBeyondTheDistanceBreakAndOnlyThose) {
  Simulation sim = stretch_scene();
  InlineExecutor exec;
  for (int i = 0; i < 60; ++i) sim.substep(exec);
  const Cloth& c = sim.cloth();
  EXPECT_GT(sim.counters().tears_total, 20u) << "the fast drags stretch links past 9 px";
  EXPECT_EQ(sim.counters().tears_total, sim.links_torn());
  // After the drags, every live link is within the tear distance plus what one substep's
  // motion can add (the test runs before the correction).
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col + 1 < c.columns(); ++col) {
      if (c.horizontal_alive[c.horizontal_link_slot(r, col)] == 0.0f) continue;
      const std::size_t a = c.slot(r, col), b = c.slot(r, col + 1);
      ASSERT_LT(std::hypot(c.x[b] - c.x[a], c.y[b] - c.y[a]), 9.0f * 2.0f) << r << "," << col;
    }
  }
  // With a larger distance the same drags tear fewer links, and with none, none.
  SimDef looser = sim.def();
  looser.tear.distance = 20.0f;
  Simulation s2(looser, 4);
  for (const auto& s : sweep(0, 0, 150 * kMs, 200.0f, 100.0f, 560.0f)) s2.push(s);
  for (const auto& s : sweep(1, 100 * kMs, 150 * kMs, 120.0f, 560.0f, 80.0f)) s2.push(s);
  for (int i = 0; i < 60; ++i) s2.substep(exec);
  EXPECT_LT(s2.counters().tears_total, sim.counters().tears_total);
}

// The golden hash of a scene that tears by stretching (the canonical scene tears only by
// a tearing pointer, so a wrong stretch comparison could not move its hash).
TEST(Determinism, GoldenStateHashOfAStretchTearingScene) {
  for (const SimdTarget target : available_simd_targets()) {
    Simulation sim = stretch_scene(target);
    ASSERT_EQ(sim.simd_target(), target);
    InlineExecutor exec;
    for (int i = 0; i < 60; ++i) sim.substep(exec);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(state_hash(sim.cloth())));
    EXPECT_GT(sim.counters().tears_total, 0u);
    EXPECT_STREQ(hex, "cf1e013dbaaa71fa") << simd_target_name(target);
  }
}

// Sleep waits for sleep_after_s of stillness, and any motion starts the wait again.
// Returns the substep count at which the cloth fell asleep (or -1 within `cap`); a touch
// at substep `touch_at` (if >= 0) moves it a little.
std::int64_t asleep_at(std::int64_t delay_ns, std::int64_t touch_at = -1, std::int64_t cap = 40000) {
  SimDef def = default_scene();
  def.step.sleep = true;
  def.step.sleep_delay_ns = delay_ns;
  def.tear.enabled = false;
  Simulation sim(def, 2);
  InlineExecutor exec;
  while (sim.counters().substeps < cap) {
    if (sim.counters().substeps == touch_at) {
      PointerSample s;
      s.time_ns = sim.time_ns();
      s.x = 320.0f;
      s.y = 200.0f;
      sim.push(s);
      s.time_ns += def.step.timestep_ns;
      s.x += 3.0f;
      sim.push(s);
      s.time_ns += def.step.timestep_ns;
      s.kind = SampleKind::end;
      sim.push(s);
    }
    sim.substep(exec);
    if (sim.asleep()) return sim.counters().substeps;
  }
  return -1;
}

TEST(Sleep, TheClothSleepsOnlyAfterTheDelayOfStillness) {
  // h = 15 ms: 990 ms of stillness is 66 substeps, 1,980 ms is 132. The motion is the
  // same until the first falls asleep, so the second sleeps exactly 66 substeps later.
  const std::int64_t short_delay = asleep_at(990 * kMs);
  const std::int64_t long_delay = asleep_at(1980 * kMs);
  ASSERT_GT(short_delay, 66);
  EXPECT_EQ(long_delay - short_delay, 66);
}

// The delay counts the still substeps themselves: a cloth still from its first substep
// (no gravity, no hand) sleeps on the substep its delay ends, the 66th for 990 ms at
// h = 15 ms, the first for one substep's delay or none.
TEST(Sleep, AClothStillFromTheStartSleepsOnTheSubstepItsDelayEnds) {
  for (const auto& [delay_ns, substeps] :
       {std::pair{std::int64_t{0}, 1}, std::pair{15 * kMs, 1}, std::pair{990 * kMs, 66}}) {
    SimDef def = default_scene();
    def.step.sleep = true;
    def.step.sleep_delay_ns = delay_ns;
    def.step.gravity_enabled = false;
    Simulation sim(def, 2);
    InlineExecutor exec;
    for (int i = 1; i < substeps; ++i) {
      sim.substep(exec);
      ASSERT_FALSE(sim.asleep()) << "asleep after " << i << " substeps of a " << delay_ns << " ns delay";
    }
    sim.substep(exec);
    EXPECT_TRUE(sim.asleep()) << "awake after " << substeps << " substeps of a " << delay_ns << " ns delay";
  }
}

TEST(Sleep, MotionStartsTheWaitAgain) {
  const std::int64_t undisturbed = asleep_at(1980 * kMs);
  ASSERT_GT(undisturbed, 200);
  // A small touch 10 substeps before it would have slept: a whole delay must pass again
  // after the cloth is still, so it sleeps at least 132 substeps after the touch.
  const std::int64_t touched = asleep_at(1980 * kMs, undisturbed - 10);
  EXPECT_GE(touched, undisturbed - 10 + 132);
}

}  // namespace
}  // namespace curtain::sim::testing
