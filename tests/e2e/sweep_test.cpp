// `curtain sweep`: the command as a user runs it (CSV, plot, recommendation, bad options)
// and the report's pieces (Pareto front, recommendation) on hand-made results.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "curtain/app/sweep_report.hpp"
#include "curtain/app/sweep_scene.hpp"
#include "tests/support/process.hpp"
#include "tests/support/sweep_results.hpp"

namespace curtain::testing {
namespace {

using app::SweepResult;

struct Row {
  double timestep_ms, iterations, substeps_per_s, cost, rms_error, max_error, max_strain, rms_strain, links_torn,
      torn_mismatch;
  std::string finite;
  double horizon_s, windows, worst_rms_error, worst_max_error, worst_torn_mismatch;
  // Wall ns per simulated second of each part of the substep (an empty field, read as
  // NaN here, is a part not measured: the tear test for K = 1).
  double input_ns, pointers_ns, integrate_ns, relax_ns, tear_test_ns, bounds_ns;
  double asleep_fraction;  // of a run with the config's sim.sleep (on by default; empty when off)
  std::string link_solve;
};

constexpr std::size_t kColumns = 24;

// Every field, empty ones (at the end too) included.
std::vector<std::string> split(const std::string& line, char by) {
  std::vector<std::string> parts(1);
  for (const char c : line) {
    if (c == by) {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

// Reads the CSV; fails the test when the header is not the contract's.
std::vector<Row> read_csv(const std::string& path) {
  std::stringstream in(read_file(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "timestep_ms,iterations,substeps_per_s,cost_ns_per_sim_s,rms_error,max_error,max_strain,rms_strain,"
            "links_torn,torn_mismatch,finite,horizon_s,windows,worst_rms_error,worst_max_error,worst_torn_mismatch,"
            "input_ns,pointers_ns,integrate_ns,relax_ns,tear_test_ns,bounds_ns,asleep_fraction,link_solve");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line, ',');
    EXPECT_EQ(f.size(), kColumns) << line;
    if (f.size() != kColumns) continue;
    auto d = [&](std::size_t i) { return f[i].empty() ? std::nan("") : std::stod(f[i]); };
    for (const std::string& field : f) EXPECT_EQ(field.find("nan"), std::string::npos) << line;
    rows.push_back(Row{d(0),  d(1),  d(2),  d(3),  d(4),  d(5),  d(6),  d(7),  d(8),  d(9),  f[10], d(11),
                       d(12), d(13), d(14), d(15), d(16), d(17), d(18), d(19), d(20), d(21), d(22), f[23]});
  }
  return rows;
}

ProcessResult sweep(const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {curtain_bin(), "sweep", "--repeats", "1"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return run_process(argv, std::chrono::seconds(300));
}

// h in {5, 15} ms × K in {1, 10}, one second of the settle scene.
class SweepSettle : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = temp_dir("sweep");
    result_ = sweep({"--seconds", "1", "--timesteps-ms", "15,5", "--iterations", "10,1", "--csv", dir_ + "/s.csv",
                     "--plot", dir_ + "/s.png", "--budget-ms", "0.05", "--error-budget", "5"});
    rows_ = read_csv(dir_ + "/s.csv");
    for (const Row& r : rows_) by_setting_[{r.timestep_ms, r.iterations}] = r;
  }
  static const Row& at(double h, double k) { return by_setting_.at({h, k}); }

  static inline std::string dir_;
  static inline ProcessResult result_;
  static inline std::vector<Row> rows_;
  static inline std::map<std::pair<double, double>, Row> by_setting_;
};

TEST_F(SweepSettle, WritesOneRowPerSettingInOrder) {
  ASSERT_EQ(result_.exit_code, 0) << result_.err;
  ASSERT_EQ(rows_.size(), 4u);
  // h outer, both ascending, whatever order the lists were given in.
  EXPECT_EQ(rows_[0].timestep_ms, 5);
  EXPECT_EQ(rows_[0].iterations, 1);
  EXPECT_EQ(rows_[1].timestep_ms, 5);
  EXPECT_EQ(rows_[1].iterations, 10);
  EXPECT_EQ(rows_[3].timestep_ms, 15);
  EXPECT_EQ(rows_[3].iterations, 10);
  for (const Row& r : rows_) {
    EXPECT_EQ(r.finite, "true");
    EXPECT_NEAR(r.substeps_per_s, 1000.0 / r.timestep_ms, 1e-6);
    EXPECT_GT(r.cost, 0.0);
    EXPECT_GE(r.max_error, r.rms_error);
    EXPECT_GE(r.max_strain, r.rms_strain);
    EXPECT_EQ(r.links_torn, 0);  // the settle scene never tears the default curtain
    EXPECT_EQ(r.torn_mismatch, 0);
    // Whole runs: one window, the worst is the whole run's.
    EXPECT_EQ(r.horizon_s, 0);
    EXPECT_EQ(r.windows, 1);
    EXPECT_EQ(r.worst_rms_error, r.rms_error);
    EXPECT_EQ(r.worst_max_error, r.max_error);
    // The parts of the substep were timed; no hands, so no pointer stage.
    EXPECT_GT(r.relax_ns, 0.0);
    EXPECT_GE(r.integrate_ns, 0.0);
    EXPECT_GE(r.bounds_ns, 0.0);
    // No estimate without a second pass; with one, a cost or nothing (timing noise), never below 0.
    if (r.iterations == 1) {
      EXPECT_TRUE(std::isnan(r.tear_test_ns));
    }
    if (!std::isnan(r.tear_test_ns)) {
      EXPECT_GT(r.tear_test_ns, 0.0);
    }
    // One second of a cloth falling from rest: it never stays still for sim.sleep_after_s.
    EXPECT_EQ(r.asleep_fraction, 0.0);
  }
}

TEST_F(SweepSettle, ErrorFallsWithSmallerStepsAndMorePasses) {
  ASSERT_EQ(rows_.size(), 4u);
  // Against the reference (h = 1.25 ms, K = 50), on a smooth scene, both knobs help.
  EXPECT_LT(at(5, 1).rms_error, at(15, 1).rms_error);
  EXPECT_LT(at(5, 10).rms_error, at(15, 10).rms_error);
  EXPECT_LT(at(5, 10).rms_error, at(5, 1).rms_error);
  EXPECT_LT(at(15, 10).rms_error, at(15, 1).rms_error);
  // And stretch falls with them: PBD's artificial compliance.
  EXPECT_LT(at(5, 10).max_strain, at(15, 1).max_strain);
  // The errors are real distances, not zero: no run is the reference.
  for (const Row& r : rows_) EXPECT_GT(r.rms_error, 1e-3);
}

TEST_F(SweepSettle, PrintsTheFrontAndTheRecommendation) {
  ASSERT_EQ(result_.exit_code, 0) << result_.err;
  EXPECT_NE(result_.out.find("Pareto front"), std::string::npos) << result_.out;
  EXPECT_NE(result_.out.find("reference: h=1.25 ms K=50"), std::string::npos) << result_.out;
  EXPECT_NE(result_.out.find("cheapest within the error budget:"), std::string::npos) << result_.out;
  EXPECT_NE(result_.out.find("most accurate within the cost budget:"), std::string::npos) << result_.out;
  EXPECT_NE(result_.out.find("\n      sim.timestep_ms = "), std::string::npos) << "lines to paste: " << result_.out;
  EXPECT_NE(result_.out.find("\n      sim.iterations = "), std::string::npos) << result_.out;
  EXPECT_EQ(result_.out.find("nan"), std::string::npos) << result_.out;
  EXPECT_NE(result_.err.find("sweep: run 4 of 4"), std::string::npos) << "progress is logged per run";
}

// --ladder: the front, most accurate first from the first run within --budget-ms (0.05 ms
// a frame = 3 ms per sim second), each level 10% cheaper than the one above at least, as a
// config curtain reads. A sweep of its own: the
// ladder's measurements (a tearing run at the reference's settings among them) would slow
// every SweepSettle test, each of which runs the suite's sweep.
TEST(SweepLadder, TheLadderIsTheFrontAsAConfigCurtainReads) {
  const std::string dir = temp_dir("sweep-ladder");
  const ProcessResult result = sweep({"--seconds", "1", "--timesteps-ms", "15,5", "--iterations", "10,1", "--csv",
                                      dir + "/s.csv", "--budget-ms", "0.05", "--ladder", dir + "/ladder.toml"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<Row> rows = read_csv(dir + "/s.csv");
  std::vector<const Row*> front;
  for (const Row& r : rows) {
    bool beaten = false;
    for (const Row& o : rows) {
      beaten |= o.cost <= r.cost && o.rms_error <= r.rms_error && (o.cost < r.cost || o.rms_error < r.rms_error);
    }
    if (!beaten) front.push_back(&r);
  }
  std::sort(front.begin(), front.end(), [](const Row* a, const Row* b) { return a->cost > b->cost; });
  auto first = std::find_if(front.begin(), front.end(), [](const Row* r) { return r->cost <= 3e6; });
  if (first == front.end()) first = front.end() - 1;
  std::string expected = "sim.ladder = [";
  const Row* above = nullptr;
  for (auto it = first; it != front.end(); ++it) {
    if (above && (*it)->cost > (1.0 - app::kLadderMinSaving) * above->cost) continue;  // saves too little
    char entry[64];
    std::snprintf(entry, sizeof entry, "%s[%g, %g]", above ? ", " : "", (*it)->timestep_ms, (*it)->iterations);
    expected += entry;
    above = *it;
  }
  expected += "]";
  const std::string ladder = read_file(dir + "/ladder.toml");
  EXPECT_NE(ladder.find("\n" + expected + "\n"), std::string::npos) << ladder;
  EXPECT_NE(ladder.find("#   level 0, "), std::string::npos) << "each level's cost and error, commented" << ladder;
  EXPECT_NE(ladder.find(" ms per sim s"), std::string::npos) << ladder;
  EXPECT_NE(ladder.find("against level 0: the whole run compared with level 0's"), std::string::npos)
      << "settle has no horizon: " << ladder;
  const ProcessResult check =
      run_process({curtain_bin(), "check-config", dir + "/ladder.toml", "--set", "sim.quality=\"adaptive\""});
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

TEST_F(SweepSettle, PlotIsAPngWrittenByGnuplot) {
  const std::string png = read_file(dir_ + "/s.png");
  ASSERT_GT(png.size(), 2000u) << "no plot (is gnuplot-nox installed?) " << result_.err;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(SweepSession, ReplaysARecordingAsTheInputOfEveryRun) {
  const std::string dir = temp_dir("sweep-session");
  const ProcessResult r = sweep({"--session", std::string(CURTAIN_SESSIONS_DIR) + "/armsup.synapse.pcap", "--seconds",
                                 "2", "--timesteps-ms", "5,15", "--iterations", "3", "--csv", dir + "/s.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Row> rows = read_csv(dir + "/s.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const Row& row : rows) EXPECT_EQ(row.finite, "true");
  EXPECT_NE(r.out.find("armsup.synapse.pcap"), std::string::npos);
  // The hands moved the cloth: the two runs differ from the reference by more than rounding.
  EXPECT_GT(rows[1].rms_error, 0.01);
}

// The convergence goal (docs/performance.md, Speed against accuracy with hands): on a
// recorded session with the smooth profile, 0.5 s horizons and K = 3, the error falls at
// every step of h, by at least 3× from 20 to 2.5 ms, and h = 2.5 ms is within 5 px RMS of
// the reference.
TEST(SweepConvergence, SmoothProfileConvergesOnShortHorizons) {
  const std::string dir = temp_dir("sweep-converge");
  const ProcessResult r = sweep({"--session", std::string(CURTAIN_SESSIONS_DIR) + "/armsup.synapse.pcap", "--seconds",
                                 "10", "--horizon", "0.5", "--timesteps-ms", "20,10,5,2.5", "--iterations", "3",
                                 "--set", "pointer.profile=smooth", "--csv", dir + "/s.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Row> rows = read_csv(dir + "/s.csv");
  ASSERT_EQ(rows.size(), 4u);  // h ascending: 2.5, 5, 10, 20
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    EXPECT_EQ(row.finite, "true");
    EXPECT_EQ(row.horizon_s, 0.5);
    EXPECT_EQ(row.windows, 20);
    EXPECT_GE(row.worst_rms_error, row.rms_error);
    EXPECT_GE(row.worst_max_error, row.max_error);
    EXPECT_GT(row.pointers_ns, 0.0) << "the hands acted";
    if (i > 0) {
      EXPECT_LT(rows[i - 1].rms_error, row.rms_error) << "h = " << row.timestep_ms;
    }
  }
  EXPECT_GE(rows[3].rms_error, 3.0 * rows[0].rms_error);
  EXPECT_LT(rows[0].rms_error, 5.0);
  EXPECT_NE(r.out.find("20 windows of 0.5 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("where the time goes"), std::string::npos) << r.out;
}

// A scene with hands and no --horizon: compared over 0.5 s windows, rounded up to a whole
// number of every h's substeps (h = 5 and 15 ms, the reference's 1.25 ms: 0.51 s), and the
// log says why (whole runs with hands part for good whatever the setting). Its ladder says
// what each level costs a visitor on those windows and on the tearing scene.
TEST(SweepHands, WithoutAHorizonItComparesOverHalfSecondWindowsAndSaysWhy) {
  const std::string dir = temp_dir("sweep-hands");
  const ProcessResult r = sweep({"--scene", "hands", "--seconds", "1.2", "--timesteps-ms", "5,15", "--iterations", "1",
                                 "--csv", dir + "/s.csv", "--ladder", dir + "/ladder.toml"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Row> rows = read_csv(dir + "/s.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const Row& row : rows) {
    EXPECT_EQ(row.horizon_s, 0.51);
    EXPECT_EQ(row.windows, 2);
  }
  EXPECT_NE(r.err.find("compared over 0.51 s windows (the default with hands"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("whole runs with hands part for good whatever the setting"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("2 windows of 0.51 s"), std::string::npos) << r.out;
  const std::string ladder = read_file(dir + "/ladder.toml");
  EXPECT_NE(ladder.find("(0.51 s horizons, the mean of 2 windows)"), std::string::npos) << ladder;
  EXPECT_NE(ladder.find("every 0.51 s window restarted from level 0's state"), std::string::npos) << ladder;
  EXPECT_NE(ladder.find("peak strain and links torn on the tearing scene (--scene tear, 3 s, whole runs)"),
            std::string::npos)
      << ladder;
  EXPECT_NE(ladder.find("#   level 0, h=5 ms K=1: "), std::string::npos) << ladder;
  EXPECT_NE(ladder.find(" px against level 0 (worst window "), std::string::npos) << ladder;
  EXPECT_NE(ladder.find("; tearing: peak strain "), std::string::npos) << ladder;
  EXPECT_NE(r.err.find("ladder level 0, h=5 ms K=1: rms error 0 px against level 0"), std::string::npos)
      << "each level is logged as it is measured: " << r.err;
}

// The tearing scene is a scene of its own, measured like the hands.
TEST(SweepTear, TheTearingSceneTearsAtALargeStepWithOnePass) {
  const std::string dir = temp_dir("sweep-tear");
  const ProcessResult r = sweep({"--scene", "tear", "--seconds", "3", "--horizon", "0", "--timesteps-ms", "30",
                                 "--iterations", "1", "--csv", dir + "/s.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Row> rows = read_csv(dir + "/s.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_GT(rows[0].links_torn, 20) << "whole runs: the links torn at the end";
  EXPECT_NE(r.out.find("the scripted tearing hands"), std::string::npos) << r.out;
}

// --horizon 0 asks for whole runs with hands: they are measured, but nothing is
// recommended from them, and the report says why.
TEST(SweepHands, WholeRunsWithHandsGetNoRecommendation) {
  const std::string dir = temp_dir("sweep-hands-whole");
  const ProcessResult r = sweep({"--scene", "hands", "--seconds", "0.6", "--timesteps-ms", "15", "--iterations", "2",
                                 "--horizon", "0", "--csv", dir + "/s.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_csv(dir + "/s.csv").at(0).horizon_s, 0);
  EXPECT_NE(r.out.find("recommendation: none. These are whole runs with hands, and whole runs with hands part for "
                       "good whatever the setting"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("sim.timestep_ms = "), std::string::npos) << r.out;
}

// No window fits: with hands, whole runs are not the fallback; it refuses, saying why.
TEST(SweepHands, NoWindowThatFitsIsRefusedWithWhy) {
  const ProcessResult r =
      sweep({"--scene", "hands", "--seconds", "0.2", "--csv", temp_dir("sweep-hands-short") + "/s.csv"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("whole runs with hands part for good"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0.54 s, is longer than --seconds 0.2: give --horizon S"), std::string::npos) << r.err;
}

TEST(SweepOptions, BadValuesExit2AndSayWhy) {
  const std::string csv = temp_dir("sweep-bad") + "/s.csv";
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"--timesteps-ms", "0.01", "--csv", csv}, "--timesteps-ms"},
      {{"--iterations", "0", "--csv", csv}, "--iterations"},
      {{"--scene", "wind", "--csv", csv}, "--scene"},
      {{"--session", "/nonexistent.pcap", "--csv", csv}, "nonexistent"},
      {{"--set", "sim.gravity=nan", "--csv", csv}, "sim.gravity"},
      {{"--seconds", "1"}, "--csv"},
      // 0.5 s is not a whole number of 15 or 30 ms substeps (the default h list).
      {{"--horizon", "0.5", "--csv", csv}, "--horizon 0.5 s is not a whole number of substeps of h = 15 ms"},
      {{"--horizon", "2", "--seconds", "1", "--csv", csv}, "--horizon"},
      {{"--grid", "1x5", "--csv", csv}, "--grid"},
      {{"--set", "pointer.profile=soft", "--csv", csv}, "pointer.profile"},
  };
  for (const Case& c : cases) {
    const ProcessResult r = sweep(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.says << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
}

// Each range's edge: the value past it is refused in the line a person reads, and the edge
// itself passes (shown by the check after it refusing instead, so no sweep runs).
TEST(SweepOptions, EachRangeEdgeIsRefusedPastItWithItsLineAndAcceptedAtIt) {
  const std::string csv = temp_dir("sweep-edges") + "/s.csv";
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"--timesteps-ms", "0.09"}, "--timesteps-ms: 0.09 is outside [0.1, 100] ms (sim.timestep_ms's range)"},
      {{"--timesteps-ms", "5,100.5"}, "--timesteps-ms: 100.5 is outside [0.1, 100] ms (sim.timestep_ms's range)"},
      {{"--timesteps-ms", "0.1,100", "--iterations", "0"},
       "--iterations: 0 is outside [1, 1000] (sim.iterations's range)"},
      {{"--iterations", "1,1001"}, "--iterations: 1001 is outside [1, 1000] (sim.iterations's range)"},
      {{"--iterations", "1,1000", "--link-solves", "exact,fast"},
       "--link-solves: \"fast\" is not exact or approximate"},
      {{"--link-solves", "approximate,exact", "--scene", "wind"},
       "--scene must be settle, hands or tear, not \"wind\""},
      {{"--scene", "tear", "--session", csv + ".pcap"}, "--scene and --session exclude each other"},
      {{"--seconds", "1000001"}, "--seconds must be at most 1e6"},
      {{"--seconds", "1e6", "--horizon", "2e6"}, "--horizon 2e+06 is longer than --seconds 1e+06"},
      // A horizon as long as the run passes, and then must be whole substeps of every h.
      {{"--seconds", "0.5", "--horizon", "0.5"}, "--horizon 0.5 s is not a whole number of substeps of h = 15 ms"},
      // The reference's h is a quarter of the smallest, but not below 0.5 ms: 0.7 ms runs
      // against 0.5 ms, which 0.7 ms windows do not divide.
      {{"--timesteps-ms", "0.7", "--horizon", "0.0007"},
       "--horizon 0.0007 s is not a whole number of substeps of h = 0.5 ms, the reference's (every h and the "
       "reference's must divide it"},
      {{"--timesteps-ms", "1.2", "--horizon", "0.0012"},
       "--horizon 0.0012 s is not a whole number of substeps of h = 0.5 ms, the reference's"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--csv", csv});
    const ProcessResult r = sweep(args);
    EXPECT_EQ(r.exit_code, 2) << c.says << ": " << r.err;
    EXPECT_NE(r.err.find("curtain sweep: " + c.says), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(csv));
}

// A small sweep end to end with the defaults a person does not give: each (h, K) once, h
// then K ascending; the reference at a quarter of the smallest h and 4 x the largest K; 3
// timing repeats; the 1 px and 2 ms budgets; and what it wrote, where.
TEST(SweepSmall, RunsEachSettingOnceInOrderAgainstTheReferenceAndSaysWhatItWrote) {
  const std::string csv = temp_dir("sweep-small") + "/s.csv";
  ProcessResult r = run_process({curtain_bin(), "sweep", "--grid", "4x4", "--timesteps-ms", "20,10,20", "--iterations",
                                 "20,1", "--seconds", "0.2", "--csv", csv},
                                std::chrono::seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("curtain sweep: 0.2 s of sim time, no hands: the cloth falls from rest and settles (scene "
                        "settle)\nreference: h=2.5 ms K=80 (h = min h / 4, at least 0.5 ms; K = max(50, 4 max K)); "
                        "positions compared every 0.1 s of sim time and at the end",
                        0),
            0u)
      << r.out;
  EXPECT_NE(r.out.find("recommendation (error budget 1 px RMS; cost budget 2 ms per 60 fps frame = 120 ms per "
                       "simulated second):\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("sweep: 4 runs of 0.2 s of sim time on a 4x4 cloth, driven by no hands"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("sweep: timing round 3 of 3 done\n"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("timing round 4"), std::string::npos) << r.err;
  int run = 0;
  for (const char* setting : {"h=10 ms K=1", "h=10 ms K=20", "h=20 ms K=1", "h=20 ms K=20"}) {
    ++run;
    EXPECT_NE(r.err.find("sweep: run " + std::to_string(run) + " of 4, " + setting + ": cost "), std::string::npos)
        << setting << ": " << r.err;
  }
  EXPECT_NE(r.err.find(" runs in "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("s; wrote " + csv + "\n"), std::string::npos) << r.err;
  // Each row's timestep_ms, iterations and substeps_per_s.
  std::istringstream rows(read_file(csv));
  std::vector<std::string> firsts;
  for (std::string row; std::getline(rows, row);) {
    std::size_t end = 0;
    for (int field = 0; field < 3 && end != std::string::npos; ++field) end = row.find(',', end + (field > 0));
    firsts.push_back(row.substr(0, end));
  }
  const std::vector<std::string> expected = {"timestep_ms,iterations,substeps_per_s", "10,1,100", "10,20,100",
                                             "20,1,50", "20,20,50"};
  EXPECT_EQ(firsts, expected) << read_file(csv);
  // A CSV it cannot write is a failed run (1), not bad usage, and says the file.
  r = run_process({curtain_bin(), "sweep", "--grid", "4x4", "--timesteps-ms", "10", "--iterations", "1", "--seconds",
                   "0.2", "--repeats", "1", "--csv", csv + ".d/s.csv"},
                  std::chrono::seconds(120));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("error curtain: curtain sweep: cannot write " + csv + ".d/s.csv: "), std::string::npos) << r.err;
}

// --ladder and --plot say where they went; one that cannot be written fails the sweep (exit
// 1) naming it before any run, and no CSV is made: nobody waits out a sweep to learn that.
TEST(SweepSmall, TheLadderAndThePlotSayWhereTheyWentAndOneThatCannotBeWrittenExits1) {
  const std::string dir = temp_dir("sweep-outputs");
  const std::vector<std::string> small = {curtain_bin(),  "sweep",       "--grid",    "4x4", "--timesteps-ms", "10",
                                          "--iterations", "1",           "--seconds", "0.2", "--repeats",      "1",
                                          "--csv",        dir + "/s.csv"};
  auto with = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> argv = small;
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run_process(argv, std::chrono::seconds(120));
  };
  ProcessResult r = with({"--ladder", dir + "/l.toml", "--plot", dir + "/p.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("info  curtain: sweep: wrote the front as sim.ladder to " + dir + "/l.toml\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("info  curtain: sweep: wrote " + dir + "/p.png\n"), std::string::npos)
      << "(is gnuplot-nox installed?) " << r.err;
  const std::string missing = dir + "/no-such-dir/out";
  for (const char* option : {"--plot", "--ladder"}) {
    SCOPED_TRACE(option);
    std::filesystem::remove(dir + "/s.csv");
    r = with({option, missing});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("error curtain: curtain sweep: cannot write " + missing + ": "), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("sweep: run 1 of 1"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/s.csv"));
  }
}

TEST(SweepReport, ParetoFrontKeepsOnlyUnbeatenFiniteRunsByCost) {
  const std::vector<SweepResult> results = {
      sweep_result(30, 1, 1.0, 100.0),      // cheapest: on the front
      sweep_result(15, 3, 3.0, 10.0),       // on the front
      sweep_result(15, 10, 4.0, 20.0),      // beaten by (15,3): dearer and worse
      sweep_result(5, 1, 5.0, 2.0),         // on the front
      sweep_result(2, 1, 0.5, 0.1, false),  // unbeatable but not finite: never on the front
  };
  EXPECT_EQ(app::pareto_front(results), (std::vector<std::size_t>{0, 1, 3}));
}

TEST(SweepReport, RecommendationPicksCheapestUnderErrorAndBestUnderCost) {
  const std::vector<SweepResult> results = {
      sweep_result(30, 1, 10.0, 100.0),
      sweep_result(15, 3, 60.0, 10.0),
      sweep_result(5, 1, 100.0, 2.0),
      sweep_result(2.5, 1, 300.0, 0.5),
  };
  // Error budget 15 px: (15,3) is the cheapest under it. Cost budget 2 ms per 60 fps frame
  // = 120 ms per sim second: (5,1) is the most accurate that fits.
  const std::string text = app::recommendation(results, 15.0, 2.0);
  const std::size_t cheapest = text.find("cheapest within the error budget:");
  const std::size_t accurate = text.find("most accurate within the cost budget:");
  ASSERT_NE(cheapest, std::string::npos) << text;
  ASSERT_NE(accurate, std::string::npos) << text;
  const std::string first = text.substr(cheapest, accurate - cheapest);
  const std::string second = text.substr(accurate);
  EXPECT_NE(first.find("h=15 ms K=3"), std::string::npos) << text;
  EXPECT_NE(second.find("h=5 ms K=1"), std::string::npos) << text;
  EXPECT_NE(first.find("sim.timestep_ms = 15\n      sim.iterations = 3\n"), std::string::npos) << text;
  EXPECT_NE(second.find("sim.timestep_ms = 5\n      sim.iterations = 1\n"), std::string::npos) << text;
}

// Each recommended setting reads its cost, per sim second and per 60 fps frame, and its
// errors; a run measured in horizon windows also says how many, how long and the worst,
// and one whose tears differ from the reference says by how many links. A whole run says
// neither.
TEST(SweepReport, ARecommendedSettingSaysItsCostErrorsAndWindowsOnlyWhenMeasuredInWindows) {
  SweepResult whole = sweep_result(5, 2, 120.0, 0.75);
  const std::string plain = app::recommendation({whole}, 1.0, 2.0);
  EXPECT_NE(plain.find("cheapest within the error budget:     h=5 ms K=2: 120 ms per sim s (2 ms per 60 fps frame), "
                       "rms error 0.75 px, max 1.5 px\n"),
            std::string::npos)
      << plain;
  EXPECT_EQ(plain.find("windows"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("torn"), std::string::npos) << plain;

  SweepResult windowed = whole;
  windowed.horizon_s = 0.5;
  windowed.windows = 12;
  windowed.accuracy.worst_rms_error = 2.25;
  windowed.accuracy.torn_mismatch = 3;
  const std::string text = app::recommendation({windowed}, 1.0, 2.0);
  EXPECT_NE(text.find("rms error 0.75 px, max 1.5 px (mean of 12 windows of 0.5 s; worst window 2.25 px), "
                      "3 links torn differently from the reference\n"),
            std::string::npos)
      << text;
}

TEST(SweepReport, ANoneRecommendationSaysWhyAndWhatToChange) {
  const std::vector<SweepResult> results = {sweep_result(20, 3, 200.0, 80.0), sweep_result(10, 3, 400.0, 60.0)};
  const std::string text = app::recommendation(results, 1.0, 2.0);
  EXPECT_NE(text.find("none: no run is under 1 px; the most accurate, h=10 ms K=3, has 60 px"), std::string::npos)
      << text;
  // Far above the budget on whole runs: the runs parted; say what measures the trade.
  EXPECT_NE(text.find("--horizon"), std::string::npos) << text;
  EXPECT_NE(text.find("pointer.profile=smooth"), std::string::npos) << text;
  EXPECT_NE(text.find("none: every run costs more than 2 ms per frame; the cheapest, h=20 ms K=3, costs 3.33"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("tear.enabled"), std::string::npos) << text;
}

// What sleep saves: a cloth allowed to sleep as soon as it is nearly still sleeps through
// most of the scene; with sim.sleep off there is nothing to measure.
TEST(SweepSleep, TheAsleepShareIsMeasuredWithTheConfigsSleep) {
  const std::string dir = temp_dir("sweep-sleep");
  const std::vector<std::string> run = {"--grid",         "20x10",
                                        "--seconds",      "2",
                                        "--timesteps-ms", "10",
                                        "--iterations",   "2",
                                        "--set",          "sim.sleep_speed=1000",
                                        "--set",          "sim.sleep_after_s=0.1"};
  std::vector<std::string> sleeping = run, awake = run;
  sleeping.insert(sleeping.end(), {"--csv", dir + "/on.csv"});
  awake.insert(awake.end(), {"--set", "sim.sleep=false", "--csv", dir + "/off.csv"});
  const ProcessResult on = sweep(sleeping);
  ASSERT_EQ(on.exit_code, 0) << on.err;
  const std::vector<Row> on_rows = read_csv(dir + "/on.csv");
  ASSERT_EQ(on_rows.size(), 1u);
  EXPECT_GT(on_rows[0].asleep_fraction, 0.5);
  EXPECT_LT(on_rows[0].asleep_fraction, 1.0);
  const ProcessResult off = sweep(awake);
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const std::vector<Row> off_rows = read_csv(dir + "/off.csv");
  ASSERT_EQ(off_rows.size(), 1u);
  EXPECT_TRUE(std::isnan(off_rows[0].asleep_fraction));
  // Whatever sleep does, the timed and measured runs have it off: the same error.
  EXPECT_EQ(on_rows[0].rms_error, off_rows[0].rms_error);
}

TEST(SweepGrid, GridSetsTheCloth) {
  const std::string dir = temp_dir("sweep-grid");
  const ProcessResult r = sweep(
      {"--grid", "20x10", "--seconds", "0.2", "--timesteps-ms", "10", "--iterations", "2", "--csv", dir + "/s.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("20x10 cloth"), std::string::npos) << r.err;
  EXPECT_EQ(read_csv(dir + "/s.csv").size(), 1u);
}

// The plot's log axes are labelled at 1, 2 and 5 of each decade within the range, so one
// inside a single decade still has numbers; nothing for a range that is not positive.
TEST(SweepReport, LogAxesAreLabelledAtOneTwoAndFiveOfEachDecade) {
  using V = std::vector<double>;
  EXPECT_EQ(app::log_axis_labels(0.3, 30.0), (V{0.5, 1, 2, 5, 10, 20}));
  EXPECT_EQ(app::log_axis_labels(1.5, 9.0), (V{2, 5}));
  EXPECT_EQ(app::log_axis_labels(1.0, 1.0), (V{1}));
  EXPECT_EQ(app::log_axis_labels(2.5, 4.9), V{}) << "between labels";
  const V small = app::log_axis_labels(0.015, 0.06);
  ASSERT_EQ(small.size(), 2u);
  EXPECT_DOUBLE_EQ(small[0], 0.02);
  EXPECT_DOUBLE_EQ(small[1], 0.05);
  EXPECT_EQ(app::log_axis_labels(0.0, 10.0), V{});
  EXPECT_EQ(app::log_axis_labels(5.0, 1.0), V{});
}

// The built-in hands as sweep_scene.hpp describes them, on the default curtain's rest
// rectangle (W x H, left at the world's centre minus W / 2): at 30 Hz from 0.2 s to 2.2 s
// of each 3 s cycle, hand 0 at 45 % of the height sweeping across 80 % of the width and
// back, hand 1 on a circle of radius 0.15 W about (centre, 75 % of the height); both end
// at 2.2 s, and the next cycle starts over.
TEST(SweepScript, TheScriptedHandsFollowTheirDocumentedPaths) {
  const sim::SimDef def = config::Config{}.sim;
  ASSERT_FALSE(sim::pins_on_floor(def.cloth.pin)) << "the default curtain hangs from its top";
  const double w = (def.cloth.columns - 1) * static_cast<double>(def.cloth.spacing);
  const double h = (def.cloth.rows - 1) * static_cast<double>(def.cloth.spacing);
  const double left = def.world.width / 2.0 - w / 2.0, top = def.cloth.top, centre = left + w / 2.0;
  const auto hands = app::scripted_hands(def, 2 * app::kScriptCycleNs);
  std::size_t moves[2] = {0, 0}, ends = 0;
  double x_min = 1e9, x_max = -1e9;
  for (const sim::PointerSample& s : hands) {
    const std::int64_t in_cycle = s.time_ns % app::kScriptCycleNs;
    if (s.kind == sim::SampleKind::end) {
      EXPECT_EQ(in_cycle, 2'200'000'000) << s.time_ns;
      ++ends;
      continue;
    }
    ASSERT_LT(s.source, 2u);
    ++moves[s.source];
    EXPECT_GE(in_cycle, 200'000'000);
    EXPECT_LE(in_cycle, 2'200'000'000);
    EXPECT_EQ(s.action, sim::PointerAction::influence);
    const std::int64_t tick = ((in_cycle - 200'000'000) * 30 + 500'000'000) / 1'000'000'000;
    EXPECT_EQ(in_cycle - 200'000'000, tick * 1'000'000'000 / 30) << "on a 30 Hz tick: " << s.time_ns;
    if (s.source == 0) {
      EXPECT_NEAR(s.y, top + 0.45 * h, 1e-3);
      x_min = std::min(x_min, static_cast<double>(s.x));
      x_max = std::max(x_max, static_cast<double>(s.x));
    } else {
      EXPECT_NEAR(std::hypot(s.x - centre, s.y - (top + 0.75 * h)), 0.15 * w, 1e-3);
    }
  }
  EXPECT_EQ(moves[0], 2u * 61u) << "2 s at 30 Hz, both ends included, in each of two cycles";
  EXPECT_EQ(moves[1], moves[0]);
  EXPECT_EQ(ends, 4u);
  EXPECT_NEAR(x_min, centre - 0.4 * w, 1e-3);
  EXPECT_NEAR(x_max, centre + 0.4 * w, 1e-3);
  // Hand 0 starts at the left end, reaches the right end at 1.2 s, and is back at 2.2 s.
  EXPECT_NEAR(hands.front().x, centre - 0.4 * w, 1e-3);
  EXPECT_EQ(hands.front().time_ns, 200'000'000);
  EXPECT_NEAR(hands[2 * 30].x, centre + 0.4 * w, 1e-3);
  EXPECT_EQ(hands[2 * 30].time_ns, 1'200'000'000);
  // Hand 1 starts at the circle's left point and turns clockwise on screen (y down): over
  // the top first, 0.2 s (0.4 of a turn) in above the centre and right of where it began.
  const sim::PointerSample& start = hands[1];
  const sim::PointerSample& later = hands[2 * 6 + 1];
  ASSERT_EQ(later.time_ns, 400'000'000);
  EXPECT_NEAR(start.x, centre - 0.15 * w, 1e-3);
  EXPECT_NEAR(start.y, top + 0.75 * h, 1e-3);
  EXPECT_LT(later.y, top + 0.75 * h - 0.1 * w);
  EXPECT_GT(later.x, start.x);
}

}  // namespace
}  // namespace curtain::testing
