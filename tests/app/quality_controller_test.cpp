// The rules of adaptive quality on synthetic cost traces: a model machine whose substeps
// cost a given share of the wall per level, driven through the fixed-step clock's
// arithmetic (owed substeps, the cap, dropped time), so the tests see what a visitor
// would: whether time was dropped and how often the level changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "curtain/app/quality_controller.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kSecond = 1'000'000'000;

const std::vector<config::QualityLevel> kLadder = {
    {15 * kMs, 3, sim::LinkSolve::exact},
    {20 * kMs, 2, sim::LinkSolve::exact},
    {30 * kMs, 1, sim::LinkSolve::exact},
};

// What a run on the model machine did.
struct Trace {
  std::vector<QualityChange> changes;
  std::vector<std::int64_t> change_at_ns;  // sim time of each change
  std::int64_t dropped_ns = 0;
  int most_owed = 0;
  std::vector<std::int64_t> at_level_ns = std::vector<std::int64_t>(kLadder.size(), 0);
};

// `load(level, sim_ns)`: the wall time a substep of that level takes per ns of its h. The
// loop is the live one: the wall advances by what the substeps cost plus 1 ms a frame,
// the clock owes that much sim time, at most `cap` substeps a frame run and the rest is
// dropped.
Trace run(QualityController& q, std::int64_t sim_ns, const std::function<double(int, std::int64_t)>& load,
          int cap = 5) {
  Trace t;
  std::int64_t now = 0, owed_ns = 0, elapsed = 0;
  while (now < sim_ns) {
    owed_ns += elapsed;
    const std::int64_t h = kLadder[static_cast<std::size_t>(q.level())].timestep_ns;
    int due = static_cast<int>(owed_ns / h);
    t.most_owed = std::max(t.most_owed, due);
    if (due > cap) {
      t.dropped_ns += (due - cap) * h;
      owed_ns -= (due - cap) * h;
      due = cap;
    }
    elapsed = kMs;
    for (int i = 0; i < due; ++i) {
      const auto cost = static_cast<std::int64_t>(load(q.level(), now) * static_cast<double>(h));
      q.substep_ran(cost);
      elapsed += cost;
      owed_ns -= h;
      now += h;
      t.at_level_ns[static_cast<std::size_t>(q.level())] += h;
    }
    if (const auto change = q.frame(due)) {
      t.changes.push_back(*change);
      t.change_at_ns.push_back(now);
      q.changed(change->to);
    }
  }
  return t;
}

TEST(QualityController, AnIdleMachineNeverLeavesTheFirstLevel) {
  QualityController q(kLadder, 0.8, 5.0, 5);
  const Trace t = run(q, 120 * kSecond, [](int, std::int64_t) { return 0.05; });
  EXPECT_TRUE(t.changes.empty());
  EXPECT_EQ(t.dropped_ns, 0);
  EXPECT_EQ(q.level(), 0);
}

TEST(QualityController, StepsDownBeforeTheBacklogReachesTheCap) {
  // At 10 s the first level suddenly needs 1.5x the wall (another program took the CPU);
  // the second needs 0.6x.
  QualityController q(kLadder, 0.8, 5.0, 5);
  const Trace t = run(q, 30 * kSecond, [](int level, std::int64_t now) {
    if (now < 10 * kSecond) return 0.3;
    return level == 0 ? 1.5 : 0.6;
  });
  ASSERT_FALSE(t.changes.empty());
  EXPECT_EQ(t.changes.front().from, 0);
  EXPECT_EQ(t.changes.front().to, 1);
  EXPECT_EQ(t.changes.front().why, QualityChange::Why::backlog);
  EXPECT_GE(t.change_at_ns.front(), 10 * kSecond);
  EXPECT_LT(t.change_at_ns.front(), 10 * kSecond + 200 * kMs) << "within a few frames of the overload";
  EXPECT_EQ(t.dropped_ns, 0) << "no time dropped: the cloth never moved in slow motion";
  EXPECT_LE(t.most_owed, 5);
  EXPECT_EQ(q.level(), 1);
}

