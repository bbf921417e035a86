// The recorded timeline (replay time from capture stamps) and the rate limiter of replies
// and events: plain classes, tested without a clock.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "curtain/pcap/recorded_timeline.hpp"
#include "curtain/util/rate_limiter.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kOrigin = 1'700'000'000 * kS;

TEST(RecordedTimeline, AnOrdinaryCaptureReplaysAtItsOwnStamps) {
  pcap::RecordedTimeline t(kOrigin, 600 * kS);
  // Small steps back (a capture from two interfaces) are kept as they are.
  const std::int64_t stamps[] = {0, 15'000'000, 14'000'000, 2 * kS, 2 * kS - 500'000'000, 599 * kS};
  for (std::int64_t at : stamps) {
    EXPECT_EQ(t.place(kOrigin + at), at);
  }
  EXPECT_EQ(t.counters(), pcap::TimelineCounters{});
  EXPECT_EQ(t.latest_ns(), 599 * kS);
}

// One flipped bit in the seconds field is a jump of 2^23 s (97 days): it costs one gap.
TEST(RecordedTimeline, OneCorruptStampForwardCostsOneGapAndNoMore) {
  pcap::RecordedTimeline t(kOrigin, 600 * kS);
  EXPECT_EQ(t.place(kOrigin + 1 * kS), 1 * kS);
  const std::int64_t flipped = kOrigin + 2 * kS + (std::int64_t{1} << 23) * kS;
  EXPECT_EQ(t.place(flipped), 601 * kS);           // shortened to one max_gap
  EXPECT_EQ(t.place(kOrigin + 3 * kS), 601 * kS);  // back on the real clock: held
  EXPECT_EQ(t.place(kOrigin + 4 * kS), 602 * kS);  // and on from there
  EXPECT_EQ(t.counters().gaps_shortened, 1u);
  EXPECT_EQ(t.counters().shortened_ns, (std::int64_t{1} << 23) * kS + 1 * kS - 600 * kS);
  EXPECT_EQ(t.counters().backward_held, 1u);
}

TEST(RecordedTimeline, OneCorruptStampBackwardIsHeldAndTheReplayGoesOn) {
  pcap::RecordedTimeline t(kOrigin, 600 * kS);
  EXPECT_EQ(t.place(kOrigin + 10 * kS), 10 * kS);
  EXPECT_EQ(t.place(kOrigin - 5000 * kS), 10 * kS);  // the last stamp "goes backwards"
  EXPECT_EQ(t.counters().backward_held, 1u);
  EXPECT_EQ(t.latest_ns(), 10 * kS) << "the replay must still run to the latest time, not 0";
  // If the clock really was stepped back, time carries on from the step.
  EXPECT_EQ(t.place(kOrigin - 4999 * kS), 11 * kS);
}

TEST(RecordedTimeline, ACorruptOriginCostsAtMostOneGap) {
  pcap::RecordedTimeline far_before(0, 600 * kS);  // the marker's 8 bytes zeroed
  EXPECT_EQ(far_before.place(kOrigin), 600 * kS);
  pcap::RecordedTimeline far_after(INT64_MAX, 600 * kS);  // all ones
  EXPECT_EQ(far_after.place(kOrigin), 0);
  EXPECT_EQ(far_after.place(kOrigin + kS), kS);
}

TEST(RecordedTimeline, ExtremeStampsSaturateInsteadOfWrapping) {
  pcap::RecordedTimeline t(INT64_MIN, 600 * kS);
  EXPECT_EQ(t.place(INT64_MAX), 600 * kS);
  EXPECT_EQ(t.place(INT64_MIN), 600 * kS);
  EXPECT_EQ(t.counters().gaps_shortened, 1u);
  EXPECT_EQ(t.counters().backward_held, 1u);
  EXPECT_EQ(t.counters().shortened_ns, INT64_MAX - 600 * kS);  // the step saturated at INT64_MAX
}

TEST(RecordedTimeline, ReplayTimeSaturatesAfterMoreWeekLongGapsThanNanosecondsHold) {
  // A pcapng's 64-bit stamps can hold 16,000 gaps of a week (290 years): at the longest
  // replay.max_gap_s each adds a week, and 2^63 ns is 15,250 weeks.
  constexpr std::int64_t kWeek = 604'800 * kS;
  std::int64_t stamp = INT64_MIN;  // 16,000 weeks on from here still fit in a stamp
  pcap::RecordedTimeline t(stamp, kWeek);
  std::int64_t previous = 0;
  for (int i = 1; i <= 16'000; ++i) {
    stamp += kWeek;
    const std::int64_t now = t.place(stamp);
    ASSERT_GE(now, previous) << "wrapped at gap " << i;
    previous = now;
  }
  EXPECT_EQ(t.latest_ns(), INT64_MAX);
  EXPECT_EQ(t.counters().gaps_shortened, 0u) << "each gap is max_gap exactly, kept as it is";
}

TEST(RecordedTimeline, EveryStepStaysWithinItsBounds) {
  // Whatever the stamps, replay time moves forward by at most max_gap per datagram and
  // back by at most kMaxBackwardNs, so N datagrams cost at most N · max_gap of sim time.
  pcap::RecordedTimeline t(kOrigin, 60 * kS);
  std::uint64_t x = 88172645463325252ULL;  // xorshift: arbitrary stamps, reproducibly
  std::int64_t previous = 0;
  for (int i = 0; i < 100000; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    const std::int64_t now = t.place(static_cast<std::int64_t>(x));
    ASSERT_LE(now - previous, 60 * kS);
    ASSERT_GE(now - previous, -pcap::RecordedTimeline::kMaxBackwardNs);
    previous = now;
  }
  EXPECT_LE(t.latest_ns(), 100000 * 60 * kS);
}

TEST(RateLimiter, AllowsTheRateWithOneSecondOfBurst) {
  util::RateLimiter limit(10.0);
  int allowed = 0;
  for (int i = 0; i < 100; ++i) allowed += limit.allow(0) ? 1 : 0;
  EXPECT_EQ(allowed, 10);                 // the burst
  EXPECT_FALSE(limit.allow(50'000'000));  // half a token later
  EXPECT_TRUE(limit.allow(100'000'000));  // one token after 0.1 s
  allowed = 0;
  for (std::int64_t t = 100'000'000; t <= 10 * kS + 100'000'000; t += 1'000'000) allowed += limit.allow(t) ? 1 : 0;
  EXPECT_NEAR(allowed, 100, 1);  // 10 s at 10/s
}

TEST(RateLimiter, ZeroNeverAllowsAndANewRateKeepsTheTokensThereAre) {
  util::RateLimiter never(0.0);
  EXPECT_FALSE(never.allow(0));
  EXPECT_FALSE(never.allow(100 * kS));
  util::RateLimiter limit(100.0);
  for (int i = 0; i < 95; ++i) ASSERT_TRUE(limit.allow(0));
  limit.set_rate(3.0);  // 5 tokens left, cut to the new burst of 3
  int allowed = 0;
  for (int i = 0; i < 10; ++i) allowed += limit.allow(0) ? 1 : 0;
  EXPECT_EQ(allowed, 3);
}

}  // namespace
}  // namespace curtain::app
