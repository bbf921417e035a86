// The auto-reset rules, deterministic in sim time: reset.torn_fraction and reset.idle_s.
#include <gtest/gtest.h>

#include "curtain/app/sim_controller.hpp"
#include "curtain/config/load.hpp"
#include "tests/support/config_with.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;

config::Config config_with(const std::vector<std::string>& sets) {
  config::Config c = testing::config_with(sets);
  c.sim.step.sleep = false;
  return c;
}

// A tearing hand cutting across the curtain from t0 for `duration`, 30 Hz.
void cut(SimController& d, std::int64_t t0, std::int64_t duration, float y) {
  for (std::int64_t t = 0; t <= duration; t += 33 * kMs) {
    sim::PointerSample s;
    s.time_ns = t0 + t;
    s.x = 130.0f + 380.0f * static_cast<float>(t) / static_cast<float>(duration);
    s.y = y;
    s.action = sim::PointerAction::tear;
    d.push_sample(s);
  }
}

TEST(AutoReset, TornFractionRestartsTheCloth) {
  util::Logger log(util::LogLevel::error);
  SimController d(config_with({"reset.torn_fraction=0.01", "reset.idle_s=0"}), log, {});
  cut(d, 0, 900 * kMs, 150.0f);
  std::int64_t first_reset_at = -1;
  for (int i = 0; i < 80; ++i) {
    d.substep();
    if (first_reset_at < 0 && d.counters().resets > 0) first_reset_at = d.sim().time_ns();
    // Never more torn than the rule allows (plus one substep's cut).
    EXPECT_LT(static_cast<double>(d.sim().links_torn()), 0.01 * 9096 + 200);
  }
  EXPECT_GE(d.counters().auto_resets, 1);
  EXPECT_EQ(d.counters().resets, d.counters().auto_resets);
  EXPECT_GT(first_reset_at, 0);
}

TEST(AutoReset, IdleRestartsATornClothOnlyAfterTheLastSourceLeft) {
  util::Logger log(util::LogLevel::error);
  SimController d(config_with({"reset.torn_fraction=0", "reset.idle_s=2", "pointer.timeout_ms=200"}), log, {});
  cut(d, 0, 300 * kMs, 150.0f);  // a short cut; the hand leaves by timeout at ~0.5 s
  std::int64_t reset_at = -1;
  while (d.sim().time_ns() < 4000 * kMs) {
    d.substep();
    if (reset_at < 0 && d.counters().resets > 0) reset_at = d.sim().time_ns();
  }
  ASSERT_GT(reset_at, 0) << "a torn cloth with nobody around is restarted";
  // The hand's last sample is at 0.3 s, it times out 0.2 s later, idle for 2 s after that.
  EXPECT_GE(reset_at, 2300 * kMs);
  EXPECT_LE(reset_at, 2600 * kMs);
  EXPECT_EQ(d.counters().resets, 1) << "an intact cloth is not restarted again";
  EXPECT_EQ(d.sim().links_torn(), 0u);
}

TEST(AutoReset, AnIntactClothIsNeverRestartedForIdling) {
  util::Logger log(util::LogLevel::error);
  SimController d(config_with({"reset.idle_s=0.5"}), log, {});
  for (int i = 0; i < 300; ++i) d.substep();
  EXPECT_EQ(d.counters().resets, 0);
}

TEST(AutoReset, RulesAreOffAtZero) {
  util::Logger log(util::LogLevel::error);
  SimController d(config_with({"reset.idle_s=0", "reset.torn_fraction=0"}), log, {});
  cut(d, 0, 900 * kMs, 150.0f);
  for (int i = 0; i < 400; ++i) d.substep();
  EXPECT_GT(d.sim().links_torn(), 100u);
  EXPECT_EQ(d.counters().resets, 0);
}

TEST(ControlAtBoundaries, ResetGravityAndSetTakeEffectAtTheirStamp) {
  util::Logger log(util::LogLevel::error);
  SimController d(config_with({}), log, {});
  input::ControlRequest r;
  r.kind = input::ControlRequest::Kind::gravity;
  r.value = 0;
  r.time_ns = 150 * kMs;  // boundary 10
  d.push_control(r);
  r.kind = input::ControlRequest::Kind::set;
  r.key = "pointer.force_scale";
  r.text = "0.5";
  r.time_ns = 151 * kMs;  // boundary 11
  d.push_control(r);
  // Invalid (out of range): rejected, nothing changes. Built from a char: assigning the
  // literal "1" here trips a GCC 12 -Wrestrict false positive.
  r.key = "cloth.columns";
  r.text = std::string(1, '1');
  d.push_control(r);
  for (int i = 0; i < 10; ++i) d.substep();
  EXPECT_TRUE(d.config().sim.step.gravity_enabled);
  d.substep();
  EXPECT_FALSE(d.config().sim.step.gravity_enabled);
  EXPECT_EQ(d.config().sim.pointer.force_scale, 1.0f);
  d.substep();
  EXPECT_EQ(d.config().sim.pointer.force_scale, 0.5f);
  EXPECT_EQ(d.config().sim.cloth.columns, 81);
  EXPECT_EQ(d.counters().settings_rejected, 1);
}

TEST(ControlAtBoundaries, ASetTooLongToReadIsRejectedAndCounted) {
  util::Logger log(util::LogLevel::error);
  SimController d(config_with({}), log, {});
  input::ControlRequest r;
  r.kind = input::ControlRequest::Kind::set;
  r.key = "pointer.force_scale";
  r.text = std::string(1, '2');  // what a cut value could still read as
  r.too_long = true;
  d.push_control(r);
  d.substep();
  EXPECT_EQ(d.config().sim.pointer.force_scale, 1.0f);
  EXPECT_EQ(d.counters().settings_rejected, 1);
  EXPECT_EQ(d.counters().settings_applied, 0);
}

}  // namespace
}  // namespace curtain::app
