#include <gtest/gtest.h>

#include <random>

#include "curtain/sim/fixed_step.hpp"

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

// A clock that starts after the substep (the stability tests' model) keeps its leftover
// when h changes: it is wall time not simulated yet, whatever h the next substeps have,
// so it runs at once if it holds a whole new substep and no time is made or lost.
TEST(FixedStepClock, ChangingHKeepsTheLeftoverWallTime) {
  FixedStepClock clock(10 * kMs, 100);
  EXPECT_EQ(clock.advance(25 * kMs), 2);
  EXPECT_EQ(clock.leftover_ns(), 5 * kMs);
  clock.set_timestep(4 * kMs);
  EXPECT_EQ(clock.timestep_ns(), 4 * kMs);
  EXPECT_EQ(clock.leftover_ns(), 5 * kMs) << "not moved by the new h, even past it";
  EXPECT_EQ(clock.advance(0), 1);
  EXPECT_EQ(clock.leftover_ns(), 1 * kMs);
  clock.set_timestep(20 * kMs);
  EXPECT_EQ(clock.leftover_ns(), 1 * kMs);
  EXPECT_EQ(clock.advance(18 * kMs), 0);
  EXPECT_EQ(clock.leftover_ns(), 19 * kMs);
  EXPECT_EQ(clock.advance(1 * kMs), 1);
  EXPECT_EQ(clock.leftover_ns(), 0);
  EXPECT_EQ(clock.dropped_ns(), 0) << "44 ms of wall time, 2 x 10 + 4 + 20 ms simulated";
}

// The live server's contract: the substep that starts at boundary b is due as soon as
// the wall reaches b, so after wall time t exactly floor(t / h) + 1 substeps have run.
TEST(FixedStepClockAtBoundary, EachSubstepIsDueWhenTheWallReachesItsStart) {
  FixedStepClock clock(15 * kMs, 1000, FixedStepClock::Start::at_boundary);
  EXPECT_EQ(clock.advance(0), 1) << "the substep starting at 0 is due at once";
  EXPECT_EQ(clock.leftover_ns(), 0);
  EXPECT_EQ(clock.advance(14 * kMs), 0);
  EXPECT_EQ(clock.leftover_ns(), 14 * kMs) << "the wall is 14 ms into the substep [0, 15)";
  EXPECT_EQ(clock.advance(1 * kMs), 1) << "boundary 15 ms reached";
  EXPECT_EQ(clock.advance(44 * kMs), 2) << "boundaries 30 and 45 ms reached at 59 ms";
  EXPECT_EQ(clock.leftover_ns(), 14 * kMs);
}

TEST(FixedStepClockAtBoundary, NoDriftOverRandomFrameLengthsAndNeverMoreThanHAhead) {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<std::int64_t> frame(0, 60 * kMs);
  const std::int64_t h = 15 * kMs;
  FixedStepClock clock(h, 1000, FixedStepClock::Start::at_boundary);
  std::int64_t wall = 0, substeps = 0;
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t f = i == 0 ? 0 : frame(rng);
    wall += f;
    substeps += clock.advance(f);
    // The next substep's start (substeps * h) is still ahead of the wall, the last one's is not.
    ASSERT_GT(substeps * h, wall);
    ASSERT_LE((substeps - 1) * h, wall);
    ASSERT_EQ(clock.leftover_ns(), wall - (substeps - 1) * h);
  }
  EXPECT_EQ(clock.dropped_ns(), 0);
}

