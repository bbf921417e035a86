#include <gtest/gtest.h>

#include <cmath>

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

// The percentile q of n values is the value at rank ceil(q n), counted from the smallest:
// of 1, 2, 3 and 4 ms the median is 2 ms (not 3, nor their mean), of 1, 2 and 3 ms also
// 2 ms; p99 of a hundred values is the 99th, of seventy the 70th. Below 256 µs the buckets are 1 µs wide, so
// a value reads back as the middle of its microsecond.
TEST(LatencyHistogram, APercentileIsTheValueAtItsRankAmongAFewDistinctValues) {
  auto summary_of = [](std::initializer_list<std::int64_t> us) {
    LatencyHistogram h;
    for (const std::int64_t v : us) h.add(v * 1000);
    return h.summary();
  };
  EXPECT_DOUBLE_EQ(summary_of({10, 20, 30, 40}).p50_ms, 0.0205);
  EXPECT_DOUBLE_EQ(summary_of({40, 30, 20, 10}).p50_ms, 0.0205) << "the order they came in does not matter";
  EXPECT_DOUBLE_EQ(summary_of({10, 20, 30}).p50_ms, 0.0205);
  EXPECT_DOUBLE_EQ(summary_of({10, 200}).p50_ms, 0.0105);
  EXPECT_DOUBLE_EQ(summary_of({10, 10, 10, 200}).p50_ms, 0.0105);
  EXPECT_DOUBLE_EQ(summary_of({10, 200, 200, 300}).p50_ms, 0.2005);
  EXPECT_DOUBLE_EQ(summary_of({10, 20, 30, 40}).p99_ms, 0.04) << "rank 4: the max, exactly";
  EXPECT_DOUBLE_EQ(summary_of({10, 20, 30, 40}).max_ms, 0.04);
  LatencyHistogram hundred;
  for (std::int64_t us = 1; us <= 100; ++us) hundred.add(us * 1000);
  EXPECT_DOUBLE_EQ(hundred.summary().p99_ms, 0.0995);
  EXPECT_DOUBLE_EQ(hundred.summary().p50_ms, 0.0505);
  LatencyHistogram seventy;  // 0.99 x 70 = 69.3: rank 70, not the 69 that rounding gives
  for (std::int64_t us = 1; us <= 70; ++us) seventy.add(us * 1000);
  EXPECT_DOUBLE_EQ(seventy.summary().p99_ms, 0.07);
  LatencyHistogram two_hundred;
  for (std::int64_t us = 1; us <= 200; ++us) two_hundred.add(us * 1000);
  EXPECT_DOUBLE_EQ(two_hundred.summary().p99_ms, 0.1985);
  EXPECT_DOUBLE_EQ(two_hundred.summary().p50_ms, 0.1005);
}

// Values on and beside the edges of the buckets: 1 µs wide below 256 µs, then 2 µs up to
// 512, 4 µs up to 1024, ...; each read back as the middle of its bucket (the median of
// two of it and one far larger value, so the exact max does not cap it), and that middle
// within 0.8 % of every value in the bucket.
TEST(LatencyHistogram, AValueOnABucketsEdgeFallsInTheBucketItStarts) {
  auto median_us = [](std::int64_t ns) {
    LatencyHistogram h;
    h.add(ns);
    h.add(ns);
    h.add(1'000'000'000);
    return h.summary().p50_ms * 1000.0;
  };
  EXPECT_DOUBLE_EQ(median_us(0), 0.5);
  EXPECT_DOUBLE_EQ(median_us(999), 0.5) << "ns below a whole µs";
  EXPECT_DOUBLE_EQ(median_us(1'000), 1.5);
  EXPECT_DOUBLE_EQ(median_us(255'999), 255.5);
  EXPECT_DOUBLE_EQ(median_us(256'000), 257.0);
  EXPECT_DOUBLE_EQ(median_us(257'999), 257.0);
  EXPECT_DOUBLE_EQ(median_us(258'000), 259.0);
  EXPECT_DOUBLE_EQ(median_us(511'000), 511.0);
  EXPECT_DOUBLE_EQ(median_us(512'000), 514.0);
  EXPECT_DOUBLE_EQ(median_us(1'023'000), 1022.0);
  EXPECT_DOUBLE_EQ(median_us(1'024'000), 1028.0);
  for (std::int64_t us = 256; us < 200'000; us += 97) {
    const double m = median_us(us * 1000);
    ASSERT_LE(std::abs(m - static_cast<double>(us)), 0.008 * static_cast<double>(us)) << us << " us";
  }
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

// Stamped exactly on a boundary: the substep starting there applies it (the sim applies
// every sample stamped at or before its boundary); one nanosecond later waits for the
// next one.
TEST(LatencyTracker, ASampleStampedOnABoundaryIsMeasuredAtThatBoundarysSubstep) {
  LatencyTracker t;
  sim::PointerSample on, after;
  on.time_ns = 15 * kMs;
  after.time_ns = 15 * kMs + 1;
  t.handed({on, after}, {14 * kMs, 14 * kMs});
  t.substep_starts(15 * kMs);
  t.substep_ended(17 * kMs);
  ASSERT_EQ(t.to_substep().summary().count, 1u);
  EXPECT_NEAR(t.to_substep().summary().max_ms, 3.0, 1e-9);
  t.substep_starts(30 * kMs);
  t.substep_ended(32 * kMs);
  EXPECT_EQ(t.to_substep().summary().count, 2u);
  EXPECT_NEAR(t.to_substep().summary().max_ms, 18.0, 1e-9);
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
