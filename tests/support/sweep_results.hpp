// Hand-made sweep results for the report's tests: a setting, its cost and its accuracy,
// with no run behind them.
#pragma once

#include <cmath>
#include <cstdint>

#include "curtain/app/sweep_report.hpp"

namespace curtain::testing {

// The run of h = `h_ms` and K = `k` that cost `cost_ms` per simulated second, with an RMS
// error of `rms` (its maximum twice that).
inline app::SweepResult sweep_result(double h_ms, int k, double cost_ms, double rms, bool finite = true) {
  app::SweepResult r;
  r.setting.timestep_ns = static_cast<std::int64_t>(std::llround(h_ms * 1e6));
  r.setting.iterations = k;
  r.cost_ns_per_sim_s = cost_ms * 1e6;
  r.accuracy.rms_error = rms;
  r.accuracy.max_error = 2 * rms;
  r.accuracy.finite = finite;
  return r;
}

}  // namespace curtain::testing
