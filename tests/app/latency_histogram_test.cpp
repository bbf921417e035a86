#include <gtest/gtest.h>

#include "curtain/app/latency.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(LatencyHistogram, EmptyIsAllZero) {
  const LatencySummary s = LatencyHistogram().summary();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.p50_ms, 0.0);
  EXPECT_EQ(s.max_ms, 0.0);
}

TEST(LatencyHistogram, PercentilesAreWithinABucketAndTheMaxIsExact) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.add(i * 20'000);  // 0.02 .. 20 ms, uniform
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_NEAR(s.p50_ms, 10.0, 10.0 * 0.008);
  EXPECT_NEAR(s.p99_ms, 19.8, 19.8 * 0.008);
  EXPECT_EQ(s.max_ms, 20.0);
  EXPECT_LE(s.p50_ms, s.p99_ms);
  EXPECT_LE(s.p99_ms, s.max_ms);
}

TEST(LatencyHistogram, HugeAndNegativeValuesStayInRange) {
  LatencyHistogram h;
  h.add(-5);
  h.add(INT64_MAX);
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 2u);
  EXPECT_LE(s.p99_ms, s.max_ms);
  EXPECT_GE(s.p50_ms, 0.0);
}

// A sample is measured at the substep whose boundary is at or after its stamp, and at
// the first frame drawn after that substep.
TEST(LatencyTracker, ASampleIsMeasuredAtItsBoundarysSubstepAndTheNextFrame) {
  LatencyTracker t;
  t.track_frames(true);
  sim::PointerSample early, late;
  early.time_ns = 10 * kMs;
  late.time_ns = 20 * kMs;
  t.handed({early, late}, {9 * kMs, 19 * kMs});
  t.substep_starts(15 * kMs);  // applies the early one only
  t.substep_ended(16 * kMs);
  EXPECT_EQ(t.to_substep().summary().count, 1u);
  EXPECT_NEAR(t.to_substep().summary().max_ms, 7.0, 0.01);
  t.frame_drawn(18 * kMs);
  EXPECT_NEAR(t.to_frame().summary().max_ms, 9.0, 0.01);
  t.substep_starts(30 * kMs);
  t.substep_ended(31 * kMs);
  EXPECT_EQ(t.to_substep().summary().count, 2u);
  EXPECT_NEAR(t.to_substep().summary().max_ms, 12.0, 0.01);
  EXPECT_EQ(t.to_frame().summary().count, 1u) << "not drawn yet";
}

TEST(LatencyTracker, SamplesNotFromASocketAreNotMeasured) {
  LatencyTracker t;
  sim::PointerSample mouse;
  t.handed({mouse}, {-1});
  t.substep_starts(0);
  t.substep_ended(kMs);
  EXPECT_EQ(t.to_substep().summary().count, 0u);
}

}  // namespace
}  // namespace curtain::app
