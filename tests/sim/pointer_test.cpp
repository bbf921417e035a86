#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "curtain/sim/pointer.hpp"

namespace curtain::sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kH = 15 * kMs;

PointerSample at(std::int64_t t, float x, float y, std::uint32_t gen = 0) {
  PointerSample s;
  s.time_ns = t;
  s.x = x;
  s.y = y;
  s.generation = gen;
  return s;
}

TEST(PointerSet, FirstSampleAppearsWithoutMotion) {
  PointerSet set(4, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  ASSERT_TRUE(set.apply(at(0, 100, 50)));
  set.advance(0, seg);
  ASSERT_EQ(seg.size(), 1u);
  EXPECT_EQ(seg[0].disp_x, 0.0f);
  EXPECT_EQ(seg[0].from_x, 100.0f);
  EXPECT_EQ(seg[0].to_x, 100.0f);
}

TEST(PointerSet, MotionIsSpreadOverTheSampleIntervalAndTotalIsExact) {
  PointerSet set(4, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  set.apply(at(0, 0, 0));
  set.advance(0, seg);
  // 30 px in 45 ms = three substeps of 10 px each.
  set.apply(at(45 * kMs, 30, 0));
  float total = 0.0f;
  for (int i = 0; i < 5; ++i) {
    set.advance(kH * (i + 1), seg);
    ASSERT_EQ(seg.size(), 1u);
    total += seg[0].disp_x;
    EXPECT_FLOAT_EQ(seg[0].disp_x, i < 3 ? 10.0f : 0.0f) << "substep " << i;
  }
  EXPECT_FLOAT_EQ(total, 30.0f);
  EXPECT_EQ(set.tracks()[0].x, 30.0f);  // lands exactly on the sample
}

// A TUIO cursor held still is silent; its own longer timeout keeps it, where the set's
// 500 ms ends any other source.
TEST(PointerSet, ASampleWithItsOwnTimeoutOutlivesTheSetsTimeout) {
  PointerSet set(2, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  PointerSample held = at(0, 10, 10);
  held.timeout_ns = 10'000 * kMs;
  held.source = 0;
  PointerSample other = at(0, 50, 50);
  other.source = 1;
  set.apply(held);
  set.apply(other);
  set.advance(0, seg);
  EXPECT_EQ(set.active_count(), 2u);
  set.advance(600 * kMs, seg);
  EXPECT_EQ(set.active_count(), 1u);
  EXPECT_TRUE(set.tracks()[0].active);
  EXPECT_FALSE(set.tracks()[1].active);
  set.advance(10'000 * kMs, seg);
  EXPECT_EQ(set.active_count(), 0u) << "the backstop still ends it";
}

// After a silent hold of 3 s, a move with a spread limit of 45 ms arrives in three
// substeps instead of being stretched over 200.
TEST(PointerSet, ASpreadLimitDeliversAMoveAfterAHoldAtItsOwnPace) {
  PointerSet set(1, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  PointerSample s = at(0, 0, 0);
  s.timeout_ns = 10'000 * kMs;
  set.apply(s);
  set.advance(0, seg);
  s = at(3000 * kMs, 30, 0);
  s.timeout_ns = 10'000 * kMs;
  s.spread_limit_ns = 45 * kMs;
  set.apply(s);
  for (int i = 0; i < 4; ++i) {
    set.advance(3000 * kMs + kH * i, seg);
    ASSERT_EQ(seg.size(), 1u);
    EXPECT_FLOAT_EQ(seg[0].disp_x, i < 3 ? 10.0f : 0.0f) << "substep " << i;
  }
}

TEST(PointerSet, BurstBetweenBoundariesUsesTheTimeItReallyTook) {
  PointerSet set(2, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  set.apply(at(0, 0, 0));
  set.advance(0, seg);
  // Three samples between two boundaries; together they took 30 ms = 2 substeps.
  set.apply(at(10 * kMs, 10, 0));
  set.apply(at(20 * kMs, 20, 0));
  set.apply(at(30 * kMs, 40, 0));
  set.advance(kH, seg);
  EXPECT_FLOAT_EQ(seg[0].disp_x, 20.0f);
  set.advance(2 * kH, seg);
  EXPECT_FLOAT_EQ(seg[0].disp_x, 20.0f);
}

TEST(PointerSet, ReentryAfterTimeoutNeverThrowsTheCloth) {
  PointerSet set(2, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  set.apply(at(0, 0, 0));
  set.advance(0, seg);
  set.advance(510 * kMs, seg);  // silent beyond the timeout: ends
  EXPECT_EQ(set.active_count(), 0u);
  EXPECT_TRUE(seg.empty());
  set.apply(at(600 * kMs, 400, 300));  // far away
  set.advance(600 * kMs, seg);
  ASSERT_EQ(seg.size(), 1u);
  EXPECT_EQ(seg[0].disp_x, 0.0f);
  EXPECT_EQ(seg[0].disp_y, 0.0f);
}

TEST(PointerSet, NewGenerationInASlotIsANewSource) {
  PointerSet set(2, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  set.apply(at(0, 0, 0, 1));
  set.advance(0, seg);
  set.apply(at(30 * kMs, 200, 0, 2));  // another source took the slot
  set.advance(30 * kMs, seg);
  EXPECT_EQ(seg[0].disp_x, 0.0f);
  EXPECT_EQ(seg[0].from_x, 200.0f);
}

TEST(PointerSet, EndSampleEndsOnlyItsOwnGeneration) {
  PointerSet set(2, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  set.apply(at(0, 0, 0, 5));
  PointerSample end = at(1, 0, 0, 4);
  end.kind = SampleKind::end;
  set.apply(end);
  EXPECT_EQ(set.active_count(), 1u);
  end.generation = 5;
  set.apply(end);
  EXPECT_EQ(set.active_count(), 0u);
}

TEST(PointerSet, StrengthScalesDisplacementAndNoneIsShownButInert) {
  PointerSet set(2, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  PointerSample a = at(0, 0, 0);
  a.strength = 0.25f;
  set.apply(a);
  set.advance(0, seg);
  a = at(15 * kMs, 40, 0);
  a.strength = 0.25f;
  set.apply(a);
  set.advance(kH, seg);
  EXPECT_FLOAT_EQ(seg[0].disp_x, 10.0f);
  PointerSample b = at(15 * kMs, 5, 5);
  b.source = 1;
  b.action = PointerAction::none;
  set.apply(b);
  set.advance(2 * kH, seg);
  EXPECT_EQ(set.active_count(), 2u);
  EXPECT_EQ(seg.size(), 1u);  // the gated pointer touches nothing
}

TEST(PointerSet, OutOfRangeSourceIsRefused) {
  PointerSet set(2, kH, 500 * kMs);
  PointerSample s = at(0, 1, 1);
  s.source = 2;
  EXPECT_FALSE(set.apply(s));
}

// A move is spread over the interval rounded to the nearest whole substep (at least one),
// on both axes: 52 ms of 15 ms substeps is 3 of them, 53 ms is 4, 5 ms is 1.
TEST(PointerSet, AMoveTakesTheIntervalRoundedToTheNearestSubstepOnBothAxes) {
  for (const auto& [interval_ms, substeps] : {std::pair{52, 3}, std::pair{53, 4}, std::pair{5, 1}, std::pair{0, 1}}) {
    PointerSet set(2, kH, 500 * kMs);
    std::vector<PointerSegment> seg;
    PointerSample first = at(0, 10, 20);
    first.source = 1;
    set.apply(first);
    set.advance(0, seg);
    PointerSample next = at(interval_ms * kMs, 10.0f + 12.0f * static_cast<float>(substeps),
                            20.0f - 6.0f * static_cast<float>(substeps));
    next.source = 1;
    set.apply(next);
    for (int i = 0; i < substeps + 1; ++i) {
      set.advance(kH * (i + 1), seg);
      ASSERT_EQ(seg.size(), 1u);
      EXPECT_EQ(seg[0].source, 1u);
      EXPECT_EQ(seg[0].action, PointerAction::influence);
      EXPECT_FLOAT_EQ(seg[0].disp_x, i < substeps ? 12.0f : 0.0f) << interval_ms << " ms, substep " << i;
      EXPECT_FLOAT_EQ(seg[0].disp_y, i < substeps ? -6.0f : 0.0f) << interval_ms << " ms, substep " << i;
      EXPECT_FLOAT_EQ(seg[0].to_x - seg[0].from_x, seg[0].disp_x);
      EXPECT_FLOAT_EQ(seg[0].to_y - seg[0].from_y, seg[0].disp_y);
    }
    EXPECT_EQ(set.tracks()[1].y, 20.0f - 6.0f * static_cast<float>(substeps)) << "lands exactly on the sample";
  }
}

// An end for a slot that holds no pointer changes no count, and one out of range is refused.
TEST(PointerSet, AnEndForAnEmptyOrUnknownSlotChangesNothing) {
  PointerSet set(2, kH, 500 * kMs);
  PointerSample end = at(0, 0, 0);
  end.kind = SampleKind::end;
  EXPECT_TRUE(set.apply(end));
  EXPECT_EQ(set.active_count(), 0u);
  set.apply(at(0, 1, 1));
  EXPECT_EQ(set.active_count(), 1u);
  end.source = 2;
  EXPECT_FALSE(set.apply(end));
  EXPECT_EQ(set.active_count(), 1u);
}

// A pointer silent for the timeout ends at that boundary exactly, not one later; one that
// sent within it stays.
TEST(PointerSet, APointerEndsAtTheBoundaryItsTimeoutRunsOut) {
  PointerSet set(2, kH, 60 * kMs);
  std::vector<PointerSegment> seg;
  set.apply(at(0, 0, 0));
  set.advance(45 * kMs, seg);
  EXPECT_EQ(seg.size(), 1u);
  set.advance(59 * kMs, seg);
  EXPECT_EQ(set.active_count(), 1u);
  set.advance(60 * kMs, seg);
  EXPECT_TRUE(seg.empty());
  EXPECT_EQ(set.active_count(), 0u);
  EXPECT_FALSE(set.tracks()[0].active);
}

// A new capacity ends every pointer; each re-enters at its next sample without motion.
TEST(PointerSet, ANewCapacityEndsEveryPointer) {
  PointerSet set(2, kH, 500 * kMs);
  std::vector<PointerSegment> seg;
  set.apply(at(0, 0, 0));
  set.set_capacity(3);
  EXPECT_EQ(set.capacity(), 3u);
  EXPECT_EQ(set.active_count(), 0u);
  EXPECT_FALSE(set.tracks()[0].active);
  set.apply(at(15 * kMs, 90, 0));
  set.advance(15 * kMs, seg);
  ASSERT_EQ(seg.size(), 1u);
  EXPECT_EQ(seg[0].disp_x, 0.0f) << "re-entered, not moved from 0";
  EXPECT_EQ(seg[0].from_x, 90.0f);
}

}  // namespace
}  // namespace curtain::sim
