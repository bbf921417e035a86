// A token bucket: at most `rate` actions per second on average, with bursts of up to one
// second's worth. Time comes in as steady-clock ns, so it is testable without a clock.
#pragma once

#include <algorithm>
#include <cstdint>

namespace curtain::util {

class RateLimiter {
 public:
  explicit RateLimiter(double per_second = 0.0) { set_rate(per_second); }

  // A new rate keeps the tokens there are, up to the new burst.
  void set_rate(double per_second) {
    rate_ = std::max(0.0, per_second);
    tokens_ = std::min(tokens_ < 0 ? rate_ : tokens_, rate_);
  }

  // True (and one token spent) when an action may happen at `now_ns`.
  bool allow(std::int64_t now_ns) {
    if (last_ns_ != kNever && now_ns > last_ns_) {
      tokens_ = std::min(rate_, tokens_ + rate_ * static_cast<double>(now_ns - last_ns_) * 1e-9);
    }
    if (last_ns_ == kNever || now_ns > last_ns_) last_ns_ = now_ns;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  static constexpr std::int64_t kNever = INT64_MIN;
  double rate_ = 0.0;
  double tokens_ = -1.0;  // < 0: not set yet, the bucket starts full
  std::int64_t last_ns_ = kNever;
};

}  // namespace curtain::util
