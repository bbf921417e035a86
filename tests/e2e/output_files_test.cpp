// The files the commands write, from the command line: two options naming one file are
// bad usage (exit 2) before anything is written, however the file is spelt, and the
// state file and screenshots go through a link to its target and never through a link
// planted at a temporary's name.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

namespace fs = std::filesystem;

class OutputFiles : public ::testing::Test {
 protected:
  std::string dir_ = unique_path("output-files", "dir");
  void SetUp() override { fs::create_directories(dir_ + "/sub"); }
  std::string at(const std::string& name) const { return dir_ + "/" + name; }
  static void put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

  // A run that must be refused at once: exit 2, one line naming the clash, `kept` as it was.
  void expect_refused(std::vector<std::string> argv, const std::string& said, const std::string& kept) {
    const std::string before = read_file(kept);
    const auto listed = names();
    argv.insert(argv.begin(), curtain_bin());
    const ProcessResult r = run_process(argv, std::chrono::seconds(30));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(said), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line says why: " << r.err;
    EXPECT_TRUE(read_file(kept) == before) << kept << " was changed";  // not printed: it may be a recording
    EXPECT_EQ(names(), listed) << "nothing was written or moved";
  }
};

const std::vector<std::string> kRun = {"run", "--headless", "--set", "osc.ports=[]", "--stop-at", "0.1"};

std::vector<std::string> run_with(std::vector<std::string> more) {
  std::vector<std::string> argv = kRun;
  argv.insert(argv.end(), more.begin(), more.end());
  return argv;
}

TEST_F(OutputFiles, RecordAndStateOutOnOneFileIsBadUsageAndTheRecordingStays) {
  const std::string recording = at("x.pcap");
  put(recording, "an earlier recording");
  const std::string said = "--record and --state-out name the same file";
  expect_refused(run_with({"--record", recording, "--state-out", recording}), said, recording);
  expect_refused(run_with({"--record", recording, "--state-out", dir_ + "/sub/.././x.pcap"}), said, recording);
  ASSERT_EQ(symlink("x.pcap", at("link.pcap").c_str()), 0);
  expect_refused(run_with({"--record", recording, "--state-out", at("link.pcap")}), said, recording);
  ASSERT_EQ(link(recording.c_str(), at("hard.pcap").c_str()), 0);
  expect_refused(run_with({"--record", at("hard.pcap"), "--state-out", recording}), said, recording);
  // Before either exists: the same place once normalised.
  expect_refused(run_with({"--record", at("new.pcap"), "--state-out", at("sub/../new.pcap")}), said, recording);
  // The name record.keep moves the earlier recording to is the recording's too.
  expect_refused(run_with({"--record", recording, "--state-out", at("x.1.pcap")}),
                 "--record's earlier file " + at("x.1.pcap") + " and --state-out name the same file", recording);
}

