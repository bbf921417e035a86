// The One Euro filter (Casiez, Roussel & Vogel, CHI 2012): a low-pass whose cutoff rises
// with speed, so a still hand's jitter is smoothed hard while a fast move keeps up.
// Timestamps, not a fixed rate: bridges deliver at uneven intervals.
#pragma once

#include <cmath>
#include <cstdint>

namespace curtain::input {

class OneEuroFilter {
 public:
  // min_cutoff_hz = 0 disables the filter (values pass through).
  OneEuroFilter(float min_cutoff_hz = 1.0f, float beta = 0.0f, float d_cutoff_hz = 1.0f)
      : min_cutoff_(min_cutoff_hz), beta_(beta), d_cutoff_(d_cutoff_hz) {}

  // Filters `value` observed at `time_ns`.
  float filter(float value, std::int64_t time_ns) {
    if (min_cutoff_ <= 0.0f) return value;
    if (!primed_) {
      // The first derivative is 0 (the reference code's choice), not value/dt: a first
      // sample must not look like a huge jump.
      primed_ = true;
      value_ = value;
      derivative_ = 0.0f;
      last_ns_ = time_ns;
      return value;
    }
    // Two samples stamped alike (a burst) are treated as 1 ms apart.
    const float dt = std::max(1e-3f, static_cast<float>(time_ns - last_ns_) * 1e-9f);
    last_ns_ = time_ns;
    const float raw_derivative = (value - value_) / dt;
    derivative_ += alpha(d_cutoff_, dt) * (raw_derivative - derivative_);
    const float cutoff = min_cutoff_ + beta_ * std::fabs(derivative_);
    value_ += alpha(cutoff, dt) * (value - value_);
    if (!std::isfinite(value_) || !std::isfinite(derivative_)) {
      // Only reachable with inputs of ~1e38 (the tracker refuses far smaller ones), but a
      // non-finite state would reject every later sample: start afresh from this one.
      value_ = value;
      derivative_ = 0.0f;
    }
    return value_;
  }

 private:
  static float alpha(float cutoff_hz, float dt) {
    const float tau = 1.0f / (2.0f * 3.14159265f * cutoff_hz);
    return 1.0f / (1.0f + tau / dt);
  }

  float min_cutoff_, beta_, d_cutoff_;
  bool primed_ = false;
  float value_ = 0.0f;
  float derivative_ = 0.0f;
  std::int64_t last_ns_ = 0;
};

}  // namespace curtain::input
