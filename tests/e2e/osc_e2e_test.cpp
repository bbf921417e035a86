// End to end with clients we did not write: curtain runs headless on free loopback ports;
// liblo (python3-liblo through tools/synthetic_bridge.py, oscsend, oscdump) talks to it;
// tcpdump captures it. Assertions come from the state file and the outside tools.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "curtain/input/osc_encode.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "tests/support/headless_run.hpp"
#include "tests/support/json.hpp"
#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

const std::string kPython = "/usr/bin/python3";  // python3-liblo is built for Debian's python

std::string bridge() { return std::string(CURTAIN_SOURCE_DIR) + "/tools/synthetic_bridge.py"; }

struct Ports {
  int synapse = free_udp_port();
  int osceleton = free_udp_port();
  int tuio = free_udp_port();
  // osc.ports's value, and the --set that gives it.
  std::string value() const {
    return "[" + std::to_string(synapse) + "," + std::to_string(osceleton) + "," + std::to_string(tuio) + "]";
  }
  std::string list() const { return "osc.ports=" + value(); }
  int for_dialect(const std::string& d) const { return d == "osceleton" ? osceleton : d == "tuio" ? tuio : synapse; }
};

std::string unique(const std::string& name) { return unique_path("e2e", name); }

// Starts curtain headless until sim time `stop_at`, with extra --set values.
std::unique_ptr<Background> start_curtain(const Ports& ports, double stop_at, const std::string& state,
                                          const std::vector<std::string>& sets, const std::string& record = "") {
  return start_headless(headless_run_args(ports.value(), state, {"--stop-at", std::to_string(stop_at)}, sets, record));
}