TEST(QualityController, AStallOfTheHostWithCheapSubstepsIsCaughtUpNotSteppedDown) {
  // Once a second the process is not scheduled for 60 ms (a frame then owes 5
  // substeps), but the substeps themselves take 0.1 of their sim time: running them
  // catches up, and a cheaper level would not help.
  QualityController q(kLadder, 0.8, 5.0, 5);
  std::vector<QualityChange> changes;
  std::int64_t now = 0;
  while (now < 30 * kSecond) {
    const int due = now % kSecond == 0 ? 5 : 1;
    for (int i = 0; i < due; ++i) {
      q.substep_ran(kLadder[0].timestep_ns / 10);
      now += kLadder[0].timestep_ns;
    }
    if (const auto change = q.frame(due)) changes.push_back(*change);
  }
  EXPECT_TRUE(changes.empty());
}

TEST(QualityController, ASlowOverloadStepsDownOnTheMeasuredLoad) {
  // A load just over the budget owes no backlog yet: the window's load decides.
  QualityController q(kLadder, 0.8, 5.0, 5);
  const Trace t = run(q, 10 * kSecond, [](int level, std::int64_t) { return level == 0 ? 0.9 : 0.5; });
  ASSERT_EQ(t.changes.size(), 1u);
  EXPECT_EQ(t.changes[0].why, QualityChange::Why::over_budget);
  EXPECT_NEAR(t.changes[0].load, 0.9, 0.01) << "the change carries the load that caused it";
  EXPECT_EQ(t.dropped_ns, 0);
}

TEST(QualityController, StepsBackUpOnlyAfterTheDwellAndWithMargin) {
  // Overloaded for 10 s, then the machine is idle again.
  QualityController q(kLadder, 0.8, 5.0, 5);
  const Trace t = run(q, 40 * kSecond, [](int level, std::int64_t now) {
    if (now >= 10 * kSecond) return 0.1;
    return level == 0 ? 1.5 : 0.4;
  });
  ASSERT_EQ(t.changes.size(), 2u);
  EXPECT_EQ(t.changes[1].from, 1);
  EXPECT_EQ(t.changes[1].to, 0);
  EXPECT_EQ(t.changes[1].why, QualityChange::Why::fits);
  EXPECT_GE(t.change_at_ns[1] - t.change_at_ns[0], 5 * kSecond) << "the dwell";
  EXPECT_EQ(q.level(), 0);
}

TEST(QualityController, ALevelAboveThatWouldNotFitWithMarginIsNotTried) {
  // Level 0 measured at 0.9 (over the budget of 0.8); level 1 costs (2+1)/20 against
  // (3+1)/15 of it, so at 0.5 level 0 is predicted at 0.5 * 1.78 = 0.89 > 0.6 * 0.8: stay.
  QualityController q(kLadder, 0.8, 1.0, 5);
  const Trace t = run(q, 60 * kSecond, [](int level, std::int64_t) { return level == 0 ? 0.9 : 0.5; });
  ASSERT_EQ(t.changes.size(), 1u);
  EXPECT_EQ(q.level(), 1);
}

TEST(QualityController, ANoisyLoadNearTheEdgeDoesNotOscillate) {
  // Level 0 averages 0.7 of the wall (under the budget) with frames from 0.2 to 1.2; the
  // window's average and the margin keep it where it is.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.5, 0.5);
  QualityController q(kLadder, 0.8, 5.0, 5);
  const Trace t = run(q, 300 * kSecond, [&](int level, std::int64_t) { return (level == 0 ? 0.7 : 0.4) + noise(rng); });
  EXPECT_LE(t.changes.size(), 2u);
  EXPECT_EQ(t.dropped_ns, 0);
}

TEST(QualityController, AStepUpTakenBackDoublesTheDwell) {
  // Level 1 measures 0.3 (level 0 predicted 0.53 <= 0.6 * 0.9) but level 0 really needs
  // 1.5: each step up is taken back, and the tries grow further apart.
  QualityController q(kLadder, 0.9, 2.0, 5);
  const Trace t = run(q, 120 * kSecond, [](int level, std::int64_t) { return level == 0 ? 1.5 : 0.3; });
  std::vector<std::int64_t> ups;
  for (std::size_t i = 0; i < t.changes.size(); ++i) {
    if (t.changes[i].to < t.changes[i].from) ups.push_back(t.change_at_ns[i]);
  }
  ASSERT_GE(ups.size(), 3u);
  EXPECT_GT(ups[2] - ups[1], ups[1] - ups[0]) << "a level that does not fit is tried less and less often";
  EXPECT_GT(q.dwell_ns(), 2 * kSecond);
  EXPECT_LT(t.at_level_ns[0], 10 * kSecond) << "little time spent at the level that does not fit";
}

