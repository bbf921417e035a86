// curtain calibrate and curtain monitor as a technician runs them: a synthetic visitor
// whose raw hand is a known transform's inverse of the targets, with a real still hand's
// jitter (from a shipped session), sent by python3-liblo over UDP on loopback or written
// as a pcap; the fitted transform must reproduce the true one over the whole image.
// Monitor's lines must parse as JSON and put each sample where the transform says.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "curtain/input/calibrator.hpp"
#include "curtain/input/homography.hpp"
#include "curtain/input/osc_encode.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "tests/input/calibration_streams.hpp"
#include "tests/support/json.hpp"
#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;
const std::string kPython = "/usr/bin/python3";  // python3-liblo is built for Debian's python

std::string unique(const std::string& name) { return unique_path("calibrate", name); }

// Walking the four corners, or with `per_side` 3 the grid of --points 9.
std::vector<RawSample> visitor(int per_side = 2) {
  const auto jitter =
      still_hand_jitter(std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/reenter.kinectv2osc.pcap");
  EXPECT_GT(jitter.size(), 20u);
  return calibration_stream(jitter, kTrueTransform, input::calibration_targets(640, 480, per_side));
}

// KinectV2-OSC's right hand: /bodies/<id>/joints/HandRight ,fffs x y z "Tracked".
std::vector<std::uint8_t> hand_message(const RawSample& s) {
  return input::OscMessage("/bodies/72057594037928243/joints/HandRight")
      .float32(static_cast<float>(s.x))
      .float32(static_cast<float>(s.y))
      .float32(2.0f)
      .string("Tracked")
      .bytes();
}

std::string write_session(const std::vector<RawSample>& stream, int port) {
  const std::string path = unique("visitor.pcap");
  pcap::PcapWriter writer;
  std::string error;
  EXPECT_TRUE(writer.open(path, error)) << error;
  constexpr std::int64_t kEpoch = 1'767'225'600'000'000'000;
  for (const RawSample& s : stream) {
    pcap::UdpDatagram d;
    d.time_ns = kEpoch + s.time_ns;
    d.src_addr = d.dst_addr = 0x7f000001;
    d.src_port = 50000;
    d.dst_port = static_cast<std::uint16_t>(port);
    d.payload = hand_message(s);
    writer.write(d);
  }
  writer.close();
  return path;
}

// A python3-liblo client sending the stream at its own times (a file of t x y lines).
std::string liblo_sender(const std::vector<RawSample>& stream, int port) {
  const std::string data = unique("visitor.txt");
  std::ofstream out(data);
  for (const RawSample& s : stream) out << s.time_ns << ' ' << s.x << ' ' << s.y << '\n';
  const std::string script = unique("send.py");
  std::ofstream py(script);
  py << "import liblo, sys, time\n"
        "target = liblo.Address('127.0.0.1', "
     << port
     << ", liblo.UDP)\n"
        "start = time.monotonic()\n"
        "for line in open(sys.argv[1]):\n"
        "    t, x, y = line.split()\n"
        "    wait = start + int(t) / 1e9 - time.monotonic()\n"
        "    if wait > 0: time.sleep(wait)\n"
        "    liblo.send(target, '/bodies/72057594037928243/joints/HandRight', ('f', float(x)), ('f', float(y)), ('f', "
        "2.0), 'Tracked')\n";
  return script + "\n" + data;
}

// The transform on the line "mapping.kinectv2.transform = [...]" calibrate prints.
std::optional<input::Homography> printed_transform(const std::string& out) {
  const auto at = out.find("mapping.kinectv2.transform = [");
  if (at == std::string::npos) return std::nullopt;
  std::istringstream in(out.substr(out.find('[', at) + 1));
  input::Homography h{};
  char comma = 0;
  for (std::size_t i = 0; i < 9; ++i) {
    if (!(in >> h[i])) return std::nullopt;
    if (i < 8) in >> comma;
  }
  return h;
}

double worst_gap_over_image(const input::Homography& fitted) {
  const input::Homography to_raw = inverse(kTrueTransform);
  double worst = 0.0;
  for (double wy = 0.0; wy <= 480.0; wy += 20.0) {
    for (double wx = 0.0; wx <= 640.0; wx += 20.0) {
      const auto raw = input::apply(to_raw, wx, wy);
      const auto mapped = input::apply(fitted, raw->x, raw->y);
      if (!mapped) return INFINITY;
      worst = std::max(worst, std::hypot(mapped->x - wx, mapped->y - wy));
    }
  }
  return worst;
}

// The transform goes in with a comment saying what it is (the dialect, when, the
// residual); the keys it replaces (the ranges and mirror) stay as comments, to restore
// by hand; every other line stays as it was.
TEST(Calibrate, FromARecordingWritesTheTransformIntoTheConfigKeepingItsComments) {
  const std::string session = write_session(visitor(), 7000);
  const std::string config = unique("venue.toml");
  {
    std::ofstream out(config);
    out << "# the venue's config: this comment stays\n[mapping.kinectv2]\nmirror = true  # the sensor faces the wall\n"
           "x_min = -1.0\nx_max = 1.0\ngate = \"none\"\n";
  }
  const ProcessResult r =
      run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--config", config, "--session", session}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("target 1 of 4: hold one kinectv2 hand still"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("target 4 of 4 taken"), std::string::npos) << r.err;
  const auto fitted = printed_transform(r.out);
  ASSERT_TRUE(fitted) << r.out;
  EXPECT_LT(worst_gap_over_image(*fitted), 5.0) << "px, over the whole image";
  const std::string written = read_file(config);
  EXPECT_EQ(written.rfind("# the venue's config: this comment stays\n[mapping.kinectv2]\n", 0), 0u) << written;
  EXPECT_NE(
      written.find("\n# mirror = true  # the sensor faces the wall  # replaced by transform (curtain calibrate, "),
      std::string::npos)
      << written;
  EXPECT_NE(written.find("\n# x_min = -1.0  # replaced by transform"), std::string::npos) << written;
  EXPECT_NE(written.find("\n# x_max = 1.0  # replaced by transform"), std::string::npos) << written;
  EXPECT_NE(written.find("\ngate = \"none\"\n"), std::string::npos) << written;
  const std::size_t note = written.find("\n# curtain calibrate --dialect kinectv2, 20");
  ASSERT_NE(note, std::string::npos) << written;
  const std::size_t key = written.find("\ntransform = [", note);
  ASSERT_NE(key, std::string::npos) << written;
  const std::string note_line = written.substr(note + 1, key - note - 1);
  EXPECT_NE(note_line.find(" UTC: 4 points, residual "), std::string::npos) << note_line;
  EXPECT_NE(note_line.find(" px RMS, "), std::string::npos) << note_line;
  EXPECT_NE(r.err.find("commented out mapping.kinectv2.x_min, mapping.kinectv2.x_max, mapping.kinectv2.mirror in "),
            std::string::npos)
      << r.err;
  // The written file loads, and the run maps through the transform.
  EXPECT_EQ(run_process({curtain_bin(), "check-config", config}).exit_code, 0);
}

// --points 9 shows the 3 x 3 grid, row by row, and fits all nine by least squares: the
// log names each target where the grid puts it and the residual the jitter leaves.
TEST(Calibrate, NinePointsWalkTheGridAndPrintTheLeastSquaresResidual) {
  const std::string session = write_session(visitor(3), 7000);
  const std::string out = unique("nine.toml");
  const ProcessResult r = run_process(
      {curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", out, "--session", session, "--points", "9"}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("target 1 of 9: hold one kinectv2 hand still for 1 s at (64, 48) px\n"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("target 5 of 9: hold one kinectv2 hand still for 1 s at (320, 240) px\n"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("target 6 of 9: hold one kinectv2 hand still for 1 s at (576, 240) px\n"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("target 9 of 9 taken"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fit from 9 points, residual "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("four points fit exactly"), std::string::npos) << r.err;
  const auto fitted = printed_transform(r.out);
  ASSERT_TRUE(fitted) << r.out;
  EXPECT_LT(worst_gap_over_image(*fitted), 5.0) << "px, over the whole image";
}

// A venue's config with its mapping in an inline table, reached through a symbolic
// link, with a link planted at F.tmp: the real file gets the transform inside the
// braces and still loads, the link stays a link, and the planted link's victim is
// untouched.
TEST(Calibrate, IntoAnInlineTableThroughALinkedConfigBesideAPlantedTmpLink) {
  const std::string session = write_session(visitor(), 7000);
  const std::string etc = unique("etc");
  std::filesystem::create_directories(etc);
  const std::string real = etc + "/venue.toml", link = unique("venue.toml"), victim = unique("victim");
  const std::string before = "# the venue\n[mapping]\nkinectv2 = { mirror = true }  # faces the wall\n";
  std::ofstream(real) << before;
  std::ofstream(victim) << "precious\n";
  ASSERT_EQ(symlink(real.c_str(), link.c_str()), 0);
  ASSERT_EQ(symlink(victim.c_str(), (link + ".tmp").c_str()), 0);
  const ProcessResult r =
      run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--config", link, "--session", session}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string written = read_file(real);
  EXPECT_EQ(written.rfind("# the venue\n[mapping]\nkinectv2 = { mirror = true, transform = [", 0), 0u) << written;
  EXPECT_NE(written.find("] }  # faces the wall\n"), std::string::npos) << written;
  EXPECT_EQ(run_process({curtain_bin(), "check-config", link}).exit_code, 0) << written;
  // An inline table takes no comment: mirror stays, and the log says so.
  EXPECT_NE(r.err.find("left mapping.kinectv2.mirror in "), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(read_file(victim), "precious\n");
}

// A layout the saver cannot write into (the mapping's table is a value here) is left
// byte for byte, calibrate exits 1, and the transform is still printed for a person to
// paste.
TEST(Calibrate, AConfigThatCannotTakeTheKeyIsLeftAsItWasAndTheTransformIsPrinted) {
  const std::string session = write_session(visitor(), 7000);
  const std::string out = unique("other.toml");
  const std::string before = "# not ours\nmapping = \"kinectv2\"\n";
  std::ofstream(out) << before;
  const ProcessResult r =
      run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", out, "--session", session}, 60s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(out + " was left as it is, because mapping is a value in the file, not a table"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(printed_transform(r.out)) << r.out;
  EXPECT_EQ(read_file(out), before);
}

// The result line goes to stdout, which may be a pipe nobody reads: calibrate still
// writes the file, gives the line a second and ends, whatever the reader does.
TEST(Calibrate, AResultLineToAStdoutNobodyReadsDoesNotHoldItUp) {
  const std::string session = write_session(visitor(), 7000);
  const std::string out = unique("blocked.toml");
  BlockedPipe pipe;
  Background calibrate({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", out, "--session", session},
                       pipe.write_end());
  pipe.close_write_end();
  ASSERT_TRUE(calibrate.wait_for_stderr("wrote mapping.kinectv2.transform", 60s));
  const auto wrote = std::chrono::steady_clock::now();
  const ProcessResult r = calibrate.wait(30s);
  ASSERT_FALSE(r.timed_out) << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - wrote).count(), 3.0);
  EXPECT_NE(read_file(out).find("transform = ["), std::string::npos);
}

TEST(Calibrate, LiveFromALibloClientIntoANewFile) {
  const int port = free_udp_port();
  const std::string out = unique("calibrated.toml");
  Background curtain({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--headless", "--out", out, "--set",
                      "osc.ports=[" + std::to_string(port) + "]", "--timeout-s", "60"});
  ASSERT_TRUE(curtain.wait_for_stderr("target 1 of 4"));
  const std::string sender = liblo_sender(visitor(), port);
  const auto newline = sender.find('\n');
  const ProcessResult sent = run_process({kPython, sender.substr(0, newline), sender.substr(newline + 1)}, 60s);
  ASSERT_EQ(sent.exit_code, 0) << sent.err;
  const ProcessResult r = curtain.wait(30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto fitted = printed_transform(r.out);
  ASSERT_TRUE(fitted) << r.out;
  EXPECT_LT(worst_gap_over_image(*fitted), 5.0);
  const std::string written = read_file(out);
  EXPECT_EQ(written.find("[mapping.kinectv2]\n# curtain calibrate --dialect kinectv2, "), 0u) << written;
  EXPECT_NE(written.find(" UTC: 4 points, residual "), std::string::npos) << written;
  EXPECT_NE(written.find("\ntransform = ["), std::string::npos) << written;
}

TEST(Calibrate, NoHandMeansNoFitAndExitOne) {
  const int port = free_udp_port();
  const std::string out = unique("never.toml");
  const ProcessResult r = run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--headless", "--out", out,
                                       "--set", "osc.ports=[" + std::to_string(port) + "]", "--timeout-s", "1"},
                                      30s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no fit: 0 of 4 targets taken"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("hand heard yet"), std::string::npos) << "the silence note waits 5 s: " << r.err;
  EXPECT_TRUE(read_file(out).empty()) << "nothing is written without a fit";
}

// --timeout-s 1e300 used to give up at once and --hold-s 1e300 to take a target on one
// sample (seconds * 1e9 wrapped past int64). Over 1e9 s is bad usage now, and the longest
// allowed are what they say.
TEST(Calibrate, TheLongestTimeoutAndHoldAreHonoured) {
  const std::string session = write_session(visitor(), 7000);
  ProcessResult r = run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", unique("long.toml"),
                                 "--session", session, "--timeout-s", "1e9"},
                                60s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("target 4 of 4 taken"), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", unique("never.toml"), "--session",
                   session, "--hold-s", "1e9"},
                  60s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no fit: 0 of 4 targets taken"), std::string::npos) << r.err;
  for (const char* option : {"--timeout-s", "--hold-s"}) {
    r = run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", unique("never.toml"), "--session",
                     session, option, "1e300"},
                    60s);
    EXPECT_EQ(r.exit_code, 2) << option << r.err;
    EXPECT_NE(r.err.find(std::string(option) + ": expected seconds in (0, 1e9], got 1e300"), std::string::npos)
        << r.err;
  }
  // An infinite radius would call any moving hand still.
  r = run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", unique("never.toml"), "--session",
                   session, "--still-px", "inf"},
                  60s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--still-px"), std::string::npos) << r.err;
}