ProcessResult run_bridge(const std::string& dialect, int port, std::vector<std::string> extra) {
  std::vector<std::string> argv = {kPython, bridge(), "--dialect", dialect, "--port", std::to_string(port)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return run_process(argv, 30s);
}

double baseline_displacement() {
  static double value = -1.0;
  if (value < 0) {
    Ports ports;
    const std::string state = unique("baseline.json");
    auto c = start_curtain(ports, 3.0, state, {});
    value = state_at_end(*c, state)["mean_displacement"].number();
  }
  return value;
}

class Bridges : public ::testing::TestWithParam<std::string> {};

// A fast hand sweep from each bridge moves and tears the curtain, and is counted as that
// dialect's two hands.
TEST_P(Bridges, HandSweepMovesAndTearsTheCurtain) {
  const std::string dialect = GetParam();
  Ports ports;
  const std::string state = unique(dialect + ".json");
  // tear.distance 30 (not 50): a loaded machine delivers the bridge's samples in bursts,
  // the One Euro filter then lags, and at 50 px the same sweep tore 15-35 links when quiet
  // and once none under load. The test is about the bridge driving the cloth, not the margin.
  auto c = start_curtain(ports, 3.5, state, {"tear.distance=30"});
  const ProcessResult b = run_bridge(dialect, ports.for_dialect(dialect), {"--duration", "2.5", "--speed", "3"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const Json s = state_at_end(*c, state);
  EXPECT_GT(s["mean_displacement"].number(), baseline_displacement() + 20.0);
  EXPECT_GT(s["links_torn"].number(), 0) << "a fast sweep tears";
  const std::string key = dialect == "kinectv2" ? "kinectv2" : dialect;
  for (const char* d : {"synapse", "osceleton", "tuio", "kinectv2", "pointer", "mouse"}) {
    EXPECT_EQ(s["sources.by_dialect"][d].number(), d == key ? 2 : 0) << d;
  }
  EXPECT_EQ(s["osc.malformed"].number(), 0);
  EXPECT_EQ(s["osc.unknown"].number(), 0);
  EXPECT_GT(s["osc.messages"].number(), 100);
}

INSTANTIATE_TEST_SUITE_P(Liblo, Bridges, ::testing::Values("synapse", "osceleton", "tuio", "kinectv2"));

TEST(Keepalive, SynapseKeepalivesReachOscdump) {
  const int dump_port = free_udp_port();
  const std::string dump_out = unique("oscdump.txt");
  Background dump({"sh", "-c", "exec oscdump -L " + std::to_string(dump_port) + " > " + dump_out});
  std::this_thread::sleep_for(300ms);
  Ports ports;
  const std::string state = unique("keepalive.json");
  auto c = start_curtain(ports, 2.6, state, {"osc.synapse_keepalive=\"127.0.0.1:" + std::to_string(dump_port) + "\""});
  EXPECT_EQ(c->wait(30s).exit_code, 0);
  std::this_thread::sleep_for(200ms);
  dump.stop(SIGTERM);
  const std::string text = read_file(dump_out);
  // Sent at start and every 2 s: two rounds within 2.6 s, one message per joint.
  auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("/righthand_trackjointpos i 3"), 2u) << text;
  EXPECT_EQ(count("/lefthand_trackjointpos i 3"), 2u) << text;
}

// The name --record gives the file `index` rotations back: visit.pcap → visit.1.pcap.
std::string app_rotated(const std::string& path, int index) {
  if (index == 0) return path;
  const std::size_t dot = path.find_last_of('.');
  return path.substr(0, dot) + "." + std::to_string(index) + path.substr(dot);
}

std::uint64_t records_in(const std::string& path, std::uint64_t* markers = nullptr) {
  pcap::PcapReader reader;
  std::string error;
  EXPECT_TRUE(reader.open(path, error)) << error;
  pcap::UdpDatagram d;
  std::uint64_t records = 0;
  while (reader.next(d)) {
    ++records;
    if (markers && pcap::parse_origin_marker(d)) ++*markers;
  }
  return records;
}

// Settings the network thread uses (the keep-alive target) changed over OSC while it
// records a streaming bridge: the change reaches that thread (posted to it, never read
// across threads; the tsan preset runs this test) and takes effect from the next round.
TEST(Keepalive, ATargetChangedLiveTakesEffectWhileRecording) {
  const int port_a = free_udp_port(), port_b = free_udp_port();
  const std::string out_a = unique("oscdump-a.txt"), out_b = unique("oscdump-b.txt");
  Background dump_a({"sh", "-c", "exec oscdump -L " + std::to_string(port_a) + " > " + out_a});
  Background dump_b({"sh", "-c", "exec oscdump -L " + std::to_string(port_b) + " > " + out_b});
  std::this_thread::sleep_for(300ms);
  Ports ports;
  const std::string state = unique("keepalive-live.json"), pcap = unique("keepalive-live.pcap");
  auto c =
      start_curtain(ports, 5.5, state, {"osc.synapse_keepalive=\"127.0.0.1:" + std::to_string(port_a) + "\""}, pcap);
  std::thread bridge([&] { run_bridge("synapse", ports.synapse, {"--duration", "4"}); });
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (read_file(out_a).find("_trackjointpos") == std::string::npos && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_NE(read_file(out_a).find("_trackjointpos"), std::string::npos) << "the first round went to A";
  EXPECT_EQ(run_process({"oscsend", "127.0.0.1", std::to_string(ports.synapse), "/curtain/set", "ss",
                         "osc.synapse_keepalive", "\"127.0.0.1:" + std::to_string(port_b) + "\""})
                .exit_code,
            0);
  bridge.join();
  const Json s = state_at_end(*c, state);
  std::this_thread::sleep_for(200ms);
  dump_a.stop(SIGTERM);
  dump_b.stop(SIGTERM);
  auto count = [](const std::string& text, const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(read_file(out_a), "/righthand_trackjointpos i 3"), 1u) << "only the round before the change";
  EXPECT_GE(count(read_file(out_b), "/righthand_trackjointpos i 3"), 1u) << "the rounds after it";
  EXPECT_GT(s["osc.datagrams"].number(), 50);
  EXPECT_EQ(static_cast<double>(records_in(pcap)), s["osc.datagrams"].number() + 1)
      << "every datagram recorded while the settings changed, and the marker";
}

TEST(Control, MessagesFromOutsideTheAllowListAreRejected) {
  Ports ports;
  const std::string state = unique("rejected.json");
  // Stopped by SIGTERM once the first rejection is logged, not at a fixed sim time: three
  // oscsend runs on a loaded machine (or under TSan) can take longer than a short run.
  auto c = start_curtain(ports, 120, state, {"control.allow=[\"10.1.2.3\"]"});
  for (const char* path : {"/curtain/reset", "/curtain/status"}) {
    EXPECT_EQ(run_process({"oscsend", "127.0.0.1", std::to_string(ports.synapse), path}).exit_code, 0);
  }
  run_process({"oscsend", "127.0.0.1", std::to_string(ports.synapse), "/curtain/gravity", "i", "0"});
  // The operator sees them, rate-limited: at most one line per 10 s (and one at exit for
  // what came after it), with the count and the newest sender.
  const std::string said = " control request(s) rejected: the sender is not in control.allow (the last: ";
  EXPECT_TRUE(c->wait_for_stderr(said, 30s)) << udp_port_report({ports.synapse, ports.osceleton, ports.tuio});
  std::this_thread::sleep_for(300ms);  // the last datagram, already sent, reaches the network thread
  const ProcessResult r = c->stop(SIGTERM);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int lines = 0;
  double counted = 0;
  for (std::size_t at = r.err.find(said); at != std::string::npos; at = r.err.find(said, at + 1)) {
    ++lines;
    const std::size_t start = r.err.rfind(' ', at - 1) + 1;
    counted += std::stod(r.err.substr(start, at - start));
  }
  EXPECT_GE(lines, 1) << r.err;
  EXPECT_LE(lines, 2) << r.err;
  EXPECT_EQ(counted, 3) << r.err;
  EXPECT_NE(r.err.find("/curtain/gravity from 127.0.0.1:"), std::string::npos) << r.err;
  const Json s = Json::parse(read_file(state));
  EXPECT_EQ(s["osc.rejected"].number(), 3);
  EXPECT_EQ(s["osc.control"].number(), 0);
  EXPECT_EQ(s["resets"].number(), 0);
  EXPECT_TRUE(s["gravity_enabled"].boolean());
}

TEST(Control, AllowedResetGravityAndStatusAreHonoured) {
  Ports ports;
  const std::string state = unique("control.json");
  auto c = start_curtain(ports, 2.5, state, {});
  EXPECT_EQ(run_process({"oscsend", "127.0.0.1", std::to_string(ports.osceleton), "/curtain/reset"}).exit_code, 0);
  EXPECT_EQ(run_process({"oscsend", "127.0.0.1", std::to_string(ports.tuio), "/curtain/gravity", "i", "0"}).exit_code,
            0);
  const ProcessResult status = run_process({kPython, bridge(), "--port", std::to_string(ports.synapse), "--control",
                                            "/curtain/status", "--wait-reply", "2"});
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_EQ(status.out.rfind("/curtain/status ", 0), 0u) << status.out;
  EXPECT_NE(status.out.find("\"state_hash\""), std::string::npos) << "the reply carries the state summary";
  const ProcessResult set = run_process({kPython, bridge(), "--port", std::to_string(ports.synapse), "--control",
                                         "/curtain/set", "--args", "s:pointer.force_scale", "s:0.5"});
  EXPECT_EQ(set.exit_code, 0);
  const ProcessResult r = c->wait(60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The log says who did what.
  EXPECT_NE(r.err.find("cloth restarted (/curtain/reset from 127.0.0.1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gravity off (/curtain/gravity from 127.0.0.1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": pointer.force_scale: 1.0 -> 0.5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/curtain/set from 127.0.0.1:"), std::string::npos) << r.err;
  const Json s = Json::parse(read_file(state));
  EXPECT_EQ(s["osc.control"].number(), 4);
  EXPECT_EQ(s["resets"].number(), 1);
  EXPECT_FALSE(s["gravity_enabled"].boolean());
}

TEST(Listening, APortThatCannotBeBoundIsLoggedAndTheOthersWork) {
  Ports ports;
  // Hold the Synapse port with another socket first.
  const std::string holder = unique("holder.py");
  {
    std::ofstream f(holder);
    f << "import socket, time\ns = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)\n"
      << "s.bind(('127.0.0.1', " << ports.synapse << "))\ntime.sleep(8)\n";
  }
  Background hold({kPython, holder});
  std::this_thread::sleep_for(300ms);
  const std::string state = unique("busy.json");
  auto c = start_curtain(ports, 3.0, state, {});
  run_bridge("osceleton", ports.osceleton, {"--duration", "1.5"});
  const ProcessResult r = c->wait(30s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("cannot listen on 127.0.0.1:" + std::to_string(ports.synapse)), std::string::npos) << r.err;
  EXPECT_EQ(Json::parse(read_file(state))["sources.by_dialect.osceleton"].number(), 2);
}

// --- recording and replay -------------------------------------------------------------

TEST(Record, LiveRunFedByLibloReplaysToTheSameHash) {
  Ports ports;
  const std::string state = unique("live.json"), replayed = unique("replayed.json");
  const std::string pcap = unique("live.pcap");
  // A generous max_substeps: a stall of the loaded test machine must not drop time, which
  // would void the guarantee this test checks.
  auto c = start_curtain(ports, 4.0, state, {"sim.max_substeps=1000"}, pcap);
  run_bridge("osceleton", ports.osceleton, {"--duration", "1.5", "--speed", "2"});
  run_bridge("tuio", ports.tuio, {"--duration", "1.0", "--speed", "3"});
  run_process({"oscsend", "127.0.0.1", std::to_string(ports.synapse), "/curtain/gravity", "i", "0"});
  const Json live = state_at_end(*c, state);
  ASSERT_EQ(live["dropped_time_s"].number(), 0.0) << "the guarantee holds only when no time was dropped";
  // No --set osc.ports: the recording's marker says which (random) ports the run
  // listened on, and the replay listens on those.
  ProcessResult r = run_process(
      {curtain_bin(), "replay", pcap, "--stop-at", "4", "--state-out", replayed, "--set", "sim.max_substeps=1000"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("was recorded listening on [" + std::to_string(ports.synapse) + ", "), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("were skipped"), std::string::npos) << r.err;
  const Json rep = Json::parse(read_file(replayed));
  EXPECT_EQ(live["state_hash"].string(), rep["state_hash"].string());
  EXPECT_EQ(live["substeps"].number(), rep["substeps"].number());
  EXPECT_EQ(live["osc.datagrams"].number(), rep["osc.datagrams"].number());
  EXPECT_EQ(live["sources.seen"].number(), rep["sources.seen"].number());
  EXPECT_FALSE(rep["gravity_enabled"].boolean()) << "the recorded control message replays too";
  // tcpdump and tshark read the file as it is.
  r = run_process({"tcpdump", "-nn", "-r", pcap});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("> 127.0.0.1." + std::to_string(ports.osceleton) + ": UDP"), std::string::npos);
  r = run_process(
      {"tshark", "-r", pcap, "--enable-heuristic", "osc_udp", "-T", "fields", "-e", "osc.message.header.path"});
  EXPECT_NE(r.out.find("/joint"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("/tuio/2Dcur"), std::string::npos);
}

// Adaptive quality: a level forced over OSC (/curtain/quality, the operator's and the
// tests' hook) and any the controller makes itself are in the recording, and the replay
// makes them at the same boundaries: the same hash, the same time at each level.
TEST(Quality, LevelChangesReplayToTheSameHash) {
  Ports ports;
  const std::string state = unique("quality-live.json"), replayed = unique("quality-replayed.json");
  const std::string pcap = unique("quality-live.pcap");
  const std::vector<std::string> sets = {"sim.quality=\"adaptive\"", "sim.max_substeps=1000",
                                         "sim.ladder=[[15, 3], [20, 2], [30, 1, \"approximate\"]]"};
  auto c = start_curtain(ports, 4.0, state, sets, pcap);
  run_bridge("tuio", ports.tuio, {"--duration", "1.0", "--speed", "3"});
  run_process({"oscsend", "127.0.0.1", std::to_string(ports.synapse), "/curtain/quality", "i", "2"});
  run_bridge("tuio", ports.tuio, {"--duration", "0.8", "--speed", "3"});
  run_process({"oscsend", "127.0.0.1", std::to_string(ports.synapse), "/curtain/quality", "i", "1"});
  run_bridge("tuio", ports.tuio, {"--duration", "0.5", "--speed", "3"});
  const Json live = state_at_end(*c, state);
  ASSERT_EQ(live["dropped_time_s"].number(), 0.0) << "the guarantee holds only when no time was dropped";
  EXPECT_GE(live["quality.changes"].number(), 2);
  EXPECT_GT(live["quality.seconds_at_level"][2].number(), 0.0) << "the forced level ran";
  EXPECT_EQ(live["quality.level"].number(), 1);
  std::vector<std::string> argv = {curtain_bin(), "replay", pcap, "--stop-at", "4", "--state-out", replayed};
  for (const std::string& s : sets) argv.insert(argv.end(), {"--set", s});
  const ProcessResult r = run_process(argv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("quality: level 0 (h 15 ms, K 3) -> level 2 (h 30 ms, K 1, approximate)"), std::string::npos)
      << r.err;
  const Json rep = Json::parse(read_file(replayed));
  EXPECT_EQ(live["state_hash"].string(), rep["state_hash"].string());
  EXPECT_EQ(live["substeps"].number(), rep["substeps"].number());
  EXPECT_EQ(live["quality.changes"].number(), rep["quality.changes"].number());
  for (std::size_t level = 0; level < 3; ++level) {
    EXPECT_EQ(live["quality.seconds_at_level"][level].number(), rep["quality.seconds_at_level"][level].number())
        << level;
  }
}

TEST(Record, KilledRecorderLeavesAPrefixThatReplays) {
  Ports ports;
  const std::string pcap = unique("killed.pcap"), state = unique("unused.json");
  auto c = start_headless(headless_run_args(ports.value(), state, {}, {}, pcap));
  run_bridge("synapse", ports.synapse, {"--duration", "1.5"});
  std::this_thread::sleep_for(1200ms);  // past a flush
  c->stop(SIGKILL);
  const std::string replayed = unique("killed-replay.json");
  const ProcessResult r = run_process({curtain_bin(), "replay", pcap, "--state-out", replayed, "--set", ports.list()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = Json::parse(read_file(replayed));
  EXPECT_GT(s["osc.datagrams"].number(), 30) << "most of the 1.5 s at 30 Hz survived the kill";
  EXPECT_EQ(s["sources.by_dialect.synapse"].number(), 2);
}

TEST(Record, SigtermFlushesEverything) {
  Ports ports;
  const std::string pcap = unique("term.pcap"), state = unique("term.json");
  auto c = start_headless(headless_run_args(ports.value(), state, {}, {}, pcap));
  run_bridge("tuio", ports.tuio, {"--duration", "0.6"});
  std::this_thread::sleep_for(100ms);
  const Json live = state_after_sigterm(*c, state);
  pcap::PcapReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(pcap, error)) << error;
  pcap::UdpDatagram d;
  std::uint64_t records = 0;
  while (reader.next(d)) ++records;
  EXPECT_FALSE(reader.stats().truncated);
  EXPECT_EQ(static_cast<double>(records), live["osc.datagrams"].number() + 1) << "every datagram and the origin marker";
}

// A restart never destroys the recording made before it: the earlier file moves to
// F.1.pcap and still replays.
TEST(Record, ARestartRotatesTheEarlierRecordingInsteadOfOverwritingIt) {
  Ports ports;
  const std::string pcap = unique("visit.pcap"), state = unique("visit.json");
  auto first = start_curtain(ports, 1.5, state, {}, pcap);
  run_bridge("tuio", ports.tuio, {"--duration", "0.6"});
  state_at_end(*first, state);
  const std::string recorded = read_file(pcap);
  ASSERT_GT(records_in(pcap), 10u);
  auto second = start_curtain(ports, 0.5, state, {}, pcap);
  const ProcessResult r = second->wait(60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("an earlier recording was kept as " + app_rotated(pcap, 1)), std::string::npos) << r.err;
  EXPECT_EQ(read_file(app_rotated(pcap, 1)), recorded) << "the first run's file, byte for byte";
  EXPECT_EQ(records_in(pcap), 1u) << "the second run heard nothing: its marker only";
  const ProcessResult replay = run_process({curtain_bin(), "replay", app_rotated(pcap, 1)});
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
}

// Sends `count` copies of `bytes` to 127.0.0.1:`port`, `per_second` of them a second.
void send_paced(int port, const std::vector<std::uint8_t>& bytes, int count, int per_second) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    std::this_thread::sleep_until(start + std::chrono::microseconds(1'000'000LL * i / per_second));
    sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  }
  close(fd);
}

// A long run starts a new file by size (record.rotate_mb's floor is 1 MB: here 0.8 MB a
// second, slower than the one-rotation-a-second bound); every file begins with its own origin marker and replays on its
// own, and together they hold every datagram.
TEST(Record, ALongRunRotatesBySizeAndEveryFileReplaysOnItsOwn) {
  Ports ports;
  const std::string pcap = unique("long.pcap"), state = unique("long.json");
  auto c = start_curtain(ports, 3.2, state, {"record.rotate_mb=1", "record.keep=50"}, pcap);
  const std::vector<std::uint8_t> bulk = input::OscMessage("/bulk").string(std::string(1200, 'b')).bytes();
  send_paced(ports.tuio, bulk, 1800, 640);
  const Json live = state_at_end(*c, state);
  std::uint64_t records = 0, markers = 0;
  int files = 0;
  for (int i = 0; i < 50; ++i) {
    const std::string file = app_rotated(pcap, i);
    if (read_file(file).empty()) break;
    ++files;
    const std::uint64_t before = markers;
    records += records_in(file, &markers);
    EXPECT_EQ(markers, before + 1) << file << " starts with its own origin marker";
    const ProcessResult replay = run_process({curtain_bin(), "replay", file});
    EXPECT_EQ(replay.exit_code, 0) << file << ": " << replay.err;
    EXPECT_LE(read_file(file).size(), 1'000'000u + 65536u) << file << " stays near record.rotate_mb";
  }
  EXPECT_GE(files, 3) << "2.8 s of 1.27 kB records at 640 a second is about 2.3 MB";
  EXPECT_EQ(static_cast<double>(records - markers), live["osc.datagrams"].number()) << "no datagram lost between files";
}

// record.rotate_s starts a new file by age, with or without traffic.
TEST(Record, ALongRunRotatesByAge) {
  Ports ports;
  const std::string pcap = unique("daily.pcap"), state = unique("daily.json");
  auto c = start_curtain(ports, 3.2, state, {"record.rotate_s=1", "record.rotate_mb=0", "record.keep=100"}, pcap);
  run_bridge("tuio", ports.tuio, {"--duration", "1.5"});
  const Json live = state_at_end(*c, state);
  int files = 0;
  std::uint64_t records = 0, markers = 0;
  while (!read_file(app_rotated(pcap, files)).empty()) records += records_in(app_rotated(pcap, files++), &markers);
  EXPECT_GE(files, 3) << "a new file every second of a 3.2 s run";
  EXPECT_EQ(markers, static_cast<std::uint64_t>(files)) << "each file starts with its marker";
  EXPECT_EQ(static_cast<double>(records - markers), live["osc.datagrams"].number());
}

// A recording that cannot even start (here /dev/full, where every write fails with
// ENOSPC) is a clear error before anything runs.
TEST(Record, AFileThatCannotBeWrittenIsRefusedAtTheStart) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full here";
  const ProcessResult r = run_process({curtain_bin(), "run", "--headless", "--record", "/dev/full", "--duration", "5"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot record: /dev/full: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
}

// A disk that fills up during the run (here an 8 KiB file-size limit, as `ulimit -f` or
// systemd's LimitFSIZE sets) is said once in the log, even though every file a rotation
// starts each second fills again; the server carries on; every file ends on a whole
// record; and the closing line counts the records that are in the files, no more.
TEST(Record, ADiskFullMidRunIsLoggedOnceAndTheRunGoesOn) {
  Ports ports;
  const std::string pcap = unique("fsize.pcap"), state = unique("fsize.json");
  const std::string command =
      "ulimit -f 8 && exec " +
      shell_command(headless_run_args(ports.value(), state, {"--duration", "3.5"}, {"record.rotate_s=1"}, pcap));
  Background c({"/bin/bash", "-c", command});
  ASSERT_TRUE(c.wait_for_stderr("recording every datagram"));
  const std::vector<std::uint8_t> bulk = input::OscMessage("/bulk").string(std::string(200, 'b')).bytes();
  send_paced(ports.tuio, bulk, 2500, 1000);  // 2.5 s of 240 kB a second: each file fills
  const ProcessResult r = c.wait(30s);
  ASSERT_EQ(r.exit_code, 0) << "SIGXFSZ must not kill the server: " << r.err;
  const std::string said = "recording to " + pcap + " failed: ";
  const std::size_t at = r.err.find(said);
  ASSERT_NE(at, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(said, at + 1), std::string::npos) << "said once: " << r.err;
  EXPECT_EQ(r.err.find(" error "), r.err.rfind(" error ")) << "one error line in all: " << r.err;
  const Json live = Json::parse(read_file(state));
  EXPECT_GT(live["osc.datagrams"].number(), 2000) << "input went on after the disk filled";
  std::uint64_t in_files = 0;
  int files = 0;
  for (; !read_file(app_rotated(pcap, files)).empty(); ++files) {
    pcap::PcapReader reader;
    std::string error;
    ASSERT_TRUE(reader.open(app_rotated(pcap, files), error)) << error;
    pcap::UdpDatagram d;
    while (reader.next(d)) ++in_files;
    EXPECT_FALSE(reader.stats().truncated) << app_rotated(pcap, files) << " was cut at its last whole record";
  }
  EXPECT_GE(files, 2) << "each rotation starts a file with room under the limit: " << r.err;
  EXPECT_GT(in_files, static_cast<std::uint64_t>(files)) << "the records written before each limit replay";
  EXPECT_NE(r.err.find("recording closed: " + std::to_string(in_files) + " records in "), std::string::npos)
      << "the closing line counts only what is in the files: " << r.err;
}

// A capture another tool made on other ports (here 9000, as a venue's tcpdump of a bridge
// set up for another piece): replay says what it skipped and how to include it.
TEST(Replay, AForeignCaptureOnOtherPortsSaysWhatItSkippedAndHowToIncludeIt) {
  const std::string pcap = unique("foreign.pcap");
  {
    pcap::PcapWriter w;
    std::string error;
    ASSERT_TRUE(w.open(pcap, error)) << error;
    for (int i = 0; i < 30; ++i) {
      pcap::UdpDatagram d;
      d.time_ns = 1'700'000'000'000'000'000 + i * 33'000'000LL;
      d.src_addr = d.dst_addr = 0x7f000001;
      d.src_port = 50000;
      d.dst_port = i < 20 ? 9000 : 9001;
      d.payload = input::OscMessage("/curtain/pointer")
                      .string("a")
                      .float32(0.3f + 0.01f * static_cast<float>(i))
                      .float32(0.4f)
                      .bytes();
      w.write(d);
    }
  }
  const std::string state = unique("foreign.json");
  ProcessResult r = run_process({curtain_bin(), "replay", pcap, "--state-out", state});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(
                "30 datagrams to ports this replay does not listen on [12345, 7110, 3333, 7500, 7000] were skipped, by "
                "port: 9000 (20), 9001 (10); replay them with --ports any, or --set osc.ports=[9000, 9001]"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(Json::parse(read_file(state))["osc.datagrams"].number(), 0);
  r = run_process({curtain_bin(), "replay", pcap, "--ports", "any", "--state-out", state});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(read_file(state))["osc.datagrams"].number(), 30);
  r = run_process({curtain_bin(), "replay", pcap, "--ports", "9000", "--state-out", state});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(read_file(state))["osc.datagrams"].number(), 20);
  r = run_process({curtain_bin(), "replay", pcap, "--set", "osc.ports=[9000, 9001]", "--state-out", state});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(read_file(state))["osc.datagrams"].number(), 30);
  r = run_process({curtain_bin(), "replay", pcap, "--ports", "9000,port"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--ports: 'port' is not a port"), std::string::npos) << r.err;
}

TEST(Replay, TruncatedFileReplaysItsPrefixAndWarnsOnce) {
  const std::string full = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.osceleton.pcap";
  const std::string cut = unique("cut.pcap");
  const std::string bytes = read_file(full);
  {
    std::ofstream f(cut, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2 + 7));  // mid-record
  }
  const std::string state = unique("cut.json");
  const ProcessResult r = run_process({curtain_bin(), "replay", cut, "--state-out", state});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t warnings = 0;  // log lines that mention it
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) warnings += line.find("truncated") != std::string::npos;
  EXPECT_EQ(warnings, 1u) << r.err;
  const Json s = Json::parse(read_file(state));
  EXPECT_GT(s["osc.datagrams"].number(), 100);
  EXPECT_LT(s["osc.datagrams"].number(), 289);
  EXPECT_TRUE(s["finite"].boolean());
}

TEST(Replay, AFileThatIsNotACaptureExits2) {
  const std::string text = unique("not-a-capture.pcap");
  std::ofstream(text) << "this is not a capture\n";
  ProcessResult r = run_process({curtain_bin(), "replay", text});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "replay", "/nonexistent.pcap"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Replay, TailAndStopAtSetTheEnd) {
  const std::string file = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.osceleton.pcap";
  const std::string a = unique("tail.json"), b = unique("stop.json");
  ASSERT_EQ(run_process({curtain_bin(), "replay", file, "--tail", "2", "--state-out", a}).exit_code, 0);
  ASSERT_EQ(run_process({curtain_bin(), "replay", file, "--stop-at", "3.3", "--state-out", b}).exit_code, 0);
  // No origin marker: sim time 0 is the first packet, at 0.5 s session time; the last is at 10.133 s.
  EXPECT_NEAR(Json::parse(read_file(a))["sim_time_s"].number(), 10.133 - 0.5 + 2.0, 0.016);
  EXPECT_DOUBLE_EQ(Json::parse(read_file(b))["sim_time_s"].number(), 3.3);
}

// Without --tail a replay runs 1 s past the last packet; the log says what it replays and,
// at the end, how much sim time it took in how long.
TEST(Replay, ByDefaultItRunsOneSecondPastTheLastPacketAndSaysWhatItReplayed) {
  const std::string file = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.osceleton.pcap";
  const std::string state = unique("default-tail.json");
  const ProcessResult r = run_process({curtain_bin(), "replay", file, "--state-out", state});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(Json::parse(read_file(state))["sim_time_s"].number(), 10.133 - 0.5 + 1.0, 0.016);
  EXPECT_NE(r.err.find("replaying " + file + ": 289 datagrams over 10.63 s of sim time\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("replayed 10.63 s of sim time in "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("x real time)\n"), std::string::npos) << r.err;
}

// A replay whose state file or screenshot cannot be written has still replayed: exit 1
// (not 2, bad usage), with the file and why in the log.
TEST(Replay, AnOutputThatCannotBeWrittenExits1NamingIt) {
  const std::string file = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.osceleton.pcap";
  const std::string missing_dir = unique("no-such-dir");
  ProcessResult r =
      run_process({curtain_bin(), "replay", file, "--stop-at", "0.3", "--state-out", missing_dir + "/s.json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("error curtain: cannot write " + missing_dir + "/s.json: "), std::string::npos) << r.err;
  r = run_process({curtain_bin(), "replay", file, "--stop-at", "0.3", "--screenshot", missing_dir + "/s.png"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("screenshot failed: cannot write " + missing_dir + "/s.png: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("replayed 0.30 s of sim time in "), std::string::npos) << r.err;
}

// An output that names the capture itself is bad usage, refused before the capture is
// touched: the recording is never overwritten by the replay of it.
TEST(Replay, AnOutputNamingTheCaptureIsRefusedAndTheCaptureKept) {
  const std::string capture = unique("kept.pcap");
  std::filesystem::copy_file(std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.osceleton.pcap", capture);
  const std::string before = read_file(capture);
  for (const char* option : {"--state-out", "--screenshot"}) {
    const ProcessResult r = run_process({curtain_bin(), "replay", capture, option, capture});
    EXPECT_EQ(r.exit_code, 2) << option << ": " << r.err;
    EXPECT_NE(r.err.find("error curtain: curtain replay: the capture file and " + std::string(option) +
                         " name the same file (" + capture + "); give each its own file\n"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("replaying "), std::string::npos) << r.err;
  }
  EXPECT_EQ(read_file(capture), before);
}

// A capture of a live run taken by tcpdump on lo holds the same datagrams as curtain's own
// recording of it, and replays the same way.
TEST(Capture, TcpdumpCaptureMatchesTheCurtainRecording) {
  Ports ports;
  const std::string ours = unique("ours.pcap"), theirs = unique("tcpdump.pcap");
  const std::string filter = "udp and (dst port " + std::to_string(ports.synapse) + " or dst port " +
                             std::to_string(ports.osceleton) + " or dst port " + std::to_string(ports.tuio) + ")";
  Background dump({"tcpdump", "-i", "lo", "-U", "-Z", "root", "--time-stamp-precision=nano", "-w", theirs, filter});
  std::this_thread::sleep_for(1000ms);
  if (read_file(theirs).empty()) {
    const ProcessResult r = dump.stop(SIGTERM);
    GTEST_SKIP() << "packet capture is not permitted here: " << r.err;
  }
  const std::string state = unique("captured.json");
  auto c = start_curtain(ports, 3.0, state, {}, ours);
  run_bridge("osceleton", ports.osceleton, {"--duration", "1.5", "--speed", "2"});
  run_bridge("kinectv2", ports.synapse, {"--duration", "0.5"});
  state_at_end(*c, state);
  auto payloads = [](const std::string& path) {
    std::vector<std::pair<std::uint16_t, std::vector<std::uint8_t>>> out;
    pcap::PcapReader reader;
    std::string error;
    EXPECT_TRUE(reader.open(path, error)) << error;
    pcap::UdpDatagram d;
    while (reader.next(d)) {
      if (pcap::parse_origin_marker(d)) continue;
      out.emplace_back(d.dst_port, d.payload);
    }
    return out;
  };
  const auto a = payloads(ours);
  // tcpdump writes on its own time: wait until its file holds as many datagrams as ours
  // (an event, not a fixed sleep, so a loaded machine only makes it later), then stop it.
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (payloads(theirs).size() < a.size() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(100ms);
  }
  dump.stop(SIGTERM);
  const auto b = payloads(theirs);
  ASSERT_GT(a.size(), 50u);
  EXPECT_EQ(a, b) << "same datagrams, same order";
  const std::string ra = unique("ra.json"), rb = unique("rb.json");
  ASSERT_EQ(run_process({curtain_bin(), "replay", ours, "--state-out", ra, "--set", ports.list()}).exit_code, 0);
  ASSERT_EQ(run_process({curtain_bin(), "replay", theirs, "--state-out", rb, "--set", ports.list()}).exit_code, 0);
  const Json ja = Json::parse(read_file(ra)), jb = Json::parse(read_file(rb));
  for (const char* k : {"osc.datagrams", "osc.messages", "sources.seen", "sources.appearances"}) {
    EXPECT_EQ(ja[k].number(), jb[k].number()) << k;
  }
}

}  // namespace
}  // namespace curtain::testing