TEST(FixedStepClockAtBoundary, ACapStillDropsTheExcessAndKeepsTheLead) {
  FixedStepClock clock(15 * kMs, 5, FixedStepClock::Start::at_boundary);
  EXPECT_EQ(clock.advance(10'000 * kMs), 5);  // a 10 s hitch: boundaries 0 .. 9990 ms are due
  EXPECT_EQ(clock.dropped_ns(), (667 - 5) * 15 * kMs);
  EXPECT_EQ(clock.leftover_ns(), 10 * kMs);
  EXPECT_EQ(clock.advance(16 * kMs), 1) << "the next normal frame runs normally";
  EXPECT_EQ(clock.leftover_ns(), 11 * kMs);
}

// A changed h takes the lead with it: the next substep, of the new length, is still due
// exactly when the wall reaches its start boundary.
TEST(FixedStepClockAtBoundary, ChangingHKeepsTheNextStartBoundary) {
  FixedStepClock clock(15 * kMs, 1000, FixedStepClock::Start::at_boundary);
  EXPECT_EQ(clock.advance(0), 1);        // [0, 15) runs; next boundary 15 ms
  EXPECT_EQ(clock.advance(4 * kMs), 0);  // wall 4 ms
  clock.set_timestep(5 * kMs);           // the next substep, [15, 20), is due at 15 ms
  EXPECT_EQ(clock.leftover_ns(), 0) << "the sim is more than the new h ahead";
  EXPECT_EQ(clock.advance(10 * kMs), 0);  // wall 14 ms
  EXPECT_EQ(clock.advance(1 * kMs), 1);   // wall 15 ms
  EXPECT_EQ(clock.advance(9 * kMs), 1);   // wall 24 ms: boundary 20 ms reached, 25 ms not
  clock.set_timestep(20 * kMs);           // next boundary 25 ms
  EXPECT_EQ(clock.advance(1 * kMs), 1);   // wall 25 ms
  EXPECT_EQ(clock.advance(19 * kMs), 0);  // wall 44 ms, next boundary 45 ms
  EXPECT_EQ(clock.advance(1 * kMs), 1);
}

// The live loop's protocol when h changes under a frame's substeps (the panel before
// them, or a /curtain/set applied by one of them, which runs at the new h): redeal. No
// substep then starts before the wall reaches its start boundary, and none due by the
// frame's wall time is left for the next frame. `redeal` = false is the loop before it:
// when h grows, substeps start early (a sample arriving in between would miss the
// substep a replay puts it on).
struct LoopCheck {
  int early = 0;        // substeps started before the wall reached their boundary
  int left_behind = 0;  // frames that ended with a substep due and not run
};

LoopCheck run_loop_changing_h(bool redeal) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> frame(0, 70 * kMs);
  std::uniform_int_distribution<int> h_ms(2, 40), chance(0, 9);
  FixedStepClock clock(15 * kMs, 1000, FixedStepClock::Start::at_boundary);
  std::int64_t wall = 0, boundary = 0;  // the next substep's start, in sim time
  LoopCheck check;
  for (int i = 0; i < 20000; ++i) {
    const std::int64_t f = i == 0 ? 0 : frame(rng);
    wall += f;
    int due = clock.advance(f);
    std::int64_t dealt = clock.timestep_ns();
    if (chance(rng) == 0) {  // the panel, between advance() and the substeps
      clock.set_timestep(h_ms(rng) * kMs);
      if (redeal) due = clock.redeal(dealt, due, 0);
      dealt = clock.timestep_ns();
    }
    for (int ran = 0; ran < due; ++ran) {
      if (boundary > wall) ++check.early;
      if (chance(rng) == 0) clock.set_timestep(h_ms(rng) * kMs);  // applied by this substep
      boundary += clock.timestep_ns();
      if (redeal && clock.timestep_ns() != dealt) {
        due = ran + 1 + clock.redeal(dealt, due - ran - 1, 1);
        dealt = clock.timestep_ns();
      }
    }
    if (boundary <= wall) ++check.left_behind;
  }
  EXPECT_EQ(clock.dropped_ns(), 0);
  return check;
}

TEST(FixedStepClockAtBoundary, RedealingWhenHChangesMidFrameKeepsEverySubstepOnItsBoundary) {
  const LoopCheck with = run_loop_changing_h(true);
  EXPECT_EQ(with.early, 0);
  EXPECT_EQ(with.left_behind, 0);
  const LoopCheck without = run_loop_changing_h(false);
  EXPECT_GT(without.early, 0) << "the loop before redeal started substeps early: the test can tell";
}

}  // namespace
}  // namespace curtain::sim
