// `curtain sweep`'s accuracy (server/app/sweep/include/curtain/app/sweep_measure.hpp): the
// error over every particle and sample, and with --horizon the windows really restart
// from the reference, on the scripted hands and the settle scene; and the shape of its
// per-stage costs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "curtain/app/sweep_measure.hpp"
#include "curtain/app/sweep_scene.hpp"

namespace curtain::sim {
// The profile's name in ctest's (gtest would print the enum's bytes).
static void PrintTo(InfluenceProfile p, std::ostream* os) {
  *os << (p == InfluenceProfile::smooth ? "smooth" : "original");
}
}  // namespace curtain::sim

namespace curtain::testing {
namespace {

constexpr std::int64_t kMs = 1'000'000;

config::Config run_config(app::SweepSetting setting, sim::InfluenceProfile profile) {
  config::Config base;
  base.sim.pointer.profile = profile;
  return app::sweep_run_config(base, setting);
}

std::unique_ptr<app::SweepScene> hands_scene(const config::Config& config, std::int64_t duration_ns) {
  return app::make_scripted_scene(config, app::scripted_hands(config.sim, duration_ns));
}

// time_stages: wall time per simulated second, per stage (sweep_measure.hpp). Only its
// shape is asserted (no speed): a scene already at the duration has nothing to time and
// costs 0 in every stage, not 0 / 0; a run costs something finite, never below 0.
TEST(TimeStages, AScenePastTheDurationCostsZeroInEveryStage) {
  const config::Config config = run_config({5 * kMs, 3}, sim::InfluenceProfile::smooth);
  auto scene = hands_scene(config, 100 * kMs);
  const app::StageCosts c = app::time_stages(*scene, 0);
  EXPECT_EQ(scene->sim().time_ns(), 0);
  for (const double stage : {c.input, c.pointers, c.integrate, c.first_pass, c.other_passes, c.bounds}) {
    EXPECT_EQ(stage, 0.0);
  }
  EXPECT_EQ(c.total(), 0.0);
  EXPECT_EQ(c.iterations, 3);
  EXPECT_FALSE(c.tear_test_estimate().has_value()) << "0 - 0 is no measurement";
}

TEST(TimeStages, ARunCostsAFiniteAmountInEveryStageAndReachesTheDuration) {
  const config::Config config = run_config({5 * kMs, 2}, sim::InfluenceProfile::smooth);
  const std::int64_t duration = 200 * kMs;
  auto scene = hands_scene(config, duration);
  const app::StageCosts c = app::time_stages(*scene, duration);
  EXPECT_GE(scene->sim().time_ns(), duration);
  EXPECT_LT(scene->sim().time_ns(), duration + 5 * kMs) << "no substep past the one that reaches it";
  for (const double stage : {c.input, c.pointers, c.integrate, c.first_pass, c.other_passes, c.bounds}) {
    EXPECT_TRUE(std::isfinite(stage)) << stage;
    EXPECT_GE(stage, 0.0);
  }
  EXPECT_GT(c.total(), 0.0);
  EXPECT_EQ(c.iterations, 2);
}

class SweepHorizon : public ::testing::TestWithParam<sim::InfluenceProfile> {};

TEST_P(SweepHorizon, ASettingIdenticalToTheReferenceHasZeroErrorInEveryWindow) {
  const std::int64_t duration = 3000 * kMs, horizon = 300 * kMs;
  const config::Config config = run_config({5 * kMs, 3}, GetParam());
  app::RunAccuracy self;
  auto reference_scene = hands_scene(config, duration);
  const app::WindowReference reference = app::record_window_reference(*reference_scene, horizon, duration, self);
  ASSERT_EQ(reference.end_positions.size(), 10u);
  ASSERT_EQ(reference.starts.size(), 9u);

  auto scene = hands_scene(config, duration);
  const app::RunAccuracy same = app::measure_windows(*scene, reference, duration);
  ASSERT_EQ(same.window_rms_error.size(), 10u);
  for (std::size_t k = 0; k < same.window_rms_error.size(); ++k) {
    EXPECT_EQ(same.window_rms_error[k], 0.0) << "window " << k;
    EXPECT_EQ(same.window_torn_mismatch[k], 0u) << "window " << k;
  }
  EXPECT_EQ(same.rms_error, 0.0);
  EXPECT_EQ(same.worst_max_error, 0.0);
  EXPECT_TRUE(same.finite);
}

// The tearing scene as its design says (sweep_scene.hpp): the default curtain stretches but
// holds at the reference's settings and tears at a large h with one pass; the peak strain
// is over every substep, so it reaches the tear limit (tear.distance / spacing - 1) where
// links broke.
TEST(SweepTearingScene, HoldsAtTheReferenceAndTearsAtALargeStepWithOnePass) {
  auto tearing = [](app::SweepSetting setting) {
    const config::Config config = run_config(setting, sim::InfluenceProfile::original);
    auto scene = app::make_scripted_scene(config, app::scripted_tearing_hands(config.sim, app::kScriptCycleNs));
    return app::measure_tearing(*scene, app::kScriptCycleNs);
  };
  const app::TearOutcome reference = tearing({3'750'000, 50});
  EXPECT_TRUE(reference.finite);
  EXPECT_EQ(reference.links_torn, 0u);
  EXPECT_GT(reference.max_strain, 0.1) << "the hands stretch it";
  const app::TearOutcome coarse = tearing({30 * kMs, 1});
  EXPECT_TRUE(coarse.finite);
  EXPECT_GT(coarse.links_torn, 20u);
  const config::Config defaults;
  EXPECT_GE(coarse.max_strain, defaults.sim.tear.distance / defaults.sim.cloth.spacing - 1.0 - 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Profiles, SweepHorizon,
                         ::testing::Values(sim::InfluenceProfile::original, sim::InfluenceProfile::smooth),
                         [](const ::testing::TestParamInfo<sim::InfluenceProfile>& param) {
                           return param.param == sim::InfluenceProfile::smooth ? "smooth" : "original";
                         });

// A free cloth falling (the reference) against the same cloth without gravity: restarted
// from the falling one's state, positions and velocities, every window after the first
// falls behind by the same g·h²·m(m+1)/2 = 1.078 px (g = 196 px/s², m = 10 substeps of
// h = 10 ms: the velocity it restarts with, x - x_prev, is the last substep's, half a
// substep behind);
// left alone it ends g·T²/2 = 98 px behind after T = 1 s (a new cloth's previous
// positions are those of exact free fall).
TEST(SweepHorizonRestart, EveryWindowStartsFromTheReferenceState) {
  const std::int64_t duration = 1000 * kMs, horizon = 100 * kMs;
  config::Config falling = run_config({10 * kMs, 3}, sim::InfluenceProfile::original);
  falling.sim.cloth.pin = sim::PinMode::none;
  falling.sim.step.damping = 0.0f;
  config::Config floating = falling;
  floating.sim.step.gravity_enabled = false;

  app::RunAccuracy self;
  auto reference_scene = app::make_scripted_scene(falling, {});
  const app::WindowReference reference = app::record_window_reference(*reference_scene, horizon, duration, self);
  auto windowed_scene = app::make_scripted_scene(floating, {});
  const app::RunAccuracy windowed = app::measure_windows(*windowed_scene, reference, duration);
  ASSERT_EQ(windowed.window_rms_error.size(), 10u);
  // The first window starts from the new cloth, as every run does: g·S²/2 = 0.98 px.
  EXPECT_NEAR(windowed.window_rms_error[0], 0.98, 0.005);
  for (std::size_t k = 1; k < 10; ++k) EXPECT_NEAR(windowed.window_rms_error[k], 1.078, 0.005) << "window " << k;

  const std::vector<std::int64_t> end{duration};
  app::RunAccuracy unused;
  auto whole_reference_scene = app::make_scripted_scene(falling, {});
  const app::ReferenceTrajectory whole = app::record_reference(*whole_reference_scene, end, duration, unused);
  auto whole_scene = app::make_scripted_scene(floating, {});
  const app::RunAccuracy alone = app::measure_against(*whole_scene, whole, end, duration);
  EXPECT_NEAR(alone.rms_error, 98.0, 0.05);
}

// The error against the reference is over every particle and every sample time: the RMS
// of |x - x_ref| over them all and the largest, the first and the last particle counted
// like any other; with windows, each window's own RMS and max at its end.
TEST(SweepError, IsTheRmsAndTheMaxOverEveryParticleAndSample) {
  const std::int64_t duration = 200 * kMs;
  const config::Config config = run_config({10 * kMs, 3}, sim::InfluenceProfile::original);
  const std::vector<std::int64_t> times = app::sample_times(duration, 50 * kMs);
  ASSERT_EQ(times.size(), 4u);
  app::RunAccuracy self;
  auto reference_scene = app::make_scripted_scene(config, {});
  app::ReferenceTrajectory reference = app::record_reference(*reference_scene, times, duration, self);
  ASSERT_EQ(reference.positions.size(), times.size());
  const std::size_t values = reference.positions[0].size();
  ASSERT_GT(values, 4u);
  // The whole first sample 5 px off (3, 4); the last particle of the last sample 10 px off.
  for (std::size_t k = 0; k + 1 < values; k += 2) {
    reference.positions[0][k] += 3.0f;
    reference.positions[0][k + 1] += 4.0f;
  }
  reference.positions.back()[values - 2] += 6.0f;
  reference.positions.back()[values - 1] += 8.0f;
  auto scene = app::make_scripted_scene(config, {});
  const app::RunAccuracy run = app::measure_against(*scene, reference, times, duration);
  const double particles = static_cast<double>(values / 2);
  EXPECT_NEAR(run.rms_error, std::sqrt((25.0 * particles + 100.0) / (particles * 4.0)), 1e-4);
  EXPECT_NEAR(run.max_error, 10.0, 1e-4);
  EXPECT_EQ(run.worst_rms_error, run.rms_error);
  EXPECT_EQ(run.worst_max_error, run.max_error);

  const std::int64_t horizon = 50 * kMs;
  auto window_reference_scene = app::make_scripted_scene(config, {});
  app::WindowReference windows = app::record_window_reference(*window_reference_scene, horizon, duration, self);
  ASSERT_EQ(windows.end_positions.size(), 4u);
  windows.end_positions[1][0] += 3.0f;  // the first particle of window 1: 5 px off
  windows.end_positions[1][1] += 4.0f;
  auto windowed_scene = app::make_scripted_scene(config, {});
  const app::RunAccuracy windowed = app::measure_windows(*windowed_scene, windows, duration);
  ASSERT_EQ(windowed.window_rms_error.size(), 4u);
  EXPECT_EQ(windowed.window_rms_error[0], 0.0);
  EXPECT_NEAR(windowed.window_rms_error[1], 5.0 / std::sqrt(particles), 1e-4);
  EXPECT_EQ(windowed.window_rms_error[2], 0.0);
  EXPECT_NEAR(windowed.worst_max_error, 5.0, 1e-4);
  EXPECT_NEAR(windowed.max_error, 5.0 / 4.0, 1e-4) << "the mean over the windows of each one's max";
  EXPECT_NEAR(windowed.rms_error, 5.0 / std::sqrt(particles) / 4.0, 1e-4);
}

// The hands take pointer.force_scale as their strength, and in a floor pin mode the rest
// rectangle reaches the floor line, so the paths scale with it.
TEST(SweepScript, TheHandsPushWithTheForceScaleAndFitAFloorModesCloth) {
  sim::SimDef def = config::Config{}.sim;
  def.pointer.force_scale = 2.5f;
  def.cloth.pin = sim::PinMode::top_floor;
  const double height = static_cast<double>(sim::floor_line(def.world)) - def.cloth.top;
  const auto hands = app::scripted_hands(def, app::kScriptCycleNs);
  ASSERT_FALSE(hands.empty());
  for (const sim::PointerSample& s : hands) {
    if (s.kind == sim::SampleKind::end) continue;
    EXPECT_EQ(s.strength, 2.5f);
    if (s.source == 0) {
      EXPECT_NEAR(s.y, def.cloth.top + 0.45 * height, 1e-3);
    }
  }
}

// The tearing scene's documented paths: 0.2 s into each cycle hand 0 goes straight down the
// middle from 40 % of the height to the floor line (or twice the height, if nearer) and
// hand 1 across 80 % of the width at 80 % of the height, both at 1000 px/s, with the
// force scale as strength; each ends 0.3 s after it arrives; the samples are in time order.
TEST(SweepScript, TheTearingHandsFollowTheirDocumentedPaths) {
  sim::SimDef def = config::Config{}.sim;
  def.pointer.force_scale = 3.0f;
  const double w = (def.cloth.columns - 1) * static_cast<double>(def.cloth.spacing);
  const double h = (def.cloth.rows - 1) * static_cast<double>(def.cloth.spacing);
  const double left = def.world.width / 2.0 - w / 2.0, top = def.cloth.top, centre = left + w / 2.0;
  const double floor_y = std::min<double>(sim::floor_line(def.world), top + 2.0 * h);
  const auto hands = app::scripted_tearing_hands(def, app::kScriptCycleNs);
  ASSERT_FALSE(hands.empty());
  const std::int64_t down_ns = std::llround((floor_y - (top + 0.4 * h)) / 1000.0 * 1e9);
  const std::int64_t across_ns = std::llround(0.8 * w / 1000.0 * 1e9);
  std::vector<const sim::PointerSample*> moves[2], ends[2];
  std::int64_t previous = 0;
  for (const sim::PointerSample& s : hands) {
    EXPECT_GE(s.time_ns, previous) << "in time order";
    previous = s.time_ns;
    ASSERT_LT(s.source, 2u);
    (s.kind == sim::SampleKind::end ? ends : moves)[s.source].push_back(&s);
    if (s.kind == sim::SampleKind::end) continue;
    EXPECT_EQ(s.strength, 3.0f);
    EXPECT_EQ(s.action, sim::PointerAction::influence);
    if (s.source == 0) {
      EXPECT_NEAR(s.x, centre, 1e-3);
    } else {
      EXPECT_NEAR(s.y, top + 0.8 * h, 1e-3);
    }
  }
  for (const int hand : {0, 1}) {
    ASSERT_EQ(ends[hand].size(), 1u) << hand;
    ASSERT_GE(moves[hand].size(), 2u) << hand;
    EXPECT_EQ(moves[hand].front()->time_ns, 200 * kMs) << hand;
    EXPECT_EQ(moves[hand][1]->time_ns, 200 * kMs + 1'000'000'000 / 30) << "30 Hz: " << hand;
  }
  EXPECT_NEAR(moves[0].front()->y, top + 0.4 * h, 1e-3);
  EXPECT_NEAR(moves[0].back()->y, floor_y, 1e-3);
  EXPECT_EQ(moves[0].back()->time_ns, 200 * kMs + down_ns) << "arrives at 1000 px/s";
  EXPECT_EQ(ends[0].front()->time_ns, 200 * kMs + down_ns + 300 * kMs);
  EXPECT_NEAR(moves[1].front()->x, left + 0.1 * w, 1e-3);
  EXPECT_NEAR(moves[1].back()->x, left + 0.9 * w, 1e-3);
  EXPECT_EQ(moves[1].back()->time_ns, 200 * kMs + across_ns);
  EXPECT_EQ(ends[1].front()->time_ns, 200 * kMs + across_ns + 300 * kMs);
  // Halfway through its move, hand 1 is halfway across.
  const sim::PointerSample* half = moves[1][moves[1].size() / 2];
  const double f = static_cast<double>(half->time_ns - 200 * kMs) / static_cast<double>(across_ns);
  EXPECT_NEAR(half->x, left + 0.1 * w + 0.8 * w * f, 1e-3);
}

// Samples every `every` after 0 and always the end, never the end twice.
TEST(SweepSampleTimes, AreEveryIntervalAfterZeroAndTheEndOnce) {
  EXPECT_EQ(app::sample_times(100, 30), (std::vector<std::int64_t>{30, 60, 90, 100}));
  EXPECT_EQ(app::sample_times(90, 30), (std::vector<std::int64_t>{30, 60, 90}));
  EXPECT_EQ(app::sample_times(20, 30), (std::vector<std::int64_t>{20}));
}

// Whole windows only, and at least one however short the run.
TEST(SweepWindowCount, IsTheWholeWindowsAndAtLeastOne) {
  EXPECT_EQ(app::window_count(1000, 300), 3u);
  EXPECT_EQ(app::window_count(900, 300), 3u);
  EXPECT_EQ(app::window_count(899, 300), 2u);
  EXPECT_EQ(app::window_count(100, 300), 1u);
  EXPECT_EQ(app::window_count(0, 300), 1u);
}

// The tear test's cost: the first pass less the mean of the others; none for K = 1 or for
// an estimate at or below 0 (noise).
TEST(SweepStageCosts, TheTearTestIsTheFirstPassLessTheMeanOfTheOthers) {
  app::StageCosts c;
  c.iterations = 3;
  c.first_pass = 5.0;
  c.other_passes = 8.0;  // two passes of 4
  c.input = 0.25, c.pointers = 0.5, c.integrate = 1.0, c.bounds = 2.0;
  EXPECT_DOUBLE_EQ(c.total(), 16.75) << "every part";
  ASSERT_TRUE(c.tear_test_estimate().has_value());
  EXPECT_DOUBLE_EQ(*c.tear_test_estimate(), 1.0);
  c.iterations = 2;
  c.other_passes = 4.5;
  EXPECT_DOUBLE_EQ(c.tear_test_estimate().value_or(-1.0), 0.5);
  c.other_passes = 5.0;
  EXPECT_FALSE(c.tear_test_estimate().has_value()) << "0 is noise, not a cost";
  c.other_passes = 6.0;
  EXPECT_FALSE(c.tear_test_estimate().has_value());
  c.iterations = 1;
  c.other_passes = 0.0;
  EXPECT_FALSE(c.tear_test_estimate().has_value()) << "K = 1 has no other pass";
}

}  // namespace
}  // namespace curtain::testing
