// The sweep's report on hand-made results, in process: the stage table and the CSV never
// show a negative or NaN cost (a part not measured is marked, and why is said), and a
// recommendation comes with the config lines to paste.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "curtain/app/sweep_report.hpp"
#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

using app::StageCosts;
using app::SweepResult;

SweepResult timed(double h_ms, int k, double cost_ms, double rms) {
  SweepResult r;
  r.setting.timestep_ns = static_cast<std::int64_t>(std::llround(h_ms * 1e6));
  r.setting.iterations = k;
  r.cost_ns_per_sim_s = cost_ms * 1e6;
  r.accuracy.rms_error = rms;
  r.accuracy.max_error = 2 * rms;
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
  // tear_test_ns is the 21st of 23 columns, asleep_fraction the last.
  EXPECT_NE(first.find(",,400000,0.25"), std::string::npos) << "K = 1: no tear test: " << first;
  EXPECT_NE(second.find(",500000,400000,"), std::string::npos) << second;
  EXPECT_EQ(second.back(), ',') << "sleep off: the last field is empty: " << second;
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

}  // namespace
}  // namespace curtain::testing