// Each refusal is one error line saying what to give instead, and nothing is written.
TEST(Calibrate, EachRefusalSaysWhatToGiveInstead) {
  const std::string out = unique("refused.toml");
  ProcessResult r = run_process({curtain_bin(), "calibrate", "--dialect", "kinect", "--out", out}, 30s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error curtain: calibrate: --dialect 'kinect' is not a dialect; one of synapse, osceleton, "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(", or custom.<name> for a [custom.<name>] table of the config\n"), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2"}, 30s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error curtain: calibrate: say where the transform goes: --out F.toml, or --config F to edit "
                       "that file in place\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Giving up says why: a recording that ends or passes --timeout-s, or a live wait past it,
// each with how many targets were taken; the live one first says what it waits for.
TEST(Calibrate, NoFitSaysWhyItGaveUp) {
  const std::string session = write_session(visitor(), 7000);
  ProcessResult r = run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", unique("short.toml"),
                                 "--session", session, "--timeout-s", "0.5"},
                                60s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("error curtain: calibrate: no fit: 0 of 4 targets taken (the recording ended or passed "
                       "--timeout-s)\n"),
            std::string::npos)
      << r.err;
  const int port = free_udp_port();
  r = run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--headless", "--out", unique("live.toml"),
                   "--set", "osc.ports=[" + std::to_string(port) + "]", "--timeout-s", "0.1", "--points", "9"},
                  30s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("info  curtain: calibrating mapping.kinectv2.transform: 9 targets, inset 10 % from the world "
                       "box's corners; --timeout-s 0.1\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("error curtain: calibrate: no fit: 0 of 9 targets taken (--timeout-s passed)\n"),
            std::string::npos)
      << r.err;
}

