#pragma once

#include <string>

#include "curtain/sim/sim_def.hpp"

namespace curtain::app {

struct BenchOptions {
  int width = 256;
  int height = 256;
  int iterations = 3;
  int steps = 0;  // 0: max(10, 1300000 / links), the peers' schedule
  int threads = 1;
  int pointers = 0;  // hands moving over the cloth on a fixed schedule (influence only)
  sim::SimdTarget simd = sim::SimdTarget::automatic;  // the kernels' target (--simd)
  sim::LinkSolve link_solve = sim::LinkSolve::exact;  // --link-solve
};

// `curtain bench`: the peers' schedule (docs/architecture.md, Measuring: bench and sweep).
// Prints the CSV line on stdout and
// returns the exit code.
int run_bench(const BenchOptions& options);

// `curtain bench --list-simd`: the vector targets this CPU runs, best first, one a line.
int list_simd_targets();

}  // namespace curtain::app
