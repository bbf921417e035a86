#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "curtain/input/one_euro.hpp"
#include "curtain/input/source_tracker.hpp"

namespace curtain::input {
namespace {

double stddev(const std::vector<float>& v) {
  double mean = 0.0;
  for (float x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double s = 0.0;
  for (float x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size()));
}

TEST(OneEuroFilter, SmoothsAStillHandsJitter) {
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  OneEuroFilter f(1.0f, 0.02f, 1.0f);
  std::vector<float> raw, filtered;
  for (int i = 0; i < 300; ++i) {
    const float x = 100.0f + noise(rng);
    raw.push_back(x);
    filtered.push_back(f.filter(x, i * 33'333'333LL));
  }
  EXPECT_LT(stddev(filtered), 0.35 * stddev(raw));
}

TEST(OneEuroFilter, FollowsAFastMoveWithLittleLag) {
  OneEuroFilter f(1.0f, 0.05f, 1.0f);
  float out = 0.0f;
  for (int i = 0; i <= 30; ++i) out = f.filter(20.0f * static_cast<float>(i), i * 33'333'333LL);  // 600 px/s
  EXPECT_GT(out, 0.9f * 600.0f);
  OneEuroFilter slow(1.0f, 0.0f, 1.0f);  // beta 0: a plain low-pass lags far behind
  for (int i = 0; i <= 30; ++i) out = slow.filter(20.0f * static_cast<float>(i), i * 33'333'333LL);
  EXPECT_LT(out, 0.9f * 600.0f);
}

TEST(OneEuroFilter, ZeroCutoffPassesThrough) {
  OneEuroFilter f(0.0f, 0.0f, 1.0f);
  EXPECT_EQ(f.filter(5.0f, 0), 5.0f);
  EXPECT_EQ(f.filter(9.0f, 1000), 9.0f);
}

struct Samples final : SourceSink {
  std::vector<sim::PointerSample> samples;
  bool sample(const sim::PointerSample& s) override {
    samples.push_back(s);
    return true;
  }
  void source_event(const SourceEvent&) override {}
};

TEST(SourceTracker, DeadZoneHoldsAStillHandAndSpeedClampLimitsJumps) {
  InputDef def;
  auto& m = def.mappings[static_cast<int>(Dialect::pointer)];
  m.x_min = 0, m.x_max = 640, m.y_min = 0, m.y_max = 480;  // world px in, for clarity
  m.filter_min_cutoff_hz = 0.0f;
  m.dead_zone_px = 2.0f;
  m.max_speed_px_s = 3000.0f;
  Samples sink;
  OscCounters counters;
  SourceTracker t(def, TrackerContext{640, 480, 1.0f, 500'000'000}, sink, counters);
  Observation o;
  o.dialect = Dialect::pointer;
  o.user = "h";
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> jitter(-0.9f, 0.9f);
  for (int i = 0; i < 60; ++i) {
    o.x = 300.0f + jitter(rng);
    o.y = 200.0f + jitter(rng);
    o.time_ns = i * 33'333'333LL;
    t.observe(o);
  }
  ASSERT_EQ(sink.samples.size(), 60u);
  for (const auto& s : sink.samples) {
    EXPECT_EQ(s.x, sink.samples[0].x);  // never moves: all jitter is inside the dead zone
    EXPECT_EQ(s.y, sink.samples[0].y);
  }
  // A 900 px jump in one sample moves at most max_speed · dt.
  o.x = 1200.0f;
  o.time_ns += 33'333'333LL;
  t.observe(o);
  EXPECT_NEAR(sink.samples.back().x - sink.samples[0].x, 3000.0f * 0.0333333f, 0.5f);
}

// One forged /righthand_pos_screen with x = 1e38 must not reach the filter: it would drive
// the speed estimate to inf, the next real sample would make the state NaN, and the hand
// would be dead for 119 of its next 121 samples, uncounted.
TEST(SourceTracker, OneForgedHugeSampleIsCountedAndTheHandStreamsOn) {
  InputDef def;
  auto& m = def.mappings[static_cast<int>(Dialect::synapse)];  // Synapse px, 0..640 x 0..480
  m.dead_zone_px = 0.0f;
  Samples sink;
  OscCounters counters;
  SourceTracker t(def, TrackerContext{640, 480, 1.0f, 500'000'000}, sink, counters);
  Observation o;
  o.dialect = Dialect::synapse;
  o.joint = "righthand";
  o.has_depth = true;
  o.z = 1500.0f;
  auto send = [&](float x, int i) {
    o.x = x;
    o.y = 240.0f;
    o.time_ns = i * 33'333'333LL;
    t.observe(o);
  };
  int i = 0;
  for (; i < 10; ++i) send(300.0f + static_cast<float>(i), i);
  ASSERT_EQ(sink.samples.size(), 10u);
  send(1e38f, i++);
  EXPECT_EQ(counters.out_of_range, 1u);
  EXPECT_EQ(sink.samples.size(), 10u) << "the forged sample reached the sim";
  for (; i < 131; ++i) send(300.0f + static_cast<float>(i % 20), i);
  EXPECT_EQ(sink.samples.size(), 130u) << "every real sample after the forged one is used";
  for (const auto& s : sink.samples) {
    ASSERT_TRUE(std::isfinite(s.x) && std::isfinite(s.y));
    EXPECT_NEAR(s.x, 310.0f, 25.0f);  // the hand stays where it is, never thrown off
  }
}

TEST(SourceTracker, FarOutsideTheMappingIsRefusedBeforeASourceExists) {
  InputDef def;
  Samples sink;
  OscCounters counters;
  SourceTracker t(def, TrackerContext{640, 480, 1.0f, 500'000'000}, sink, counters);
  Observation o;
  o.dialect = Dialect::pointer;  // normalised 0..1
  o.user = "h";
  // A world width beyond either side is refused; just inside it is a position.
  for (const auto& [x, y] : {std::pair{2.01f, 0.5f}, {-1.01f, 0.5f}, {0.5f, 2.01f}, {0.5f, -1.01f}, {-3e30f, 1e30f}}) {
    o.x = x;
    o.y = y;
    t.observe(o);
  }
  EXPECT_EQ(counters.out_of_range, 5u);
  EXPECT_EQ(t.counters().seen, 0u);
  EXPECT_TRUE(sink.samples.empty());
  o.x = 1.99f;
  o.y = -0.99f;
  t.observe(o);
  EXPECT_EQ(sink.samples.size(), 1u);
  EXPECT_EQ(counters.out_of_range, 5u);
}

// The reasons `curtain monitor` prints and the technician's window shows: one stable
// name per verdict.
TEST(SourceTracker, EveryVerdictHasItsOwnPublishedName) {
  EXPECT_STREQ(verdict_name(Verdict::accepted), "accepted");
  EXPECT_STREQ(verdict_name(Verdict::gate), "gate");
  EXPECT_STREQ(verdict_name(Verdict::no_torso), "no_torso");
  EXPECT_STREQ(verdict_name(Verdict::no_depth), "no_depth");
  EXPECT_STREQ(verdict_name(Verdict::disabled), "disabled");
  EXPECT_STREQ(verdict_name(Verdict::invalid), "invalid");
  EXPECT_STREQ(verdict_name(Verdict::out_of_range), "out_of_range");
  EXPECT_STREQ(verdict_name(Verdict::queue_full), "queue_full");
  EXPECT_STREQ(verdict_name(static_cast<Verdict>(200)), "");
}

// The refusal's edges are exact: a world width (height) past either side, to the pixel,
// is still a position; only beyond it is out of range.
TEST(SourceTracker, ExactlyAWorldBeyondEitherSideIsStillAPosition) {
  InputDef def;
  Samples sink;
  OscCounters counters;
  SourceTracker t(def, TrackerContext{640, 480, 1.0f, 500'000'000}, sink, counters);
  Observation o;
  o.dialect = Dialect::pointer;  // normalised 0..1: 2.0 is x = 1280 px, -1.0 is x = -640 px
  int user = 0;
  for (const auto& [x, y] : {std::pair{2.0f, 0.5f}, {-1.0f, 0.5f}, {0.5f, 2.0f}, {0.5f, -1.0f}}) {
    o.user = std::to_string(user++);
    o.x = x;
    o.y = y;
    t.observe(o);
  }
  EXPECT_EQ(counters.out_of_range, 0u);
  ASSERT_EQ(sink.samples.size(), 4u);
  EXPECT_FLOAT_EQ(sink.samples[0].x, 1280.0f);
  EXPECT_FLOAT_EQ(sink.samples[1].x, -640.0f);
  EXPECT_FLOAT_EQ(sink.samples[2].y, 960.0f);
  EXPECT_FLOAT_EQ(sink.samples[3].y, -480.0f);
}
TEST(OneEuroFilter, StateStaysFiniteWhateverFiniteValuesArrive) {
  OneEuroFilter f(1.0f, 0.02f, 1.0f);
  std::int64_t t = 0;
  for (float v : {0.0f, 3e38f, -3e38f, 3e38f, 1.0f, 2.0f}) {
    const float out = f.filter(v, t);
    EXPECT_TRUE(std::isfinite(out)) << "input " << v;
    t += 1'000'000;  // 1 ms: the largest speed estimate
  }
  // After the extremes it follows ordinary values again.
  float out = 0.0f;
  for (int i = 0; i < 200; ++i, t += 33'000'000) out = f.filter(5.0f, t);
  EXPECT_NEAR(out, 5.0f, 0.01f);
}

// The derivative's cutoff is d_cutoff, not min_cutoff. With a fast ramp the
// speed estimate, and so the lag, depends on d_cutoff alone when the other two are fixed.
TEST(OneEuroFilter, DerivativeCutoffChangesTheLagOfARamp) {
  auto lag_after_ramp = [](float d_cutoff) {
    OneEuroFilter f(0.5f, 0.05f, d_cutoff);
    float out = 0.0f;
    for (int i = 0; i <= 10; ++i) out = f.filter(static_cast<float>(i) * 10.0f, i * 33'333'333LL);
    return 100.0f - out;
  };
  const float slow_speed_estimate = lag_after_ramp(0.05f);
  const float fast_speed_estimate = lag_after_ramp(20.0f);
  // A quick speed estimate opens the cutoff sooner: less lag.
  EXPECT_GT(slow_speed_estimate, fast_speed_estimate + 5.0f);
}

// Two samples stamped alike (a burst in one bundle), or a stamp that went back, are taken
// as 1 ms apart: the second moves the output a small step toward it, exactly as one a
// millisecond later would, and the state stays finite, so the next sample, 33 ms after
// the second, comes out alike too.
TEST(OneEuroFilter, TwoSamplesWithTheSameStampAreTakenAsOneMillisecondApart) {
  constexpr std::int64_t kT = 5'000'000'000;
  for (const std::int64_t second_stamp : {kT, kT - 20'000'000}) {
    OneEuroFilter burst(1.0f, 0.05f, 1.0f), spaced(1.0f, 0.05f, 1.0f);
    burst.filter(100.0f, kT);
    spaced.filter(100.0f, kT);
    const float b = burst.filter(110.0f, second_stamp);
    const float s = spaced.filter(110.0f, kT + 1'000'000);
    EXPECT_FLOAT_EQ(b, s) << second_stamp;
    EXPECT_GT(b, 100.0f);
    EXPECT_LT(b, 101.0f) << "1 ms moves a 1 Hz low-pass a little, not to the new value";
    EXPECT_FLOAT_EQ(burst.filter(111.0f, second_stamp + 33'000'000), spaced.filter(111.0f, kT + 34'000'000));
  }
}

TEST(SourceTracker, ForceScaleOfMappingAndGlobalMultiply) {
  InputDef def;
  def.mappings[static_cast<int>(Dialect::pointer)].force_scale = 0.5f;
  Samples sink;
  OscCounters counters;
  SourceTracker t(def, TrackerContext{640, 480, 0.25f, 500'000'000}, sink, counters);
  Observation o;
  o.dialect = Dialect::pointer;
  o.user = "h";
  o.x = 0.5f;
  o.y = 0.5f;
  t.observe(o);
  ASSERT_EQ(sink.samples.size(), 1u);
  EXPECT_FLOAT_EQ(sink.samples[0].strength, 0.125f);
}

}  // namespace
}  // namespace curtain::input

