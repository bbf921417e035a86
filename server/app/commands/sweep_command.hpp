#pragma once

#include <string>
#include <vector>

#include "curtain/util/logger.hpp"

namespace curtain::app {

struct SweepOptions {
  std::string config_path;
  std::vector<std::string> sets;
  std::string session;  // optional pcap replayed as the input of every run
  // The built-in scene when no session is given (sweep_scene.hpp): "settle" (no hands:
  // the cloth falls from rest and settles, a smooth motion every run can be compared on),
  // "hands" (two scripted hands push and stir it; sensitive, see docs/performance.md) or
  // "tear" (two hands pull hard enough to tear a coarse setting's cloth).
  std::string scene = "settle";
  std::vector<double> timesteps_ms = {2.5, 5, 10, 15, 20, 30};
  std::vector<int> iterations = {1, 2, 3, 5, 10, 20};
  std::vector<std::string> link_solves = {"exact"};  // sim.link_solve values to try
  std::string ladder_path;                           // optional: the front as sim.ladder (a TOML fragment)
  double seconds = 5.0;                              // sim time of every run
  std::string csv_path;                              // required
  std::string plot_path;                             // optional PNG (gnuplot)
  double budget_ms = 2.0;                            // cost budget per frame at 60 fps, for the recommendation
  double error_budget_px = 1.0;                      // error budget (RMS px), for the recommendation
  int repeats = 3;                                   // timing repeats per run (the median is reported)
  // Short horizons, s: 0 compares whole runs every 0.1 s; S > 0 cuts the run into windows
  // of S, each run restarted from the reference's state at every window start and
  // compared at its end (sweep_measure.hpp). A multiple of every h and h_ref. Not given
  // (`horizon_given` false): whole runs for the settle scene, and for a scene with hands
  // (--scene hands or tear, --session) 0.5 s windows, or the shortest whole number of
  // every h's substeps above that: whole runs with hands cannot be compared
  // (docs/performance.md).
  double horizon_s = 0.0;
  bool horizon_given = false;
};

// `curtain sweep`: measures the speed/accuracy trade over (timestep, iterations).
int run_sweep(const SweepOptions& options, util::Logger& log);

}  // namespace curtain::app