TEST(QualityController, TheCheapestLevelIsTheFloor) {
  QualityController q(kLadder, 0.8, 5.0, 5);
  const Trace t = run(q, 20 * kSecond, [](int, std::int64_t) { return 2.0; });
  EXPECT_EQ(q.level(), 2);
  EXPECT_EQ(t.changes.size(), 2u);
  EXPECT_GT(t.dropped_ns, 0) << "nothing cheaper to go to: the cap drops time as in fixed mode";
}

// The dwell's rules exactly: a step up taken back before it held for a dwell doubles it,
// up to 64 times the base; four dwells held at one level bring it back to the base; a
// level asked for beyond the ladder is its nearest end.
TEST(QualityController, TheDwellDoublesUpTo64TimesAndFourHeldDwellsForgiveIt) {
  QualityController q(kLadder, 0.8, 1.0, 5);
  EXPECT_EQ(q.dwell_ns(), kSecond);
  q.changed(1);
  q.changed(0);  // a step up
  EXPECT_EQ(q.dwell_ns(), kSecond) << "a step down alone doubles nothing";
  std::int64_t expected = kSecond;
  for (int taken_back = 1; taken_back <= 8; ++taken_back) {
    q.changed(1);  // taken back at once
    expected = std::min(expected * 2, 64 * kSecond);
    EXPECT_EQ(q.dwell_ns(), expected) << taken_back;
    q.changed(0);
  }
  q.changed(1);
  EXPECT_EQ(q.level(), 1);
  // At level 1 (h = 20 ms): just short of four dwells keeps the long dwell, four bring it back.
  const std::int64_t four_dwells = 4 * 64 * kSecond;
  for (std::int64_t t = 20 * kMs; t < four_dwells; t += 20 * kMs) q.substep_ran(0);
  EXPECT_EQ(q.dwell_ns(), 64 * kSecond);
  q.substep_ran(0);
  EXPECT_EQ(q.dwell_ns(), kSecond);
  q.changed(7);
  EXPECT_EQ(q.level(), 2);
  q.changed(-3);
  EXPECT_EQ(q.level(), 0);
}

// A backlog steps down at once when this frame's substeps cost more than the budget and it
// is at least half the cap (3 of 5); after a change, only once the backlog the level before
// left has drained; never for cheap substeps (a stall of the host, caught up).
TEST(QualityController, ABacklogOfHalfTheCapStepsDownOnTheFramesOwnLoad) {
  QualityController q(kLadder, 0.8, 1.0, 5);
  q.substep_ran(2 * 15 * kMs);
  EXPECT_FALSE(q.frame(2)) << "2 owed is under half the cap, and no full window yet";
  q.substep_ran(15 * kMs / 2);
  EXPECT_FALSE(q.frame(4)) << "cheap substeps";
  q.substep_ran(2 * 15 * kMs);
  const std::optional<QualityChange> down = q.frame(3);
  ASSERT_TRUE(down);
  EXPECT_EQ(down->from, 0);
  EXPECT_EQ(down->to, 1);
  EXPECT_DOUBLE_EQ(down->load, 2.0);
  EXPECT_EQ(down->why, QualityChange::Why::backlog);
  q.changed(1);
  q.substep_ran(2 * 20 * kMs);
  EXPECT_FALSE(q.frame(3)) << "the backlog left by level 0 has not drained";
  q.substep_ran(2 * 20 * kMs);
  EXPECT_FALSE(q.frame(2));
  q.substep_ran(2 * 20 * kMs);
  const std::optional<QualityChange> again = q.frame(3);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->to, 2);
  EXPECT_EQ(again->why, QualityChange::Why::backlog);
}

}  // namespace
}  // namespace curtain::app
