// Latency, measured (docs/architecture.md, Time): from a datagram's arrival at the socket
// (the kernel's receive time) to the end of the substep that applies its samples, and,
// with a window, to the end of the first frame drawn after that substep. Only measured:
// nothing the sim does depends on it, so it cannot change a replay. The main thread's alone.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "curtain/sim/pointer.hpp"

namespace curtain::app {

// p50, p99 and max of one latency over the run, ms. count 0: nothing measured yet.
struct LatencySummary {
  std::uint64_t count = 0;
  double p50_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
};

// Counts of latencies in buckets of 1 µs up to 256 µs, then 128 buckets per power of two
// (each within 0.8 % of its values), so weeks of samples take a fixed 48 kB and a
// percentile is read in one pass. The max is kept exactly.
class LatencyHistogram {
 public:
  LatencyHistogram() : buckets_(kBuckets, 0) {}

  void add(std::int64_t ns) {
    const std::uint64_t us = static_cast<std::uint64_t>(std::max<std::int64_t>(ns, 0)) / 1000;
    ++buckets_[bucket(us)];
    ++count_;
    max_ns_ = std::max(max_ns_, std::max<std::int64_t>(ns, 0));
  }

  LatencySummary summary() const {
    LatencySummary s;
    s.count = count_;
    if (count_ == 0) return s;
    s.max_ms = static_cast<double>(max_ns_) * 1e-6;
    s.p50_ms = std::min(percentile_ms(0.50), s.max_ms);
    s.p99_ms = std::min(percentile_ms(0.99), s.max_ms);
    return s;
  }

 private:
  static constexpr std::size_t kLinear = 256;  // 1 µs buckets below this, µs
  static constexpr std::size_t kPerOctave = 128;
  static constexpr std::size_t kBuckets = kLinear + 56 * kPerOctave;  // any int64 ns in µs

  static std::size_t bucket(std::uint64_t us) {
    if (us < kLinear) return static_cast<std::size_t>(us);
    const auto shift = static_cast<std::size_t>(std::bit_width(us)) - 8;  // us >> shift is in [128, 255]
    return kLinear + (shift - 1) * kPerOctave + static_cast<std::size_t>((us >> shift) - 128);
  }
  // The middle of bucket i, µs.
  static double middle_us(std::size_t i) {
    if (i < kLinear) return static_cast<double>(i) + 0.5;
    const std::size_t shift = (i - kLinear) / kPerOctave + 1;
    const double width = static_cast<double>(std::uint64_t{1} << shift);
    const double low = static_cast<double>(((i - kLinear) % kPerOctave + 128) << shift);
    return low + width / 2;
  }
  // The value at rank ceil(q * count): the middle of its bucket.
  double percentile_ms(double q) const {
    const auto rank = static_cast<std::uint64_t>(std::max(1.0, q * static_cast<double>(count_) + 0.999999));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < buckets_.size(); ++i) {
      seen += buckets_[i];
      if (seen >= rank) return middle_us(i) * 1e-3;
    }
    return static_cast<double>(max_ns_) * 1e-6;
  }

  std::vector<std::uint64_t> buckets_;
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

// Follows each received sample from the queue to its substep and its frame. Times are
// run time (ns since the run's origin); stamps are sim time, as the sim compares them.
class LatencyTracker {
 public:
  // Samples handed to the sim, with their datagrams' receive times (one each; negative:
  // not from a socket, not measured).
  void handed(const std::vector<sim::PointerSample>& samples, const std::vector<std::int64_t>& received) {
    for (std::size_t i = 0; i < samples.size() && i < received.size(); ++i) {
      if (received[i] >= 0) pending_.push_back(Pending{samples[i].time_ns, received[i]});
    }
  }
  // The substep that starts at sim time `boundary_ns` is about to run: it applies every
  // sample stamped at or before its boundary (sim::Simulation::apply_due_samples).
  void substep_starts(std::int64_t boundary_ns) {
    const auto due = std::stable_partition(pending_.begin(), pending_.end(),
                                           [boundary_ns](const Pending& p) { return p.stamp_ns <= boundary_ns; });
    for (auto it = pending_.begin(); it != due; ++it) in_substep_.push_back(it->received_ns);
    pending_.erase(pending_.begin(), due);
  }
  // That substep ended at run time `now_ns`.
  void substep_ended(std::int64_t now_ns) {
    for (const std::int64_t received : in_substep_) {
      to_substep_.add(now_ns - received);
      if (track_frames_) unshown_.push_back(received);
    }
    in_substep_.clear();
  }
  // Whether frames are drawn (a window): without one, nothing waits for a frame.
  void track_frames(bool on) {
    track_frames_ = on;
    if (!on) unshown_.clear();
  }
  // A frame that shows every substep run so far was drawn by run time `now_ns`.
  void frame_drawn(std::int64_t now_ns) {
    for (const std::int64_t received : unshown_) to_frame_.add(now_ns - received);
    unshown_.clear();
  }

  const LatencyHistogram& to_substep() const { return to_substep_; }
  const LatencyHistogram& to_frame() const { return to_frame_; }

 private:
  struct Pending {
    std::int64_t stamp_ns;
    std::int64_t received_ns;
  };
  std::vector<Pending> pending_;          // handed to the sim, boundary not reached yet
  std::vector<std::int64_t> in_substep_;  // applied by the substep running now
  std::vector<std::int64_t> unshown_;     // applied, not drawn yet
  bool track_frames_ = false;
  LatencyHistogram to_substep_;
  LatencyHistogram to_frame_;
};

}  // namespace curtain::app
