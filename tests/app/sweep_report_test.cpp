// The sweep's report on hand-made results, in process: the stage table and the CSV never
// show a negative or NaN cost (a part not measured is marked, and why is said), and a
// recommendation comes with the config lines to paste; the ladder's levels and what each
// costs a visitor, as the --ladder fragment says them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "curtain/app/sweep_report.hpp"
#include "curtain/config/load.hpp"
#include "tests/support/process.hpp"
#include "tests/support/sweep_results.hpp"

namespace curtain::testing {
namespace {

using app::StageCosts;
using app::SweepResult;

// A result whose stages were timed too.
SweepResult timed(double h_ms, int k, double cost_ms, double rms) {
  SweepResult r = sweep_result(h_ms, k, cost_ms, rms);
  StageCosts& c = r.stages;
  c.iterations = k;
  c.input = 0.1e6, c.pointers = 0.2e6, c.integrate = 0.3e6, c.bounds = 0.4e6;
  c.first_pass = 1.5e6;              // the tear test adds 0.5 ms to a 1 ms pass
  c.other_passes = 1.0e6 * (k - 1);  // K - 1 passes of 1 ms
  c.asleep_fraction = 0.25;
  return r;
}

// K = 1 (no second pass), a first pass cheaper than the others (noise), and sleep off:
// each is "-" or "off" with a line saying why, never "nan" or a negative number.
TEST(SweepStageTable, APartNotMeasuredIsMarkedAndExplainedNeverNegativeOrNan) {
  std::vector<SweepResult> results = {timed(30, 1, 1.0, 50.0), timed(15, 3, 3.0, 20.0), timed(5, 3, 9.0, 5.0)};
  results[1].stages.first_pass = 0.9e6;  // below one of the other passes: noise
  results[2].stages.asleep_fraction.reset();
  const std::string table = app::stage_table(results);
  EXPECT_EQ(table.find("nan"), std::string::npos) << table;
  EXPECT_EQ(table.find(" -0"), std::string::npos) << table;
  std::istringstream lines(table);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) {
    double h = 0.0;
    if (std::istringstream(line) >> h) rows.push_back(line);  // a row starts with its h
  }
  ASSERT_EQ(rows.size(), 3u) << table;
  EXPECT_NE(rows[0].find("        -"), std::string::npos) << "K = 1: " << rows[0];
  EXPECT_NE(rows[1].find("        -"), std::string::npos) << "noise: " << rows[1];
  EXPECT_NE(rows[2].find("0.500"), std::string::npos) << "measured: " << rows[2];
  EXPECT_NE(rows[2].find("off"), std::string::npos) << rows[2];
  EXPECT_NE(rows[0].find("25.0%"), std::string::npos) << rows[0];
  EXPECT_NE(table.find("tear_test -: not measured"), std::string::npos) << table;
  EXPECT_NE(table.find("K = 1 has nothing to compare with"), std::string::npos) << table;
  EXPECT_NE(table.find("asleep off: sim.sleep is off"), std::string::npos) << table;
}

TEST(SweepStageTable, EverythingMeasuredNeedsNoNote) {
  const std::string table = app::stage_table({timed(5, 3, 9.0, 5.0)});
  EXPECT_EQ(table.find("not measured"), std::string::npos) << table;
  EXPECT_EQ(table.find("asleep off"), std::string::npos) << table;
}

// The CSV: a part not measured is an empty field, never "nan" or negative.
TEST(SweepCsv, APartNotMeasuredIsAnEmptyField) {
  std::vector<SweepResult> results = {timed(30, 1, 1.0, 50.0), timed(5, 3, 9.0, 5.0)};
  results[1].stages.asleep_fraction.reset();
  const std::string path = unique_path("sweep-report", "s.csv");
  std::string error;
  ASSERT_TRUE(app::write_sweep_csv(path, results, error)) << error;
  const std::string csv = read_file(path);
  EXPECT_EQ(csv.find("nan"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(",-"), std::string::npos) << csv;
  std::istringstream in(csv);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  // tear_test_ns is the 21st of 24 columns, asleep_fraction the 23rd, link_solve the last.
  EXPECT_NE(first.find(",,400000,0.25,exact"), std::string::npos) << "K = 1: no tear test: " << first;
  EXPECT_NE(second.find(",500000,400000,"), std::string::npos) << second;
  EXPECT_NE(second.find(",,exact", second.size() - 7), std::string::npos)
      << "sleep off: the field is empty: " << second;
}

// A recommendation is the keys to set: sim.timestep_ms and sim.iterations, and
// sim.max_substeps when a smaller h needs more substeps to keep the config's catch-up.
TEST(SweepRecommendation, ComesAsConfigLinesReadyToPaste) {
  const std::vector<SweepResult> results = {timed(30, 1, 10.0, 100.0), timed(10, 10, 60.0, 0.5),
                                            timed(2.5, 1, 100.0, 2.0)};
  const std::string text = app::recommendation(results, 1.0, 2.0, app::CatchUp{5, 15'000'000});
  EXPECT_NE(text.find("\n      sim.timestep_ms = 10\n      sim.iterations = 10\n"), std::string::npos) << text;
  // 5 x 15 ms = 75 ms of catch-up; at h = 10 ms that is 8 substeps.
  EXPECT_NE(text.find("      sim.max_substeps = 8  # keeps 75 ms of catch-up a frame, as now (5 x 15 ms)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("before any [table], or each as --set KEY=VALUE"), std::string::npos) << text;
  EXPECT_EQ(text.find("h=10 ms K=10\n"), std::string::npos) << "the label alone is not what to set: " << text;
}

TEST(SweepRecommendation, NoMaxSubstepsLineWhenTheConfigsCatchUpIsKept) {
  EXPECT_EQ(app::config_lines(timed(15, 3, 1, 1).setting, app::CatchUp{5, 15'000'000}, ""),
            "sim.timestep_ms = 15\nsim.iterations = 3\n");
  EXPECT_EQ(app::config_lines(timed(30, 2, 1, 1).setting, app::CatchUp{5, 15'000'000}, ""),
            "sim.timestep_ms = 30\nsim.iterations = 2\n");
  const std::string small = app::config_lines(timed(2.5, 2, 1, 1).setting, app::CatchUp{5, 15'000'000}, "");
  EXPECT_NE(small.find("sim.max_substeps = 30  #"), std::string::npos) << small;
  EXPECT_EQ(app::config_lines(timed(2.5, 2, 1, 1).setting, {}, ""), "sim.timestep_ms = 2.5\nsim.iterations = 2\n");
}

// The front from the most accurate run within 2 ms a frame (120 ms per sim s) down, an
// approximate run a level where it is on the front, a beaten or over-budget run never.
TEST(SweepLadder, LevelsAreTheFrontFromTheBestThatFitsDown) {
  std::vector<SweepResult> results = {
      timed(30, 1, 10.0, 100.0),   // the floor
      timed(15, 3, 60.0, 10.0),    // on the front
      timed(15, 3, 40.0, 12.0),    // approximate, cheaper: on the front too
      timed(15, 10, 90.0, 20.0),   // beaten: never a level
      timed(5, 1, 100.0, 2.0),     // the most accurate within the budget: level 0
      timed(2.5, 10, 300.0, 0.5),  // over the budget: not level 0
  };
  results[2].setting.link_solve = sim::LinkSolve::approximate;
  EXPECT_EQ(app::ladder_levels(results, 2.0), (std::vector<std::size_t>{4, 1, 2, 0}));
  EXPECT_EQ(app::ladder_levels(results, 0.01), (std::vector<std::size_t>{0})) << "none fits: the cheapest alone";
  results[0].accuracy.finite = false;
  EXPECT_EQ(app::ladder_levels(results, 2.0), (std::vector<std::size_t>{4, 1, 2}));
  EXPECT_TRUE(app::ladder_levels({}, 2.0).empty());
}

// A front run that saves less than kLadderMinSaving over the level above is no level, and
// the fragment names it; the level after it is measured from the level kept.
TEST(SweepLadder, ARunThatSavesTooLittleIsLeftOutAndNamed) {
  const std::vector<SweepResult> results = {
      timed(15, 3, 2.06, 45.7),   // level 0
      timed(15, 2, 1.67, 48.6),   // 19% cheaper: level 1
      timed(20, 3, 1.62, 50.6),   // 3% cheaper than level 1: left out
      timed(20, 2, 1.23, 53.05),  // 26% cheaper than level 1: level 2
      timed(30, 1, 0.53, 60.9),   // level 3
  };
  const std::vector<std::size_t> levels = app::ladder_levels(results, 2.0);
  EXPECT_EQ(levels, (std::vector<std::size_t>{0, 1, 3, 4}));
  app::LadderCosts costs;
  costs.levels.resize(levels.size());
  const std::string text = app::ladder_fragment(results, levels, costs, "a test");
  EXPECT_NE(text.find("each level at least 10% cheaper than the one above"), std::string::npos) << text;
  EXPECT_NE(text.find("\n# Left out: h=20 ms K=3 (on the front, but less than 10% cheaper than the level above).\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\nsim.ladder = [[15, 3], [15, 2], [20, 2], [30, 1]]\n"), std::string::npos) << text;
}

// Three levels on 0.54 s horizons; what each costs a visitor as the sweep would measure it.
struct LadderExample {
  std::vector<SweepResult> results;
  std::vector<std::size_t> levels;
  app::LadderCosts costs;
};

LadderExample ladder_example(std::uint64_t level1_torn, std::uint64_t level2_torn) {
  LadderExample e;
  e.results = {timed(30, 1, 0.37, 62.0), timed(20, 2, 0.77, 53.8), timed(15, 3, 1.35, 45.9)};
  for (SweepResult& r : e.results) {
    r.horizon_s = 0.54;
    r.windows = 16;
  }
  e.levels = app::ladder_levels(e.results, 2.0);
  const std::uint64_t torn[] = {4, level1_torn, level2_torn};
  const double strain[] = {2.96, 6.5, 10.8};
  const double against_level0[] = {0.0, 23.1, 53.9};
  for (std::size_t n = 0; n < 3; ++n) {
    app::LevelCost cost;
    cost.against_level0.rms_error = against_level0[n];
    cost.against_level0.worst_rms_error = 2 * against_level0[n];
    cost.tearing.max_strain = strain[n];
    cost.tearing.links_torn = torn[n];
    e.costs.levels.push_back(cost);
  }
  e.costs.tearing_scene = "--scene tear, 3 s, whole runs";
  e.costs.reference = app::SweepSetting{3'750'000, 50};
  e.costs.reference_tearing.max_strain = 0.669;
  return e;
}

TEST(SweepLadder, EachLevelSaysItsCostItsErrorAgainstLevelZeroAndHowItTears) {
  const LadderExample e = ladder_example(4, 165);
  ASSERT_EQ(e.levels, (std::vector<std::size_t>{2, 1, 0}));
  const std::string text = app::ladder_fragment(e.results, e.levels, e.costs, "81x57 cloth, on a test machine");
  EXPECT_EQ(text.rfind("# sim.ladder from `curtain sweep --ladder`: 81x57 cloth, on a test machine.\n", 0), 0u)
      << "the machine is named first: " << text;
  EXPECT_NE(text.find("(0.54 s horizons, the mean of 16 windows)"), std::string::npos) << text;
  EXPECT_NE(text.find("every 0.54 s window restarted from level 0's state"), std::string::npos) << text;
  EXPECT_NE(text.find("the reference, h=3.75 ms K=50, has peak strain 0.669, 0 links torn."), std::string::npos)
      << text;
  EXPECT_NE(text.find("#   level 0, h=15 ms K=3: 1.35 ms per sim s; rms error 45.9 px against the reference, 0 px "
                      "against level 0 (worst window 0 px); tearing: peak strain 2.96, 4 links torn\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("#   level 1, h=20 ms K=2: 0.77 ms per sim s; rms error 53.8 px against the reference, 23.1 px "
                      "against level 0 (worst window 46.2 px); tearing: peak strain 6.5, 4 links torn\n"),
            std::string::npos)
      << "as many torn as level 0 is not more: " << text;
  EXPECT_NE(text.find("#   level 2, h=30 ms K=1: 0.37 ms per sim s; rms error 62 px against the reference, 53.9 px "
                      "against level 0 (worst window 108 px); tearing: peak strain 10.8, 165 links torn: TEARS MORE "
                      "than level 0\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n# Level 2 tears more easily than level 0: on the tearing scene, hands that level 0 holds "
                      "break the cloth there.\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\nsim.ladder = [[15, 3], [20, 2], [30, 1]]\n"), std::string::npos) << text;
}

TEST(SweepLadder, TheSentenceNamesEveryLevelThatTearsMoreAndIsLeftOutWhenNoneDoes) {
  const LadderExample both = ladder_example(5, 165);
  const std::string text = app::ladder_fragment(both.results, both.levels, both.costs, "a test");
  EXPECT_NE(text.find("\n# Levels 1, 2 tear more easily than level 0"), std::string::npos) << text;
  const LadderExample none = ladder_example(0, 4);
  const std::string calm = app::ladder_fragment(none.results, none.levels, none.costs, "a test");
  EXPECT_EQ(calm.find("TEARS MORE"), std::string::npos) << calm;
  EXPECT_EQ(calm.find("more easily"), std::string::npos) << calm;
  EXPECT_TRUE(app::ladder_fragment(none.results, {}, none.costs, "a test").empty());
}

// The fragment is a config curtain reads: its ladder, and nothing else set.
TEST(SweepLadder, TheFragmentLoadsAsTheLadderItLists) {
  LadderExample e = ladder_example(0, 165);
  e.results[1].setting.link_solve = sim::LinkSolve::approximate;
  const std::string text = app::ladder_fragment(e.results, e.levels, e.costs, "a test");
  config::Config loaded;
  std::vector<config::Diagnostic> errors;
  config::apply_toml(text, "ladder.toml", loaded, errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str() << "\n" << text;
  const std::vector<config::QualityLevel> expected = {
      {15'000'000, 3, sim::LinkSolve::exact},
      {20'000'000, 2, sim::LinkSolve::approximate},
      {30'000'000, 1, sim::LinkSolve::exact},
  };
  EXPECT_EQ(loaded.quality.ladder, expected);
  EXPECT_EQ(loaded.quality.mode, config::QualityDef::Mode::fixed) << "sim.quality is left to the user";
}

// A sweep with no run the log axes can hold (the reference's own setting has no error, a
// run that blew up no finite one) still gets its plot, the budgets alone, where an empty
// range would make gnuplot fail.
TEST(SweepPlot, WithNoRunToShowThePlotIsTheBudgetsAlone) {
  SweepResult blown = timed(30, 1, 2.0, 1.0);
  blown.accuracy.finite = false;
  const std::vector<SweepResult> results = {timed(5, 10, 40.0, 0.0), blown};
  const std::string png = unique_path("sweep-plot", "plot") + ".png";
  util::Logger log(util::LogLevel::error);
  std::string error;
  ASSERT_EQ(app::plot_sweep(png, results, "no run to show", 120.0, 5.0, log, error), app::PlotOutcome::written)
      << error << " (is gnuplot-nox installed? tools/setup installs it)";
  EXPECT_EQ(read_file(png).substr(1, 3), "PNG");
}

// The budgets' edges: an error equal to the error budget is not under it, a cost equal to
// the cost budget (2 ms a frame = 120 ms per sim s) is within it.
TEST(SweepRecommendation, AnErrorAtItsBudgetIsOverAndACostAtItsBudgetIsWithin) {
  const std::vector<SweepResult> results = {timed(20, 3, 120.0, 1.0)};
  const std::string text = app::recommendation(results, 1.0, 2.0);
  EXPECT_NE(text.find("cheapest within the error budget:     none: no run is under 1 px"), std::string::npos) << text;
  EXPECT_NE(text.find("most accurate within the cost budget: h=20 ms K=3: 120 ms per sim s (2 ms per 60 fps frame), "
                      "rms error 1 px, max 2 px\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("runs parted"), std::string::npos) << "1 px is not ten times the budget: " << text;
  EXPECT_NE(text.find("(the lines go at the top of the config file"), std::string::npos) << text;
}

// No finite run: nothing to recommend, and no run that did not stay finite is picked.
TEST(SweepRecommendation, WithNoFiniteRunThereIsNothingToRecommend) {
  SweepResult broken = timed(15, 3, 10.0, 0.1);
  broken.accuracy.finite = false;
  SweepResult nan_error = timed(10, 3, 20.0, std::numeric_limits<double>::quiet_NaN());
  SweepResult nan_cost = timed(5, 3, std::numeric_limits<double>::infinity(), 0.1);
  const std::string text = app::recommendation({broken, nan_error, nan_cost}, 1.0, 2.0);
  EXPECT_EQ(text,
            "recommendation (error budget 1 px RMS; cost budget 2 ms per 60 fps frame = 120 ms per simulated "
            "second):\n  no run stayed finite: nothing to recommend\n");
}

// Both picks none: no paste line. An error far over the budget measured in windows does
// not say the runs parted (that is whole runs with hands).
TEST(SweepRecommendation, TwoNonesGiveNoPasteLineAndWindowsNeverSayTheRunsParted) {
  SweepResult windowed = timed(20, 3, 600.0, 50.0);
  windowed.horizon_s = 0.5;
  windowed.windows = 4;
  windowed.accuracy.worst_rms_error = 70.0;
  windowed.accuracy.torn_mismatch = 2.5;
  const std::string text = app::recommendation({windowed}, 1.0, 2.0);
  EXPECT_NE(text.find("none: no run is under 1 px; the most accurate, h=20 ms K=3, has 50 px. Raise --error-budget to "
                      "at least 50, or sweep finer settings (smaller h, larger K)\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("runs parted"), std::string::npos) << text;
  EXPECT_EQ(text.find("(the lines go at the top"), std::string::npos) << text;
  EXPECT_NE(text.find("the cheapest, h=20 ms K=3, costs 10."), std::string::npos) << text;
  SweepResult good = windowed;
  good.cost_ns_per_sim_s = 60.0e6;
  good.accuracy.rms_error = 0.5;
  good.accuracy.max_error = 1.0;
  const std::string described = app::recommendation({good}, 1.0, 2.0);
  EXPECT_NE(described.find("h=20 ms K=3: 60 ms per sim s (1 ms per 60 fps frame), rms error 0.5 px, max 1 px (mean of "
                           "4 windows of 0.5 s; worst window 70 px), 2.5 links torn differently from the reference\n"),
            std::string::npos)
      << described;
  const std::string whole = app::recommendation({timed(20, 3, 60.0, 0.5)}, 1.0, 2.0);
  EXPECT_NE(whole.find("rms error 0.5 px, max 1 px\n"), std::string::npos)
      << "a whole run without tears says neither: " << whole;
}

}  // namespace
}  // namespace curtain::testing