namespace curtain::input {
namespace {

// gate = "depth" acts only inside its window. No shipped config uses it, so only this test
// would notice it inverted.
TEST(SourceTracker, TheDepthGateActsOnlyInsideItsWindow) {
  InputDef def;
  auto& m = def.mappings[static_cast<int>(Dialect::kinectv2)];
  m.gate = GateMode::depth;
  m.gate_min_m = 1.0f;
  m.gate_max_m = 2.0f;
  m.filter_min_cutoff_hz = 0.0f;
  m.dead_zone_px = 0.0f;
  Samples sink;
  OscCounters counters;
  SourceTracker t(def, TrackerContext{640, 480, 1.0f, 500'000'000}, sink, counters);
  Observation o;
  o.dialect = Dialect::kinectv2;
  o.user = "body";
  o.joint = "HandRight";
  o.has_depth = true;
  int i = 0;
  for (const float z : {0.5f, 0.99f, 1.0f, 1.5f, 2.0f, 2.01f, 3.0f}) {
    o.x = 0.1f * static_cast<float>(i);
    o.y = 0.2f;
    o.z = z;
    o.time_ns = (i++) * 33'333'333LL;
    t.observe(o);
  }
  ASSERT_EQ(sink.samples.size(), 7u) << "a closed gate still moves the marker, it just does not act";
  const sim::PointerAction expected[] = {sim::PointerAction::none,      sim::PointerAction::none,
                                         sim::PointerAction::influence, sim::PointerAction::influence,
                                         sim::PointerAction::influence, sim::PointerAction::none,
                                         sim::PointerAction::none};
  for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(sink.samples[k].action, expected[k]) << "sample " << k;
}

// The timeout rule at its edge: a silence of exactly the timeout is a re-entry, and
// expire() ends the source then, as the sim's PointerSet decides by the same
// sim::timed_out.
TEST(SourceTracker, ASilenceOfExactlyTheTimeoutIsAReentry) {
  static_assert(sim::timed_out(0, 500, 500) && !sim::timed_out(0, 499, 500));
  constexpr std::int64_t kTimeout = 500'000'000;
  Samples sink;
  OscCounters counters;
  SourceTracker t(InputDef{}, TrackerContext{640, 480, 1.0f, kTimeout}, sink, counters);
  Observation o;
  o.dialect = Dialect::pointer;
  o.user = "h";
  o.x = 0.5f;
  o.y = 0.5f;
  for (const std::int64_t at : {std::int64_t{0}, kTimeout - 1, 2 * kTimeout - 1}) {
    o.time_ns = at;
    t.observe(o);
  }
  EXPECT_EQ(t.counters().appearances, 2u);  // at 0 and at 2·timeout - 1
  t.expire(3 * kTimeout - 2);
  EXPECT_EQ(t.counters().active, 1u);
  t.expire(3 * kTimeout - 1);
  EXPECT_EQ(t.counters().active, 0u);
}

// A reload that reorders the custom tables keeps each live source on its own table: a
// source of A (timeout 10 s) silent for 200 ms after A moved to B's old place is still
// the same source, with A's timeout, as the sim (which gets A's timeout) sees it. A reload
// that removes A and a later one that brings it back give it A's timeout again.
TEST(SourceTracker, AReloadThatMovesRemovesOrBringsBackACustomTableKeepsEachSourceOnItsOwn) {
  InputDef def;
  def.custom.resize(2);
  def.custom[0].name = "a";
  def.custom[0].mapping.timeout_ns = 10'000'000'000;
  def.custom[1].name = "b";
  def.custom[1].mapping.timeout_ns = 100'000'000;
  Samples sink;
  OscCounters counters;
  const TrackerContext context{640, 480, 1.0f, 500'000'000};
  SourceTracker t(def, context, sink, counters);
  Observation o;
  o.dialect = Dialect::custom;
  o.custom = 0;
  o.user = "h";
  o.x = 0.5f;
  o.y = 0.5f;
  t.observe(o);
  std::swap(def.custom[0], def.custom[1]);
  t.configure(def, context);
  o.custom = 1;
  o.time_ns = 200'000'000;
  t.observe(o);
  EXPECT_EQ(t.counters().appearances, 1u);
  ASSERT_EQ(sink.samples.size(), 2u);
  EXPECT_EQ(sink.samples[1].timeout_ns, 10'000'000'000);

  InputDef without_a = def;
  without_a.custom.erase(without_a.custom.begin() + 1);
  t.configure(without_a, context);
  t.configure(def, context);
  o.time_ns = 400'000'000;
  t.observe(o);
  EXPECT_EQ(t.counters().appearances, 1u);
  ASSERT_EQ(sink.samples.size(), 3u);
  EXPECT_EQ(sink.samples[2].timeout_ns, 10'000'000'000);
}

}  // namespace
}  // namespace curtain::input