// The capture is a real recording, so the clash alone refuses a command that would read
// it (an unreadable capture is refused with exit 2 too, and would hide a missing check).
TEST_F(OutputFiles, EveryOtherPairOfFilesThatCanCollideIsBadUsage) {
  const std::string config = at("site.toml"), capture = at("x.pcap");
  put(config, "# the site\n[cloth]\nrows = 40\n");
  put(capture, read_file(std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.tuio.pcap"));
  expect_refused(run_with({"--record", capture, "--screenshot", capture}),
                 "--record and --screenshot name the same file", capture);
  expect_refused(run_with({"--config", config, "--state-out", config}), "--config and --state-out name the same file",
                 config);
  expect_refused(run_with({"--config", config, "--screenshot", at("sub/../site.toml")}),
                 "--config and --screenshot name the same file", config);
  expect_refused({"replay", capture, "--state-out", capture}, "the capture file and --state-out name the same file",
                 capture);
  expect_refused({"replay", capture, "--config", config, "--screenshot", config},
                 "--config and --screenshot name the same file", config);
  expect_refused({"replay", capture, "--screenshot", capture}, "the capture file and --screenshot name the same file",
                 capture);
  expect_refused({"replay", capture, "--state-out", at("s.json"), "--screenshot", dir_ + "/./s.json"},
                 "--state-out and --screenshot name the same file", capture);
  expect_refused({"sweep", "--csv", at("s.csv"), "--plot", at("s.csv")}, "--csv and --plot name the same file", config);
  expect_refused({"sweep", "--session", capture, "--csv", capture}, "--session and --csv name the same file", capture);
  expect_refused({"calibrate", "--dialect", "kinectv2", "--config", config, "--out", dir_ + "/./site.toml"},
                 "--out names the --config file", config);
  expect_refused({"calibrate", "--dialect", "kinectv2", "--session", capture, "--out", capture},
                 "--out and --session name the same file", capture);
  expect_refused({"calibrate", "--dialect", "kinectv2", "--config", config, "--screenshot", config},
                 "--config and --screenshot name the same file", config);
}

TEST_F(OutputFiles, SweepChecksItsOutputsBeforeItsRunsAndCreatesNeither) {
  put(at("old.csv"), "kept\n");
  chmod(at("old.csv").c_str(), 0444);
  const auto listed = names();
  for (const auto& [csv, plot, said] :
       {std::tuple{at("old.csv"), at("p.png"), std::string("it is read-only")},
        std::tuple{at("new.csv"), at("missing/p.png"), std::string("cannot create a temporary file beside it")}}) {
    const ProcessResult r = run_process({curtain_bin(), "sweep", "--csv", csv, "--plot", plot, "--timesteps-ms", "10",
                                         "--iterations", "1", "--seconds", "0.1"},
                                        std::chrono::seconds(30));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(said), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("runs"), std::string::npos) << "no run started: " << r.err;
  }
  EXPECT_EQ(names(), listed);
  EXPECT_EQ(read_file(at("old.csv")), "kept\n");
}

// A curtain built without the render module (the TSan build tools/test runs these tests
// against) refuses --screenshot and says so; there is nothing of a screenshot to check.
bool lacks_render(const ProcessResult& r) {
  return r.exit_code == 1 && r.err.find("the screenshot needs the render module") != std::string::npos;
}

TEST_F(OutputFiles, TwoWritesToADeviceAreNoClash) {
  const ProcessResult r = run_process({curtain_bin(), "run", "--headless", "--set", "osc.ports=[]", "--stop-at", "0.1",
                                       "--state-out", "/dev/null", "--screenshot", "/dev/null"},
                                      std::chrono::seconds(30));
  if (lacks_render(r)) GTEST_SKIP() << "this curtain has no render module: " << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(OutputFiles, TheStateFileAndScreenshotGoThroughALinkButNeverThroughAPlantedOne) {
  fs::create_directories(at("real"));
  ASSERT_EQ(symlink("real/state.json", at("state.json").c_str()), 0);
  put(at("victim"), "precious\n");
  for (const char* planted : {"state.json.tmp", "real/state.json.tmp", "shot.png.tmp"}) {
    ASSERT_EQ(symlink(at("victim").c_str(), at(planted).c_str()), 0);
  }
  const ProcessResult r = run_process({curtain_bin(), "run", "--headless", "--set", "osc.ports=[]", "--stop-at", "0.1",
                                       "--state-out", at("state.json"), "--screenshot", at("shot.png")},
                                      std::chrono::seconds(30));
  if (lacks_render(r)) GTEST_SKIP() << "this curtain has no render module: " << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(at("victim")), "precious\n");
  EXPECT_TRUE(fs::is_symlink(at("state.json")));
  EXPECT_EQ(read_file(at("real/state.json")).rfind("{\"version\": 1,", 0), 0u) << read_file(at("real/state.json"));
  EXPECT_EQ(read_file(at("shot.png")).substr(1, 3), "PNG");
  EXPECT_EQ(names(), (std::vector<std::string>{"real", "shot.png", "shot.png.tmp", "state.json", "state.json.tmp",
                                               "sub", "victim"}))
      << "no temporary left behind";
}

// A replay whose screenshot cannot be written (its directory does not exist) says so and
// exits 1, and still writes the state file it was asked for.
TEST_F(OutputFiles, AReplaysFailedScreenshotExits1AndTheStateFileIsStillWritten) {
  const std::string session = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.tuio.pcap";
  const ProcessResult r = run_process({curtain_bin(), "replay", session, "--stop-at", "0.5", "--state-out",
                                       at("state.json"), "--screenshot", at("missing/shot.png")},
                                      std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("screenshot failed"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(at("state.json")).rfind("{\"version\": 1,", 0), 0u) << r.err;
}

}  // namespace
}  // namespace curtain::testing
