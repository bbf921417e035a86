// pointer.profile = "smooth" (defs.hpp, InfluenceProfile) and Simulation::load_cloth_state,
// which `curtain sweep --horizon` restarts its runs with. The original profile's bits are
// pinned by the golden hashes (simulation_test.cpp, properties_test.cpp), unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "curtain/sim/executor.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/pointer.hpp"
#include "curtain/sim/simulation.hpp"
#include "tests/sim/scene.hpp"

namespace curtain::sim {
namespace {

using testing::kMs;

PointerSample sample_at(std::int64_t t, float x, float y) {
  PointerSample s;
  s.time_ns = t;
  s.x = x;
  s.y = y;
  return s;
}

// Where a smooth pointer is after `until_ns` of sim time at step h: a move of 100 px
// sampled at 0 and 40 ms.
float smooth_position(std::int64_t h, std::int64_t until_ns) {
  PointerSet set(1, h, 500 * kMs);
  set.set_profile(InfluenceProfile::smooth);
  std::vector<PointerSegment> seg;
  set.apply(sample_at(0, 0, 0));
  set.advance(0, seg);
  set.apply(sample_at(40 * kMs, 100, 0));
  for (std::int64_t t = 40 * kMs; t < until_ns; t += h) set.advance(t, seg);
  return set.tracks()[0].x;
}

TEST(SmoothProfile, ThePathInTimeDoesNotDependOnH) {
  // Original: 40 ms at h = 15 ms is round(2.67) = 3 substeps, 45 ms; smooth: 40 ms exactly.
  // 20 ms after the move started, every h that divides 20 ms has the pointer half way.
  for (std::int64_t h : {1 * kMs, 2 * kMs, 5 * kMs, 10 * kMs, 20 * kMs}) {
    EXPECT_FLOAT_EQ(smooth_position(h, 60 * kMs), 50.0f) << "h = " << h / kMs << " ms";
    EXPECT_EQ(smooth_position(h, 80 * kMs), 100.0f) << "lands exactly on the sample";
  }
  // h = 15 ms: the third substep covers 30..45 ms of a 40 ms move, and takes only its part.
  PointerSet set(1, 15 * kMs, 500 * kMs);
  set.set_profile(InfluenceProfile::smooth);
  std::vector<PointerSegment> seg;
  set.apply(sample_at(0, 0, 0));
  set.advance(0, seg);
  set.apply(sample_at(40 * kMs, 100, 0));
  std::vector<float> disp;
  for (int i = 0; i < 4; ++i) {
    set.advance((i + 1) * 15 * kMs, seg);
    disp.push_back(seg[0].disp_x);
  }
  EXPECT_FLOAT_EQ(disp[0], 37.5f);
  EXPECT_FLOAT_EQ(disp[1], 37.5f);
  EXPECT_FLOAT_EQ(disp[2], 25.0f);
  EXPECT_FLOAT_EQ(disp[3], 0.0f);
}

TEST(SmoothProfile, AChangeOfProfileEndsEveryPointer) {
  PointerSet set(2, 15 * kMs, 500 * kMs);
  set.apply(sample_at(0, 10, 10));
  EXPECT_EQ(set.active_count(), 1u);
  set.set_profile(InfluenceProfile::original);  // the same: nothing changes
  EXPECT_EQ(set.active_count(), 1u);
  set.set_profile(InfluenceProfile::smooth);
  EXPECT_EQ(set.active_count(), 0u);
}

// The pointer stage alone on a cloth at rest: a pointer moving 1 px right in this substep
// along a line 0, 10, 14.9 or 20 px above particle (row 20, column 40). Returns the x
// velocity it gives that particle (the radius is 15 px).
struct Influenced {
  float on_path, at_10px, just_inside, at_20px;
};

Influenced influence_of(InfluenceProfile profile) {
  SimDef def = testing::default_scene();
  def.pointer.profile = profile;
  Cloth cloth(def.cloth, def.world, 0.0f);
  const int row = 20;
  const std::size_t on = cloth.slot(row, 40);
  const float x0 = cloth.x[on], y0 = cloth.y[on];
  const StepConstants k = StepConstants::from(def);
  auto velocity_at = [&](float dy) {
    // The segment passes dy above particle (row, 40).
    const PointerSegment seg{x0, y0 - dy, x0 + 1.0f, y0 - dy, 1.0f, 0.0f, PointerAction::influence, 0};
    InlineExecutor executor;
    const std::vector<PointerSegment> segs{seg};
    StepOutput out;
    Cloth c = cloth;
    stages::pointers(c, StepContext{k, segs, executor}, out);
    return c.x[on] - c.prev_x[on];
  };
  return Influenced{velocity_at(0.0f), velocity_at(10.0f), velocity_at(14.9f), velocity_at(20.0f)};
}

TEST(SmoothProfile, InfluenceFallsSmoothlyToZeroAtTheRadius) {
  const Influenced original = influence_of(InfluenceProfile::original);
  EXPECT_EQ(original.on_path, 1.0f);
  EXPECT_EQ(original.at_10px, 1.0f);
  EXPECT_EQ(original.just_inside, 1.0f);  // the jump: full motion up to the radius
  EXPECT_EQ(original.at_20px, 0.0f);

  const Influenced smooth = influence_of(InfluenceProfile::smooth);
  // On the path the fraction 1 - e^(-h/τ) of the difference; (1 - d²/r²)² of that at d.
  const double follow = 1.0 - std::exp(-15.0 / (static_cast<double>(PointerDef::kSmoothFollowNs) / kMs));
  EXPECT_NEAR(smooth.on_path, follow, 1e-5);
  const double w10 = (1.0 - 100.0 / 225.0) * (1.0 - 100.0 / 225.0);
  EXPECT_NEAR(smooth.at_10px, follow * w10, 1e-5);
  EXPECT_LT(smooth.just_inside, 1e-4f);  // continuous at the radius (and flat: C¹)
  EXPECT_EQ(smooth.at_20px, 0.0f);
}

// τ is 50 ms (sim_def.hpp, PointerDef::kSmoothFollowNs: it sets the feel): the fraction on
// the path per substep is 1 - e^(-h/50 ms) to the float, at h from 0.5 to 20 ms.
TEST(SmoothProfile, TheFractionOnThePathIsThatOfA50MsTimeConstant) {
  SimDef def = testing::default_scene();
  def.pointer.profile = InfluenceProfile::smooth;
  for (const std::int64_t h : {kMs / 2, 1 * kMs, 4 * kMs, 5 * kMs, 15 * kMs, 16 * kMs, 20 * kMs}) {
    def.step.timestep_ns = h;
    const float expected = static_cast<float>(1.0 - std::exp(-static_cast<double>(h) / static_cast<double>(50 * kMs)));
    EXPECT_EQ(StepConstants::from(def).smooth_follow, expected) << "h = " << h << " ns";
  }
}

TEST(LoadClothState, AtTheSameHTheRunGoesOnBitForBit) {
  const SimDef def = testing::default_scene();
  Simulation a(def, 2), b(def, 2);
  InlineExecutor executor;
  for (const PointerSample& s : testing::sweep(0, 0, 600 * kMs, 200, 100, 500)) {
    a.push(s);
    b.push(s);
  }
  for (int i = 0; i < 20; ++i) a.substep(executor);
  for (int i = 0; i < 20; ++i) b.substep(executor);
  // b restarted from a's state: the same bits, then the same future.
  ASSERT_TRUE(b.load_cloth_state(a.cloth(), a.links_torn(), def.step.timestep_ns));
  EXPECT_EQ(state_hash(b.cloth()), state_hash(a.cloth()));
  for (int i = 0; i < 20; ++i) {
    a.substep(executor);
    b.substep(executor);
  }
  EXPECT_EQ(state_hash(b.cloth()), state_hash(a.cloth()));
}

TEST(LoadClothState, TornLinksComeWithTheState) {
  const SimDef def = testing::default_scene();
  Simulation torn(def, 1), whole(def, 1);
  InlineExecutor executor;
  for (const PointerSample& s : testing::sweep(0, 0, 300 * kMs, 150, 150, 450, PointerAction::tear)) torn.push(s);
  for (int i = 0; i < 25; ++i) {
    torn.substep(executor);
    whole.substep(executor);
  }
  ASSERT_GT(torn.links_torn(), 0u);
  ASSERT_EQ(whole.links_torn(), 0u);
  ASSERT_TRUE(whole.load_cloth_state(torn.cloth(), torn.links_torn(), def.step.timestep_ns));
  EXPECT_EQ(state_hash(whole.cloth()), state_hash(torn.cloth()));  // positions and link flags
  EXPECT_EQ(whole.links_torn(), torn.links_torn());
}

TEST(LoadClothState, VelocitiesAreRescaledToTheNewH) {
  SimDef fine = testing::default_scene();
  fine.step.timestep_ns = 5 * kMs;
  SimDef coarse = fine;
  coarse.step.timestep_ns = 20 * kMs;
  Simulation source(fine, 1), target(coarse, 1);
  InlineExecutor executor;
  for (int i = 0; i < 40; ++i) source.substep(executor);  // falling: velocities nonzero
  ASSERT_TRUE(target.load_cloth_state(source.cloth(), 0, fine.step.timestep_ns));
  const Cloth& s = source.cloth();
  const Cloth& t = target.cloth();
  const std::size_t i = s.slot(s.rows() - 1, s.columns() / 2);
  ASSERT_GT(std::fabs(s.y[i] - s.prev_y[i]), 1e-3f);
  EXPECT_EQ(t.y[i], s.y[i]);
  EXPECT_NEAR(t.y[i] - t.prev_y[i], 4.0f * (s.y[i] - s.prev_y[i]), 1e-3f);
  // Another grid is refused.
  SimDef other = fine;
  other.cloth.columns = 20;
  Simulation small(other, 1);
  EXPECT_FALSE(small.load_cloth_state(s, 0, fine.step.timestep_ns));
}

// A grid of as many particles and links but another shape is another cloth: refused, and
// the cloth it would have replaced is untouched.
TEST(LoadClothState, AGridOfTheSameSizeButAnotherShapeIsRefused) {
  SimDef wide = testing::default_scene();  // 81 x 57
  SimDef tall = wide;
  tall.cloth.columns = 57;
  tall.cloth.rows = 81;
  Simulation a(wide, 1), b(tall, 1);
  ASSERT_EQ(a.cloth().particle_count(), b.cloth().particle_count());
  ASSERT_EQ(a.cloth().link_count(), b.cloth().link_count());
  const std::uint64_t before = state_hash(b.cloth());
  EXPECT_FALSE(b.load_cloth_state(a.cloth(), 0, wide.step.timestep_ns));
  EXPECT_EQ(state_hash(b.cloth()), before);
}

// Both axes' velocities are rescaled: a hand sweeping sideways gives the cloth an x velocity.
TEST(LoadClothState, TheSidewaysVelocityIsRescaledToo) {
  SimDef fine = testing::default_scene();
  fine.step.timestep_ns = 5 * kMs;
  SimDef coarse = fine;
  coarse.step.timestep_ns = 10 * kMs;
  Simulation source(fine, 1), target(coarse, 1);
  InlineExecutor executor;
  for (const PointerSample& s : testing::sweep(0, 0, 300 * kMs, 150, 150, 450)) source.push(s);
  for (int i = 0; i < 40; ++i) source.substep(executor);
  ASSERT_TRUE(target.load_cloth_state(source.cloth(), 0, fine.step.timestep_ns));
  const Cloth& s = source.cloth();
  const Cloth& t = target.cloth();
  std::size_t moving = 0;
  for (std::size_t i = 0; i < s.particle_count(); ++i) {
    if (std::fabs(s.x[i] - s.prev_x[i]) < 1e-2f) continue;
    ++moving;
    EXPECT_EQ(t.x[i], s.x[i]);
    EXPECT_NEAR(t.x[i] - t.prev_x[i], 2.0f * (s.x[i] - s.prev_x[i]), 1e-3f) << i;
  }
  EXPECT_GT(moving, 0u) << "the hand must have moved some particles sideways";
}

// A rebuild and a restart start the count of torn links again; a change that keeps the
// cloth keeps it.
TEST(Simulation, ARebuildOrARestartClearsTheTornLinksAndARestartIsCounted) {
  const SimDef def = testing::default_scene();
  auto torn_sim = [&] {
    auto sim = std::make_unique<Simulation>(def, 1);
    InlineExecutor executor;
    for (const PointerSample& s : testing::sweep(0, 0, 300 * kMs, 150, 150, 450, PointerAction::tear)) sim->push(s);
    for (int i = 0; i < 25; ++i) sim->substep(executor);
    return sim;
  };
  auto kept = torn_sim();
  const std::uint64_t torn = kept->links_torn();
  ASSERT_GT(torn, 0u);
  SimDef stiffer = def;
  stiffer.cloth.stiffness = 0.5f;
  EXPECT_FALSE(kept->set_def(stiffer));
  EXPECT_EQ(kept->links_torn(), torn);
  SimDef wider = def;
  wider.cloth.columns += 2;
  EXPECT_TRUE(kept->set_def(wider));
  EXPECT_EQ(kept->links_torn(), 0u);
  EXPECT_EQ(kept->cloth().links_alive(), kept->cloth().link_count());

  auto restarted = torn_sim();
  EXPECT_EQ(restarted->counters().restarts, 0);
  restarted->restart();
  EXPECT_EQ(restarted->links_torn(), 0u);
  EXPECT_EQ(restarted->counters().restarts, 1);
  EXPECT_EQ(restarted->cloth().links_alive(), restarted->cloth().link_count());
}

}  // namespace
}  // namespace curtain::sim
