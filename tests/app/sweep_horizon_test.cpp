// `curtain sweep`'s accuracy (server/app/sweep/include/curtain/app/sweep_measure.hpp): the
// error over every particle and sample, and with --horizon the windows really restart
// from the reference, on the scripted hands and the settle scene.
#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace curtain::testing
