// What `curtain sweep` hands back: the CSV, the Pareto front, the recommendation and the
// gnuplot PNG of error against cost.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "curtain/app/sweep_measure.hpp"
#include "curtain/app/sweep_scene.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

struct SweepResult {
  SweepSetting setting;
  double cost_ns_per_sim_s = 0.0;  // median over the timing repeats
  RunAccuracy accuracy;
  double horizon_s = 0.0;   // the windows' length; 0: whole runs
  std::size_t windows = 1;  // how many windows the error is over
  StageCosts stages;        // one more run, each part of every substep timed
};

// The CSV's header line, the contract's columns in their order. With a horizon,
// rms_error, max_error and torn_mismatch are the mean window's and worst_* the worst
// window's; without one, both are the whole run's. The stage columns are wall ns per
// simulated second of one run timed part by part (StageCosts; relax includes the tear
// test, tear_test is its estimate); asleep_fraction is of the substeps of a run with the
// config's sim.sleep. A stage field is never negative or NaN: it is empty when not
// measured (tear_test for K = 1 or below the timing noise, asleep_fraction with sim.sleep
// off); link_solve is exact or approximate.
inline constexpr const char* kSweepCsvHeader =
    "timestep_ms,iterations,substeps_per_s,cost_ns_per_sim_s,rms_error,max_error,max_strain,rms_strain,"
    "links_torn,torn_mismatch,finite,horizon_s,windows,worst_rms_error,worst_max_error,worst_torn_mismatch,"
    "input_ns,pointers_ns,integrate_ns,relax_ns,tear_test_ns,bounds_ns,asleep_fraction,link_solve";

// The header and one row per result; `finite` is written as true/false. Returns false with
// `error` set when the file cannot be written.
bool write_sweep_csv(const std::string& path, const std::vector<SweepResult>& results, std::string& error);

// Indices of the finite runs that no other finite run beats in both cost and RMS error
// (lower or equal in both, lower in one), ordered by cost.
std::vector<std::size_t> pareto_front(const std::vector<SweepResult>& results);

// "h=5 ms K=3" style label and the plot's "(5,3)".
std::string setting_label(const SweepSetting& setting);

// Where the time of each front run goes, per part of the substep, as a table for stdout:
// what turning off tearing (the tear test) or bounds would save. A part not measured is
// "-" (the sleep share "off"), and a line under the table says why.
std::string stage_table(const std::vector<SweepResult>& results);

// The config's catch-up: sim.max_substeps substeps of its h a frame. A recommended h
// keeps as much time (sim.max_substeps raised to match), so a frame that took as long as
// one did before drops no time at the smaller h either. 0: no max_substeps line.
struct CatchUp {
  int max_substeps = 0;
  std::int64_t timestep_ns = 0;
};

// The setting as config lines ready to paste ("sim.timestep_ms = 10", "sim.iterations =
// 10", and "sim.max_substeps = N" when the catch-up needs more than the config has),
// each on its own line after `indent`.
std::string config_lines(const SweepSetting& setting, const CatchUp& catch_up, const std::string& indent);

// The human-readable recommendation: the cheapest finite run with RMS error under
// `error_budget_px`, and the most accurate finite run whose cost per simulated second fits
// `budget_ms` per frame at 60 fps (cost <= budget_ms · 60 ms per sim second), each with
// its config lines. A "none" says why and what to change.
std::string recommendation(const std::vector<SweepResult>& results, double error_budget_px, double budget_ms,
                           const CatchUp& catch_up = {});

// The numbers the plot labels a log axis from `lo` to `hi` with: 1, 2 and 5 of every
// decade in the range (gnuplot's log axis labels only decades, and a range within one
// decade would have no number on it). Empty without a positive, finite range.
std::vector<double> log_axis_labels(double lo, double hi);

// The least share of the level above's cost a level must save: a step down costs the
// visitor accuracy and the controller a window, so it must save more than a shared host's
// timing noise (front runs a few % apart swap places from one sweep to the next).
inline constexpr double kLadderMinSaving = 0.10;

// `curtain sweep --ladder F`: the levels of sim.ladder, as indices into `results`. Level 0
// is the most accurate front run whose cost fits `budget_ms` per 60 fps frame (the cheapest
// when none does); the levels below it are the cheaper front runs, most accurate first,
// each saving at least kLadderMinSaving of the level above's cost (a run that saves less is
// left out), at most config::QualityDef::kMaxLevels (the first ones and the cheapest).
// Empty when no run was finite.
std::vector<std::size_t> ladder_levels(const std::vector<SweepResult>& results, double budget_ms);

// What a visitor loses at one level of the ladder, measured after the sweep.
struct LevelCost {
  // Against level 0 instead of the reference, on the sweep's scene and horizons: every
  // window restarted from level 0's state, compared with level 0 at its end (whole runs
  // without a horizon). Level 0's own is all zero.
  RunAccuracy against_level0;
  TearOutcome tearing;  // a whole run of the tearing scene
};

// The measurements the fragment's comments give beside the sweep's own.
struct LadderCosts {
  std::vector<LevelCost> levels;  // one per ladder_levels index, in order
  std::string tearing_scene;      // what the tearing scene is, for the comment
  SweepSetting reference;         // the sweep's reference, also run on the tearing scene
  TearOutcome reference_tearing;
};

// The ladder as a commented TOML fragment to paste or load. The comments name what it was
// measured on (`measured_on`: the cloth, the scene, the machine) and give, per level, its
// cost per simulated second, its error against the reference and against level 0, and its
// peak strain and torn links on the tearing scene; a level that tears more than level 0 is
// marked, and a sentence under the levels says which do and what to do about it; the front
// runs left out for saving too little are named. Empty when `levels` is.
std::string ladder_fragment(const std::vector<SweepResult>& results, const std::vector<std::size_t>& levels,
                            const LadderCosts& costs, const std::string& measured_on);

enum class PlotOutcome { written, no_gnuplot, failed };

// Writes error (RMS) against cost on log axes, every run labelled "(h,K)", the Pareto
// front marked and joined, and dashed lines at the two budgets. Runs gnuplot on a
// temporary data file and script (pngcairo when this gnuplot has it, else png). `title`
// goes on top of the plot. no_gnuplot and failed set `error`.
PlotOutcome plot_sweep(const std::string& png_path, const std::vector<SweepResult>& results, const std::string& title,
                       double cost_budget_ms_per_s, double error_budget_px, util::Logger& log, std::string& error);

}  // namespace curtain::app
