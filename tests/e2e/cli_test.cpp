// The command line as users and outside tests use it: real processes, real files.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <thread>

#include "tests/support/headless_run.hpp"

namespace curtain::testing {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = temp_dir("cli") + "/" + name;
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

// A headless run with no OSC port (unless `sets` names one) to its end, and its state.
Json run_headless(const std::vector<std::string>& end, const std::vector<std::string>& sets = {},
                  ProcessResult* result = nullptr) {
  const std::string state = temp_dir("cli") + "/state-" + std::to_string(std::rand()) + ".json";
  ProcessResult r = run_process(headless_run_args("[]", state, end, sets), std::chrono::seconds(60));
  if (result) *result = r;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Json::parse(read_file(state));
}

TEST(Cli, StopAtEndsAtExactlyThatSimTimeAndWritesTheStateFile) {
  const Json s = run_headless({"--stop-at", "1.5"});
  EXPECT_EQ(s["version"].number(), 1);
  EXPECT_DOUBLE_EQ(s["sim_time_s"].number(), 1.5);
  EXPECT_EQ(s["substeps"].number(), 100);  // 1.5 s / 15 ms
  EXPECT_EQ(s["particles"].number(), 81 * 57);
  EXPECT_EQ(s["pinned"].number(), 81);
  EXPECT_EQ(s["links_total"].number(), 80 * 57 + 81 * 56);
  EXPECT_EQ(s["links_alive"].number(), 80 * 57 + 81 * 56);
  EXPECT_EQ(s["links_torn"].number(), 0);
  EXPECT_TRUE(s["finite"].boolean());
  EXPECT_TRUE(std::regex_match(s["state_hash"].string(), std::regex("[0-9a-f]{16}")));
  EXPECT_EQ(s["bbox"].array().size(), 4u);
  EXPECT_GE(s["max_strain"].number(), s["rms_strain"].number());
  EXPECT_GT(s["mean_displacement"].number(), 0.0) << "gravity pulls the free rows down a little";
  for (const char* k : {"datagrams", "messages", "malformed", "unknown", "rejected"}) {
    EXPECT_EQ(s["osc"][k].number(), 0) << k;
  }
  for (const char* d : {"synapse", "osceleton", "tuio", "kinectv2", "pointer", "mouse"}) {
    EXPECT_EQ(s["sources.by_dialect"][d].number(), 0) << d;
  }
  EXPECT_EQ(s["resets"].number(), 0);
}

TEST(Cli, StopAtRoundsUpToTheNextSubstep) {
  const Json s = run_headless({"--stop-at", "0.1"}, {"sim.timestep_ms=25"});
  EXPECT_EQ(s["substeps"].number(), 4);  // ceil(100 / 25)
  const Json t = run_headless({"--stop-at", "0.101"}, {"sim.timestep_ms=25"});
  EXPECT_EQ(t["substeps"].number(), 5);
}

TEST(Cli, TwoRunsToTheSameSimTimeEndInTheSameState) {
  const Json a = run_headless({"--stop-at", "1.2"});
  const Json b = run_headless({"--stop-at", "1.2"}, {"sim.threads=2"});
  EXPECT_EQ(a["state_hash"].string(), b["state_hash"].string());
}

TEST(Cli, DurationRunsInRealTime) {
  const auto t0 = std::chrono::steady_clock::now();
  const Json s = run_headless({"--duration", "1"});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(wall, 1.0);
  // Real time: about 1 s of sim time, give or take a substep and the start-up (a
  // sanitizer build, slowdown() times slower, may fall behind by as much).
  EXPECT_GT(s["sim_time_s"].number(), 0.8 / slowdown());
  EXPECT_LT(s["sim_time_s"].number(), 1.2);
}

TEST(Cli, SetChangesTheCloth) {
  const Json s = run_headless({"--stop-at", "0.3"}, {"cloth.columns=10", "cloth.rows=5", "cloth.pin=corners"});
  EXPECT_EQ(s["particles"].number(), 50);
  EXPECT_EQ(s["pinned"].number(), 4);
  EXPECT_EQ(s["links_total"].number(), 9 * 5 + 10 * 4);
}

TEST(Cli, BadSetValueExits2NamingTheKey) {
  ProcessResult r = run_process({curtain_bin(), "run", "--headless", "--stop-at", "1", "--set", "cloth.columns=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cloth.columns: 1 is out of range [2, 4096]"), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "run", "--headless", "--stop-at", "1", "--set", "pointer.forcescale=2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("did you mean 'pointer.force_scale'"), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "run", "--headless", "--set", "sim.timestep_ms=0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sim.timestep_ms"), std::string::npos) << r.err;
}

TEST(Cli, BadUsageExits2) {
  EXPECT_EQ(run_process({curtain_bin(), "run", "--no-such-flag"}).exit_code, 2);
  EXPECT_EQ(run_process({curtain_bin(), "bench", "--grid", "huge"}).exit_code, 2);
}

// `curtain COMMAND... NAME VALUE` is bad usage (exit 2), and stderr says `NAME: says`.
void expect_refused(const std::vector<std::string>& command, const std::string& name, const std::string& value,
                    const std::string& says) {
  std::vector<std::string> argv = {curtain_bin()};
  argv.insert(argv.end(), command.begin(), command.end());
  argv.insert(argv.end(), {name, value, "--set", "osc.ports=[]"});
  const ProcessResult r = run_process(argv, std::chrono::seconds(10));
  EXPECT_EQ(r.exit_code, 2) << command[0] << " " << name << " " << value << ": " << r.err;
  EXPECT_NE(r.err.find(name + ": " + says), std::string::npos) << r.err;
  EXPECT_FALSE(r.timed_out);
}

// Every option that takes seconds becomes int64 ns inside: 1e300 used to wrap into a time
// in the past (`run --duration 1e300` and `--stop-at 1e12` ended at once) and NaN into
// "never". Now anything NaN, infinite, negative or over 1e9 s (31 years) is bad usage.
TEST(Cli, SecondsThatNanosecondsCannotHoldAreBadUsage) {
  const std::string capture = temp_dir("cli") + "/none.pcap";  // never opened: parsing refuses first
  const std::string csv = temp_dir("cli") + "/never.csv";
  struct Option {
    std::vector<std::string> command;
    std::string name;
    bool positive;
  };
  const Option options[] = {
      {{"run", "--headless"}, "--duration", false},
      {{"run", "--headless"}, "--stop-at", false},
      {{"replay", capture}, "--tail", false},
      {{"replay", capture}, "--stop-at", false},
      {{"monitor"}, "--duration", false},
      {{"sweep", "--csv", csv}, "--seconds", true},
      {{"sweep", "--csv", csv}, "--horizon", false},  // 0: whole runs
      {{"calibrate", "--dialect", "kinectv2", "--out", temp_dir("cli") + "/never.toml"}, "--timeout-s", true},
      {{"calibrate", "--dialect", "kinectv2", "--out", temp_dir("cli") + "/never.toml"}, "--hold-s", true},
  };
  for (const Option& o : options) {
    std::vector<std::string> bad = {"1e300", "1e10", "inf", "nan", "-1", "5s"};
    if (o.positive) bad.push_back("0");
    for (const std::string& value : bad) {
      expect_refused(o.command, o.name, value,
                     std::string("expected seconds in ") + (o.positive ? "(0" : "[0") + ", 1e9], got " + value);
    }
  }
}

TEST(Cli, ANumberThatMustBePositiveIsRefusedInOneShortLine) {
  const std::string csv = temp_dir("cli") + "/never-positive.csv";
  struct Option {
    std::vector<std::string> command;
    std::string name;
  };
  const std::vector<Option> options = {
      {{"sweep", "--csv", csv}, "--budget-ms"},
      {{"sweep", "--csv", csv}, "--error-budget"},
      {{"calibrate", "--dialect", "kinectv2", "--out", temp_dir("cli") + "/never.toml"}, "--still-px"},
  };
  for (const Option& o : options) {
    for (const std::string value : {"0", "-0", "-1", "1e-400", "inf", "nan", "2px"}) {
      // The line ends there: no range with the largest double spelt out after it.
      expect_refused(o.command, o.name, value, "expected a finite number above 0, got " + value + "\n");
    }
  }
  EXPECT_FALSE(std::filesystem::exists(csv));
}

// --grid is WxH with 2..4096 particles each way: bench and sweep refuse anything else in
// one line naming the option and what was given, before any run starts.
TEST(Cli, GridIsTwoTo4096EachWayAndAnythingElseIsRefusedInOneLine) {
  const std::string csv = temp_dir("cli") + "/never-grid.csv";
  for (const std::string bad : {"1x2", "2x1", "4097x2", "2x4097", "0x0", "3x", "x3", "3x3y", "3y3", "3 x3", "-2x2"}) {
    ProcessResult r = run_process({curtain_bin(), "bench", "--grid", bad, "--list-simd"}, std::chrono::seconds(10));
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("curtain bench: --grid must be WxH with 2..4096 each, got '" + bad + "'"), std::string::npos)
        << r.err;
    r = run_process({curtain_bin(), "sweep", "--csv", csv, "--grid", bad}, std::chrono::seconds(10));
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("curtain sweep: --grid must be WxH with 2..4096 each, got '" + bad + "'"), std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(csv));
  // The edges themselves are grids: --list-simd then lists and exits 0.
  for (const std::string good : {"2x2", "4096x4096", "2x4096", "4096x2"}) {
    const ProcessResult r =
        run_process({curtain_bin(), "bench", "--grid", good, "--list-simd"}, std::chrono::seconds(10));
    EXPECT_EQ(r.exit_code, 0) << good << ": " << r.err;
    EXPECT_EQ(r.err.find("--grid"), std::string::npos) << r.err;
    EXPECT_FALSE(r.out.empty()) << good;
  }
}

// replay --ports is "any" or a comma-separated list of 1..65535; an empty item (a
// trailing or doubled comma) or a port out of range is bad usage naming the item.
TEST(Cli, ReplayPortsAreAnyOrAListOfOneTo65535) {
  const std::string capture = temp_dir("cli") + "/none-ports.pcap";  // parsing refuses before it is opened
  for (const std::string bad : {"0", "65536", "9000,", ",9000", "9000,,9001", "", "-1", "9000x", "all", "9000,0"}) {
    const ProcessResult r = run_process({curtain_bin(), "replay", capture, "--ports", bad}, std::chrono::seconds(10));
    EXPECT_EQ(r.exit_code, 2) << "'" << bad << "': " << r.err;
    EXPECT_NE(r.err.find("is not a port (1..65535); give \"any\" or a list like 12345,7110"), std::string::npos)
        << "'" << bad << "': " << r.err;
  }
  // Accepted ports get as far as opening the (missing) capture.
  for (const std::string good : {"any", "1", "65535", "1,65535", "7110,9000,12345"}) {
    const ProcessResult r = run_process({curtain_bin(), "replay", capture, "--ports", good}, std::chrono::seconds(10));
    EXPECT_NE(r.exit_code, 0) << good;
    EXPECT_EQ(r.err.find("is not a port"), std::string::npos) << good << ": " << r.err;
    EXPECT_NE(r.err.find("none-ports.pcap"), std::string::npos) << good << ": " << r.err;
  }
}

TEST(Cli, TheLongestDurationIsHonoured) {
  // 1e9 s is 1e18 ns: it neither wraps nor ends the run before its --stop-at.
  const Json s = run_headless({"--duration", "1e9", "--stop-at", "0.3"});
  EXPECT_DOUBLE_EQ(s["sim_time_s"].number(), 0.3);
  ProcessResult r;
  const std::string state = temp_dir("cli") + "/replay-tail.json";
  r = run_process({curtain_bin(), "replay", std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.tuio.pcap",
                   "--tail", "1e9", "--stop-at", "0.3", "--state-out", state});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(Json::parse(read_file(state))["sim_time_s"].number(), 0.3);
}

TEST(Cli, VersionHelpAndBareConfigSayWhatTheyAre) {
  ProcessResult r = run_process({curtain_bin(), "--version"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "curtain " + std::string(CURTAIN_VERSION) + "\n");
  r = run_process({curtain_bin(), "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Usage: curtain [OPTIONS] [SUBCOMMAND]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--version"), std::string::npos) << r.out;
  r = run_process({curtain_bin(), "replay", "--help"});
  EXPECT_NE(r.out.find("Usage: curtain replay"), std::string::npos) << r.out;
  // `curtain config` alone does nothing it could guess: it says what it can do.
  r = run_process({curtain_bin(), "config"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("Usage: curtain config [OPTIONS]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--print-defaults"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Cli, RunIsTheDefaultSubcommand) {
  const std::string state = temp_dir("cli") + "/default.json";
  ProcessResult r =
      run_process({curtain_bin(), "--headless", "--stop-at", "0.15", "--set", "osc.ports=[]", "--state-out", state});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(read_file(state))["substeps"].number(), 10);
}

TEST(Cli, ConfigFileIsRead) {
  const std::string cfg = write_temp("small.toml", "[cloth]\ncolumns = 12\nrows = 6\n");
  const Json s = run_headless({"--stop-at", "0.15", "--config", cfg});
  EXPECT_EQ(s["particles"].number(), 72);
}

TEST(Cli, SigtermShutsDownCleanlyAndWritesTheState) {
  const std::string state = temp_dir("cli") + "/sigterm.json";
  std::remove(state.c_str());
  auto run = start_headless(headless_run_args("[]", state, {}, {}));
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ProcessResult r;
  const Json s = state_after_sigterm(*run, state, &r);
  EXPECT_NE(r.err.find("shutting down"), std::string::npos) << r.err;
  EXPECT_GT(s["substeps"].number(), 10);
}

TEST(Cli, CheckConfigExitCodesAndPositions) {
  const std::string good = write_temp("good.toml", "[cloth]\ncolumns = 40\n");
  const std::string bad = write_temp("bad.toml", "[cloth]\ncolumns = 40\n\n[pointer]\nforce_scale = -1\n");
  ProcessResult r = run_process({curtain_bin(), "check-config", good});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_process({curtain_bin(), "check-config", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad + ":5:15: pointer.force_scale: -1.0 is out of range [0, 100]"), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "check-config", "/nonexistent.toml"});
  EXPECT_EQ(r.exit_code, 2);
}

// --print-effective: each key's value as a run would use it and where it was set: the
// tuned file over the config file, --set over both, the rest defaults.
// A bad tuned file: check-config says so and exits 2 though the config itself is ok (curtain
// would start without the tuned values); --print-effective says it leaves it out and prints
// the rest, exit 0. A bad config is exit 2 for both.
TEST(Cli, ABadTunedFileFailsCheckConfigButNotPrintEffective) {
  const std::string config = write_temp("with-tuned.toml", "[config]\ntuned_path = \"bad-tuned.toml\"\n");
  write_temp("bad-tuned.toml", "[sim]\ntimestep_ms = 0\n");
  const std::string says =
      "bad-tuned.toml:2:15: sim.timestep_ms: 0.0 is out of range [0.1, 100] (the tuned file is "
      "left out";
  ProcessResult r = run_process({curtain_bin(), "check-config", config});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(says + " when curtain starts)\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(config + ": ok\n"), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "config", "--print-effective", "--config", config});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(says + ")\n"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("timestep_ms"), std::string::npos) << r.out;
  const std::string bad = write_temp("bad-itself.toml", "[sim]\ntimestep_ms = 0\n");
  for (const std::vector<std::string>& command :
       std::vector<std::vector<std::string>>{{"check-config", bad}, {"config", "--print-effective", "--config", bad}}) {
    std::vector<std::string> argv = {curtain_bin()};
    argv.insert(argv.end(), command.begin(), command.end());
    r = run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find("bad-itself.toml:2:15: sim.timestep_ms: 0.0 is out of range [0.1, 100]\n"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find(": ok"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(Cli, PrintEffectiveShowsEachLayerWhereItWasSet) {
  const std::string cfg = write_temp(
      "effective.toml", "[cloth]\ncolumns = 50\n[tear]\ndistance = 60.0\n[config]\ntuned_path = \"tuned.toml\"\n");
  const std::string tuned = write_temp("tuned.toml", "[tear]\ndistance = 80.0\n");
  const ProcessResult r =
      run_process({curtain_bin(), "config", "--print-effective", "--config", cfg, "--set", "pointer.force_scale=0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("columns = 50    # " + cfg + ":2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("distance = 80.0    # " + tuned + ":2"), std::string::npos) << "the tuned file wins:\n" << r.out;
  EXPECT_NE(r.out.find("force_scale = 0.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rows = 57"), std::string::npos) << "a default: " << r.out;
}

TEST(Cli, PrintDefaultsIsAValidConfig) {
  ProcessResult r = run_process({curtain_bin(), "config", "--print-defaults"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("[cloth]"), std::string::npos);
  EXPECT_NE(r.out.find("columns = 81"), std::string::npos);
  const std::string path = write_temp("defaults.toml", r.out);
  EXPECT_EQ(run_process({curtain_bin(), "check-config", path}).exit_code, 0);
}

TEST(Cli, BenchPrintsTheContractLine) {
  ProcessResult r = run_process({curtain_bin(), "bench", "--grid", "80x56", "--iterations", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;
  const std::regex line(R"(curtain,80,56,3,(\d+),([0-9.]+),([0-9.]+)\n)");
  ASSERT_TRUE(std::regex_match(r.out, m, line)) << r.out;
  EXPECT_EQ(std::stoi(m[1]), 147);  // max(10, 1300000 / 8824)
  const double ns_step = std::stod(m[2]), ns_link = std::stod(m[3]);
  EXPECT_GT(ns_step, 0.0);
  EXPECT_NEAR(ns_link, ns_step / (8824.0 * 3), 0.01 * ns_link + 0.001);
  r = run_process(
      {curtain_bin(), "bench", "--grid", "256x256", "--iterations", "10", "--threads", "2", "--steps", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("curtain,256,256,10,3,", 0), 0u) << r.out;
}

// With no options bench times the 256x256 cloth at K=3, one thread, exact links, on the
// peers' schedule: max(10, 1300000 / 130560) = 10 steps a block, after 10 warm-up steps and
// over 5 blocks, which its summary line on stderr counts.
TEST(Cli, BenchDefaultsAreThePeersSceneAndItsSummarySaysWhatRan) {
  const ProcessResult r = run_process({curtain_bin(), "bench"}, std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("curtain,256,256,3,10,", 0), 0u) << r.out;
  EXPECT_NE(r.err.find("# curtain 256x256 K=3 threads=1 pointers=0 simd="), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" link_solve=exact: links 130560 -> 130560 live (tears 0), steps run 60, blocks ns/step min "),
            std::string::npos)
      << r.err;
}

// Each bench range's edge runs and the value past it is bad usage.
TEST(Cli, BenchRangesRunAtTheirEdgesAndRefusePastThem) {
  ProcessResult r = run_process({curtain_bin(), "bench", "--grid", "2x2", "--steps", "1", "--iterations", "1000",
                                 "--pointers", "1024", "--link-solve", "approximate"},
                                std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("curtain,2,2,1000,1,", 0), 0u) << r.out;
  EXPECT_NE(r.err.find("# curtain 2x2 K=1000 threads=1 pointers=1024 simd="), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" link_solve=approximate: links 4 -> 4 live (tears 0), steps run 15,"), std::string::npos)
      << r.err;
  r = run_process({curtain_bin(), "bench", "--grid", "2x2", "--steps", "1", "--iterations", "1", "--threads", "64"},
                  std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("curtain,2,2,1,1,", 0), 0u) << r.out;
  EXPECT_NE(r.err.find("# curtain 2x2 K=1 threads=64 pointers=0 "), std::string::npos) << r.err;
  const std::vector<std::vector<std::string>> bad = {
      {"--iterations", "0"}, {"--iterations", "1001"}, {"--steps", "0"},     {"--steps", "100000001"},
      {"--threads", "0"},    {"--threads", "65"},      {"--pointers", "-1"}, {"--link-solve", "fast"},
  };
  for (const auto& option : bad) {
    r = run_process({curtain_bin(), "bench", "--grid", "2x2", "--steps", "1", option[0], option[1]},
                    std::chrono::seconds(10));
    EXPECT_EQ(r.exit_code, 2) << option[0] << " " << option[1] << ": " << r.err;
    EXPECT_NE(r.err.find(option[0]), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(Cli, BenchWithPointersPrintsTheSameLine) {
  // The hands change what is timed, not the line: same fields, same link count.
  ProcessResult r = run_process({curtain_bin(), "bench", "--grid", "80x56", "--iterations", "3", "--pointers", "16"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;
  const std::regex line(R"(curtain,80,56,3,(\d+),([0-9.]+),([0-9.]+)\n)");
  ASSERT_TRUE(std::regex_match(r.out, m, line)) << r.out;
  EXPECT_EQ(std::stoi(m[1]), 147);
  EXPECT_NEAR(std::stod(m[3]), std::stod(m[2]) / (8824.0 * 3), 0.01 * std::stod(m[3]) + 0.001);
  EXPECT_NE(r.err.find("pointers=16"), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "bench", "--grid", "80x56", "--steps", "2", "--pointers", "1025"});
  EXPECT_EQ(r.exit_code, 2) << r.out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    lines.push_back(text.substr(start, end - start));
  }
  return lines;
}

TEST(Cli, BenchRunsEveryVectorTargetThisCpuHasAndRefusesOthers) {
  ProcessResult r = run_process({curtain_bin(), "bench", "--list-simd"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> targets = lines_of(r.out);
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(targets.back(), "scalar");
  for (const std::string& t : targets) {
    r = run_process({curtain_bin(), "bench", "--grid", "80x56", "--steps", "2", "--simd", t});
    ASSERT_EQ(r.exit_code, 0) << t << ": " << r.err;
    EXPECT_EQ(r.out.rfind("curtain,80,56,3,2,", 0), 0u) << r.out;
    EXPECT_NE(r.err.find("simd=" + t + " link_solve=exact:"), std::string::npos) << r.err;
  }
  // The default is the best target; a name this machine lacks is refused, naming the
  // ones it has; an unknown name is a usage error.
  r = run_process({curtain_bin(), "bench", "--grid", "80x56", "--steps", "2"});
  EXPECT_NE(r.err.find("simd=" + targets.front() + " link_solve=exact:"), std::string::npos) << r.err;
#if defined(__aarch64__)
  r = run_process({curtain_bin(), "bench", "--simd", "avx2"});
#else
  r = run_process({curtain_bin(), "bench", "--simd", "neon"});
#endif
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not available here"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" scalar"), std::string::npos) << r.err;
  EXPECT_EQ(run_process({curtain_bin(), "bench", "--simd", "avx1024"}).exit_code, 2);
}

// The live server on every target: the log names the target once, and the state after
// the same sim time is the same bits.
TEST(Cli, EveryVectorTargetEndsInTheSameStateAndTheLogSaysWhichRan) {
  const std::vector<std::string> targets = lines_of(run_process({curtain_bin(), "bench", "--list-simd"}).out);
  ASSERT_FALSE(targets.empty());
  ProcessResult r;
  const Json automatic = run_headless({"--stop-at", "0.5"}, {}, &r);
  EXPECT_NE(r.err.find("sim: kernels on " + targets.front() + " (sim.simd = \"auto\")"), std::string::npos) << r.err;
  for (const std::string& t : targets) {
    const Json forced = run_headless({"--stop-at", "0.5"}, {"sim.simd=" + t}, &r);
    EXPECT_EQ(forced["state_hash"].string(), automatic["state_hash"].string()) << t;
    const std::string line = "sim: kernels on " + t + " (forced by sim.simd)";
    const std::size_t at = r.err.find(line);
    EXPECT_NE(at, std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(line, at + 1), std::string::npos) << "logged once: " << r.err;
  }
}

TEST(Cli, BindingBeyondLoopbackWarnsAndNamesTheAllowLists) {
  const int port = free_udp_port();
  ProcessResult r;
  run_headless({"--duration", "0.3"}, {"osc.bind=0.0.0.0", "osc.ports=" + port_list(port)}, &r);
  const std::size_t warning = r.err.find("warn");
  ASSERT_NE(warning, std::string::npos) << r.err;
  const std::string line = r.err.substr(warning, r.err.find('\n', warning) - warning);
  EXPECT_NE(line.find("0.0.0.0"), std::string::npos) << line;
  EXPECT_NE(line.find("input.allow"), std::string::npos) << line;
  EXPECT_NE(line.find("control.allow"), std::string::npos) << line;
  // On loopback (the default) there is nothing to warn about.
  ProcessResult quiet;
  run_headless({"--duration", "0.3"}, {"osc.ports=" + port_list(free_udp_port())}, &quiet);
  EXPECT_EQ(quiet.err.find("not loopback"), std::string::npos) << quiet.err;
}

// Loopback is all of 127/8, and only it: 127.1.2.3 is quiet, 126.255.255.255 and 128.0.0.1
// (an address this machine does not have: the run goes on, only the mouse drives it) warn.
TEST(Cli, LoopbackIsAllOf127SlashEightAndNothingBesideIt) {
  ProcessResult r;
  run_headless({"--duration", "0.2"}, {"osc.bind=127.1.2.3", "osc.ports=" + port_list(free_udp_port())}, &r);
  EXPECT_EQ(r.err.find("not loopback"), std::string::npos) << r.err;
  for (const std::string address : {"126.255.255.255", "128.0.0.1"}) {
    run_headless({"--duration", "0.2"}, {"osc.bind=" + address, "osc.ports=" + port_list(free_udp_port())}, &r);
    EXPECT_NE(r.err.find("warn  curtain: osc.bind is " + address +
                         ", not loopback: anyone on that network can send input. Limit it with input.allow; control "
                         "is limited to control.allow\n"),
              std::string::npos)
        << r.err;
  }
}

}  // namespace
}  // namespace curtain::testing
