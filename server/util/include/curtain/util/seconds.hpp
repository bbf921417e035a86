// Seconds from the command line as the int64 nanoseconds every clock in curtain counts.
// 2^63 ns is 292 years, so `seconds * 1e9` overflows long before a double runs out (and
// the cast is then undefined: `--timeout-s 1e300` gave up at once). The command line
// refuses more than kMaxSeconds (main.cpp), and seconds_to_ns saturates whatever else
// reaches it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace curtain::util {

// The longest time any option takes: about 31.7 years, 1e18 ns, which leaves room to add
// it to any clock reading or sim time within int64.
inline constexpr double kMaxSeconds = 1e9;

// `seconds` in ns, rounded, within [0, kMaxSeconds]; NaN is 0.
inline std::int64_t seconds_to_ns(double seconds) {
  if (!(seconds > 0.0)) return 0;
  return static_cast<std::int64_t>(std::llround(std::min(seconds, kMaxSeconds) * 1e9));
}

// a + b, held at INT64_MAX instead of wrapping.
inline std::int64_t saturating_add(std::int64_t a, std::int64_t b) {
  std::int64_t out = 0;
  return __builtin_add_overflow(a, b, &out) ? (b > 0 ? INT64_MAX : INT64_MIN) : out;
}

}  // namespace curtain::util
