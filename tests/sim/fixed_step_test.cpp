#include <gtest/gtest.h>

#include <random>

#include "server/sim/fixed_step.hpp"

namespace curtain::sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(FixedStepClock, ThousandFramesOf104MsAtH25RunExactly4160SubstepsWithNothingLeftOver) {
  FixedStepClock clock(25 * kMs, 5);
  std::int64_t substeps = 0;
  for (int frame = 0; frame < 1000; ++frame) substeps += clock.advance(104 * kMs);
  EXPECT_EQ(substeps, 4160);
  EXPECT_EQ(clock.leftover_ns(), 0);
  EXPECT_EQ(clock.dropped_ns(), 0);
}

TEST(FixedStepClock, NoDriftOverRandomFrameLengths) {
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<std::int64_t> frame(1, 60 * kMs);
  FixedStepClock clock(15 * kMs, 1000);  // a cap that never binds here
  std::int64_t total = 0, substeps = 0;
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t f = frame(rng);
    total += f;
    substeps += clock.advance(f);
    ASSERT_GE(clock.leftover_ns(), 0);
    ASSERT_LT(clock.leftover_ns(), 15 * kMs);
  }
  EXPECT_EQ(clock.dropped_ns(), 0);
  EXPECT_EQ(substeps * 15 * kMs + clock.leftover_ns(), total);  // every nanosecond accounted
}

TEST(FixedStepClock, TimeBeyondMaxSubstepsIsDroppedAndCountedNotCarried) {
  FixedStepClock clock(15 * kMs, 5);
  EXPECT_EQ(clock.advance(10'000 * kMs), 5);  // a 10 s hitch
  EXPECT_EQ(clock.dropped_ns(), (666 - 5) * 15 * kMs);
  EXPECT_EQ(clock.leftover_ns(), 10 * kMs);
  // The next normal frame runs normally: no spiral of death.
  EXPECT_EQ(clock.advance(16 * kMs), 1);
  EXPECT_EQ(clock.leftover_ns(), 11 * kMs);
}

TEST(FixedStepClock, AccountingHoldsWithCapUnderRandomStalls) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> frame(0, 200 * kMs);
  FixedStepClock clock(15 * kMs, 5);
  std::int64_t total = 0, substeps = 0;
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t f = frame(rng);
    total += f;
    const int n = clock.advance(f);
    ASSERT_LE(n, 5);
    substeps += n;
  }
  EXPECT_EQ(substeps * 15 * kMs + clock.leftover_ns() + clock.dropped_ns(), total);
}

}  // namespace
}  // namespace curtain::sim
