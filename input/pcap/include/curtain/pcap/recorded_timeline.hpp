// Recorded stamps to replay time, with the jumps a corrupt or odd capture contains made
// harmless. Replay simulates every substep up to each datagram's time, so unbounded, one
// bad stamp (a flipped bit in the seconds field is 97 days) would cost hours of CPU, and a
// stamp far in the past could end a replay at 0 s.
//
// The rule, applied to the stamps in file order, starting from the origin:
//   - a step forward of at most max_gap, or back by at most kMaxBackwardNs, is kept as
//     it is (so an ordinary capture replays exactly: time = stamp - origin);
//   - a step forward of more than max_gap advances replay time by max_gap only;
//   - a step back of more than kMaxBackwardNs holds replay time where it was.
// Both re-anchor on the new stamp, so one corrupt stamp costs at most one max_gap, and a
// capture whose clock was stepped (NTP, a reboot) carries on from the step. Each costs at
// most max_gap of simulated time: a file of N datagrams simulates at most N · max_gap.
#pragma once

#include <algorithm>
#include <cstdint>

#include "curtain/util/seconds.hpp"

namespace curtain::pcap {

struct TimelineCounters {
  std::uint64_t gaps_shortened = 0;  // forward jumps longer than max_gap
  std::int64_t shortened_ns = 0;     // recorded time they skipped
  std::uint64_t backward_held = 0;   // jumps back by more than kMaxBackwardNs
  bool operator==(const TimelineCounters&) const = default;
};

// What a replay read from its file but did not feed to decode.
struct CaptureSkips {
  std::uint64_t other_ports = 0;  // UDP datagrams to ports not in osc.ports
  std::uint64_t packets = 0;      // fragments, IPv6, non-UDP and unreadable frames
  bool truncated = false;         // the file ended inside a record or was corrupt
};

class RecordedTimeline {
 public:
  // Captures from several interfaces or a busy host may step back by a few ms; a second
  // is far more than that and far less than any real clock step.
  static constexpr std::int64_t kMaxBackwardNs = 1'000'000'000;

  RecordedTimeline(std::int64_t origin_ns, std::int64_t max_gap_ns)
      : max_gap_ns_(std::max<std::int64_t>(max_gap_ns, 1)), anchor_ns_(origin_ns) {}

  // Replay time (ns since the origin) of the next stamp in file order.
  std::int64_t place(std::int64_t stamp_ns) {
    // The difference of two int64 stamps can overflow; saturate it instead.
    std::int64_t step = 0;
    if (__builtin_sub_overflow(stamp_ns, anchor_ns_, &step)) {
      step = stamp_ns > anchor_ns_ ? INT64_MAX : INT64_MIN;
    }
    if (step > max_gap_ns_) {
      ++counters_.gaps_shortened;
      counters_.shortened_ns = util::saturating_add(counters_.shortened_ns, step - max_gap_ns_);
      step = max_gap_ns_;
    } else if (step < -kMaxBackwardNs) {
      ++counters_.backward_held;
      step = 0;
    }
    anchor_ns_ = stamp_ns;
    now_ns_ = util::saturating_add(now_ns_, step);  // 15,250 week-long gaps would pass 2^63 ns
    latest_ns_ = std::max(latest_ns_, now_ns_);
    return now_ns_;
  }

  // The latest replay time handed out so far (0 before the first stamp).
  std::int64_t latest_ns() const { return latest_ns_; }
  const TimelineCounters& counters() const { return counters_; }

 private:
  std::int64_t max_gap_ns_;
  std::int64_t anchor_ns_;  // the last stamp seen (or the origin)
  std::int64_t now_ns_ = 0;
  std::int64_t latest_ns_ = 0;
  TimelineCounters counters_;
};

}  // namespace curtain::pcap