// --dialect custom.<name> calibrates the config's [custom.<name>] table, named whole:
// a name that is longer, shorter or absent is refused with the list of what it takes.
TEST(Calibrate, ACustomTableIsCalibratedByItsExactName) {
  const std::string config = std::string(CURTAIN_SOURCE_DIR) + "/config/custom-max.toml";
  const int port = free_udp_port();
  auto calibrate = [&](const std::string& dialect) {
    return run_process(
        {curtain_bin(), "calibrate", "--dialect", dialect, "--config", config, "--out", unique("custom.toml"),
         "--headless", "--set", "osc.ports=[" + std::to_string(port) + "]", "--timeout-s", "0.1"},
        30s);
  };
  ProcessResult r = calibrate("custom.max");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("info  curtain: calibrating custom.max.transform: 4 targets"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no fit: 0 of 4 targets taken (--timeout-s passed)"), std::string::npos) << r.err;
  for (const std::string wrong : {"custom.ma", "custom.maxx", "custom.", "custommax", "max"}) {
    r = calibrate(wrong);
    EXPECT_EQ(r.exit_code, 2) << wrong << ": " << r.err;
    EXPECT_NE(r.err.find("calibrate: --dialect '" + wrong + "' is not a dialect"), std::string::npos)
        << wrong << ": " << r.err;
  }
}

// Live and with no options it waits the default 120 s for four targets; after 5 s with no
// hand it says where to look (once: the next note is 10 s later); a SIGTERM before any
// target is taken ends it with no fit, exit 1, saying it was stopped.
TEST(Calibrate, LiveItWaits120SecondsForFourTargetsSaysWhereToLookWhenSilentAndAStopSaysSo) {
  const int port = free_udp_port();
  Background calibrate({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--headless", "--out",
                        unique("stopped.toml"), "--set", "osc.ports=[" + std::to_string(port) + "]"});
  ASSERT_TRUE(calibrate.wait_for_stderr("--timeout-s 120\n", 20s));
  const std::string note =
      "warn  curtain: calibrate: no kinectv2 hand heard yet; check the bridge sends to this machine's osc.ports "
      "(`curtain monitor` shows what arrives)\n";
  ASSERT_TRUE(calibrate.wait_for_stderr(note, 20s));
  std::this_thread::sleep_for(200ms);  // a dozen passes of its loop, in which no second note may come
  const ProcessResult r = calibrate.stop(SIGTERM);
  const std::size_t first_note = r.err.find(note);
  ASSERT_NE(first_note, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(note, first_note + 1), std::string::npos) << "one note in the first 15 s: " << r.err;
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("calibrating mapping.kinectv2.transform: 4 targets, inset 10 % from the world box's corners; "
                       "--timeout-s 120\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("error curtain: calibrate: no fit: 0 of 4 targets taken (stopped)\n"), std::string::npos)
      << r.err;
}

TEST(Calibrate, BadUsageIsExitTwo) {
  EXPECT_EQ(run_process({curtain_bin(), "calibrate", "--dialect", "kinect", "--out", unique("x.toml")}).exit_code, 2);
  EXPECT_EQ(run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2"}).exit_code, 2) << "nowhere to write";
  EXPECT_EQ(
      run_process({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--out", unique("x.toml"), "--points", "5"})
          .exit_code,
      2);
}

TEST(Monitor, EveryLineIsJsonAndPutsTheHandWhereTheTransformSays) {
  const int port = free_udp_port();
  std::string transform = "[";
  for (std::size_t i = 0; i < 9; ++i) transform += (i ? ", " : "") + std::to_string(kTrueTransform[i]);
  transform += "]";
  Background monitor({curtain_bin(), "monitor", "--duration", "30", "--set", "osc.ports=[" + std::to_string(port) + "]",
                      "--set", "mapping.kinectv2.transform=" + transform, "--set", "mapping.kinectv2.gate=\"depth\"",
                      "--set", "mapping.kinectv2.gate_max_m=1.5"});
  ASSERT_TRUE(monitor.wait_for_stderr("monitor listening"));
  std::vector<RawSample> stream = visitor();
  stream.resize(40);
  const std::string sender = liblo_sender(stream, port);
  const auto newline = sender.find('\n');
  ASSERT_EQ(run_process({kPython, sender.substr(0, newline), sender.substr(newline + 1)}, 60s).exit_code, 0);
  // Not OSC at all, and a message no dialect uses.
  const std::string junk = unique("junk.py");
  std::ofstream(junk) << "import socket\ns = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)\n"
                         "s.sendto(b'/a\\x00X,i\\x00\\x00', ('127.0.0.1', "
                      << port << "))\n";
  ASSERT_EQ(run_process({kPython, junk}).exit_code, 0);
  ASSERT_EQ(run_process({"oscsend", "127.0.0.1", std::to_string(port), "/nobody/sends/this", "i", "1"}).exit_code, 0);
  std::this_thread::sleep_for(500ms);
  const ProcessResult r = monitor.stop(SIGTERM);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int samples = 0, malformed = 0, unknown = 0;
  while (std::getline(lines, line)) {
    const Json j = Json::parse(line);
    const std::string kind = j["kind"].string();
    if (kind == "sample") {
      const double x = j["raw"][0].number(), y = j["raw"][1].number();
      const auto expected = input::apply(kTrueTransform, static_cast<float>(x), static_cast<float>(y));
      ASSERT_TRUE(expected);
      EXPECT_NEAR(j["world"][0].number(), expected->x, 1e-3) << line;
      EXPECT_NEAR(j["world"][1].number(), expected->y, 1e-3) << line;
      EXPECT_EQ(j["dialect"].string(), "kinectv2");
      EXPECT_EQ(j["joint"].string(), "HandRight");
      // z = 2 m is beyond the 1.5 m gate: each sample is shown, and why it did nothing.
      EXPECT_FALSE(j["accepted"].boolean()) << line;
      EXPECT_EQ(j["reason"].string(), "gate") << line;
      EXPECT_DOUBLE_EQ(j["gate_m"].number(), 2.0);
      ++samples;
    } else if (kind == "malformed") {
      EXPECT_EQ(j["address"].string(), "/a");
      ++malformed;
    } else if (kind == "unknown") {
      EXPECT_EQ(j["address"].string(), "/nobody/sends/this");
      EXPECT_EQ(j["tags"].string(), "i");
      EXPECT_TRUE(j["dialect"].is_null());
      ++unknown;
    }
  }
  EXPECT_EQ(samples, 40);
  EXPECT_EQ(malformed, 1);
  EXPECT_EQ(unknown, 1);
}

// A wrong form gets the verdict the log gives: the form its address takes, and the counter
// it went to; a wrong control form is named as control's.
TEST(Monitor, AWrongFormShowsTheFormItsAddressTakesAndItsCounter) {
  const int port = free_udp_port();
  Background monitor(
      {curtain_bin(), "monitor", "--duration", "30", "--set", "osc.ports=[" + std::to_string(port) + "]"});
  ASSERT_TRUE(monitor.wait_for_stderr("monitor listening"));
  const std::string to = std::to_string(port);
  ASSERT_EQ(run_process({"oscsend", "127.0.0.1", to, "/curtain/gravity", "s", "on"}).exit_code, 0);
  ASSERT_EQ(run_process({"oscsend", "127.0.0.1", to, "/curtain/pointer", "sss", "h", "x", "y"}).exit_code, 0);
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  // Both lines printed (an event), then stop.
  auto unknown_lines = [&] {
    const std::string out = monitor.out_so_far();
    std::size_t n = 0;
    for (auto at = out.find("\"kind\": \"unknown\""); at != std::string::npos;
         at = out.find("\"kind\": \"unknown\"", at + 1))
      ++n;
    return n;
  };
  while (unknown_lines() < 2 && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(20ms);
  const ProcessResult r = monitor.stop(SIGTERM);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<Json> unknown;
  for (std::string line; std::getline(lines, line);) {
    Json j = Json::parse(line);
    if (j["kind"].string() == "unknown") unknown.push_back(std::move(j));
  }
  ASSERT_EQ(unknown.size(), 2u) << r.out;
  EXPECT_EQ(unknown[0]["dialect"].string(), "control");
  EXPECT_EQ(unknown[0]["counter"].string(), "osc.unknown_by_dialect.control");
  EXPECT_NE(unknown[0]["form"].string().find("one on/off value"), std::string::npos) << r.out;
  EXPECT_EQ(unknown[1]["dialect"].string(), "pointer");
  EXPECT_EQ(unknown[1]["tags"].string(), "sss");
  EXPECT_EQ(unknown[1]["counter"].string(), "osc.unknown_by_dialect.pointer");
  EXPECT_NE(unknown[1]["form"].string().find(",s id, x y [action]"), std::string::npos) << r.out;
}

// Over a recording monitor ends with one line counting what it read and printed; with
// nothing to read it says why: no ports and no recording, or a recording it cannot open,
// are exit 2, and ports it cannot bind exit 1.
TEST(Monitor, ItsClosingLineCountsWhatItReadAndNothingToMonitorSaysWhy) {
  const std::string session = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.osceleton.pcap";
  ProcessResult r = run_process({curtain_bin(), "monitor", "--session", session}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 572) << "one line per sample";
  EXPECT_NE(r.err.find("info  curtain: monitor: 289 datagrams, 572 lines (0 malformed, 0 unknown, 0 not allowed); 0 "
                       "datagrams dropped by the kernel (the socket buffer was full), 0 lines not printed (stdout did "
                       "not keep up)\n"),
            std::string::npos)
      << r.err;
  r = run_process({curtain_bin(), "monitor", "--set", "osc.ports=[]"}, 30s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error curtain: osc.ports is []: there is nothing to monitor\n"), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "monitor", "--session", "/nonexistent.pcap"}, 30s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error curtain: monitor: /nonexistent.pcap: cannot open: "), std::string::npos) << r.err;
  const int taken = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(taken, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(taken, reinterpret_cast<sockaddr*>(&at), sizeof at), 0);
  socklen_t length = sizeof at;
  ASSERT_EQ(::getsockname(taken, reinterpret_cast<sockaddr*>(&at), &length), 0);
  const std::string port = std::to_string(ntohs(at.sin_port));
  r = run_process({curtain_bin(), "monitor", "--duration", "5", "--set", "osc.ports=[" + port + "]"}, 30s);
  ::close(taken);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("error curtain: no OSC port could be bound (osc.ports [" + port +
                       "] on 127.0.0.1): nothing to monitor\n"),
            std::string::npos)
      << r.err;
}

TEST(Monitor, ASenderOutsideInputAllowIsShownAsNotAllowed) {
  const int port = free_udp_port();
  Background monitor({curtain_bin(), "monitor", "--duration", "30", "--set", "osc.ports=[" + std::to_string(port) + "]",
                      "--set", "input.allow=[\"10.1.2.3\"]"});
  ASSERT_TRUE(monitor.wait_for_stderr("monitor listening"));
  ASSERT_EQ(run_process({"oscsend", "127.0.0.1", std::to_string(port), "/curtain/pointer", "sff", "p", "0.5", "0.5"})
                .exit_code,
            0);
  std::this_thread::sleep_for(300ms);
  const ProcessResult r = monitor.stop(SIGTERM);
  const Json j = Json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(j["kind"].string(), "not_allowed") << r.out;
  EXPECT_EQ(j["address"].string(), "/curtain/pointer");
  EXPECT_EQ(j["tags"].string(), "sff");
}

// A recording through monitor, as fast as it reads: the same lines as live, in order, and
// monitor ends by itself at the file's end (no --duration, no signal).
TEST(Monitor, ARecordingIsReadToItsEndWithTheSameVerdicts) {
  std::vector<RawSample> stream = visitor();
  stream.resize(40);
  const std::string session = write_session(stream, 7000);
  const ProcessResult r = run_process({curtain_bin(), "monitor", "--session", session}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int samples = 0;
  double last_t = -1.0;
  while (std::getline(lines, line)) {
    const Json j = Json::parse(line);
    if (j["kind"].string() != "sample") continue;
    ++samples;
    EXPECT_EQ(j["dialect"].string(), "kinectv2");
    EXPECT_GE(j["t"].number(), last_t) << line;
    last_t = j["t"].number();
  }
  EXPECT_GE(samples, 40) << r.out;
  EXPECT_NE(r.err.find("monitor reading " + session), std::string::npos) << r.err;
}

}  // namespace
}  // namespace curtain::testing
