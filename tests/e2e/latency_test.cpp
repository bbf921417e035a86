// Latency, measured (docs/architecture.md, Time; docs/performance.md, Latency): real UDP on loopback into the real
// executable. A hand at 60 Hz drives `curtain run`, headless and in a window under Xvfb; the state file carries the
// latency from each datagram's arrival at the socket to its substep (and, with a window, its frame). No wall-clock
// figure is asserted: a loaded machine only makes them larger. What is checked is that the fields are there, finite and
// ordered, and that the run replays to its hash with the loop running each substep as soon as its start boundary
// passes.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "curtain/input/osc_encode.hpp"
#include "tests/support/headless_run.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

std::string unique(const std::string& name) { return unique_path("latency", name); }

sockaddr_in loopback(int port) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return to;
}

// One /curtain/pointer hand circling, `rate` datagrams a second for `duration`, paced by
// the steady clock (no drift: each send is due at start + i / rate). Returns how many.
int send_hand(int port, double rate, std::chrono::milliseconds duration) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  EXPECT_GE(fd, 0);
  const sockaddr_in to = loopback(port);
  const auto start = std::chrono::steady_clock::now();
  int sent = 0;
  for (int i = 0;; ++i) {
    const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(i / rate));
    if (due - start > duration) break;
    std::this_thread::sleep_until(due);
    const float a = static_cast<float>(i) / 60.0f;
    const input::Bytes d = input::OscMessage("/curtain/pointer")
                               .string("hand")
                               .float32(0.5f + 0.3f * std::cos(a))
                               .float32(0.5f + 0.3f * std::sin(a))
                               .bytes();
    if (sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
        static_cast<ssize_t>(d.size())) {
      ++sent;
    }
  }
  close(fd);
  return sent;
}

void expect_ordered(const Json& l, const std::string& name, bool measured) {
  ASSERT_TRUE(l.has(name)) << name;
  const double p50 = l[name]["p50"].number(), p99 = l[name]["p99"].number(), max = l[name]["max"].number();
  EXPECT_TRUE(std::isfinite(p50) && std::isfinite(p99) && std::isfinite(max)) << name;
  EXPECT_LE(p50, p99) << name;
  EXPECT_LE(p99, max) << name;
  if (measured) {
    EXPECT_GT(l[name]["count"].number(), 0) << name;
    EXPECT_GT(p50, 0.0) << name;
  } else {
    EXPECT_EQ(l[name]["count"].number(), 0) << name;
  }
}

std::vector<std::string> run_args(int port, const std::string& state, const std::vector<std::string>& end,
                                  const std::vector<std::string>& sets = {}, const std::string& record = "") {
  return headless_run_args(port_list(port), state, end, sets, record);
}

// Runs `argv` (a curtain run writing its state to `state`) while one hand streams at
// 60 Hz for 2.5 s; returns the state file if curtain started, exited 0 and wrote one with
// a latency object, else nothing (the failure says why). `sent`: the hand's datagrams.
std::optional<Json> state_after_a_hand(const std::vector<std::string>& argv, int port, const std::string& state,
                                       int& sent) {
  Background curtain(argv);
  if (!curtain.wait_for_stderr("curtain running: ", 60s)) {
    ADD_FAILURE() << "curtain did not start: " << curtain.stop(SIGKILL).err;
    return std::nullopt;
  }
  sent = send_hand(port, 60.0, 2500ms);
  const ProcessResult r = curtain.wait(60s);
  if (r.exit_code != 0) {
    ADD_FAILURE() << "curtain exited " << r.exit_code << ": " << r.err;
    return std::nullopt;
  }
  Json s = Json::parse(read_file(state));
  if (!s.has("latency")) {
    ADD_FAILURE() << "no latency in the state file: " << read_file(state);
    return std::nullopt;
  }
  return s;
}

// Headless: every sample is measured to its substep; there is no frame.
TEST(Latency, AHandAt60HzIsMeasuredFromArrivalToSubstepInTheStateFile) {
  const int port = free_udp_port();
  const std::string state = unique("headless.json");
  int sent = 0;
  const std::optional<Json> run = state_after_a_hand(run_args(port, state, {"--duration", "3.5"}), port, state, sent);
  ASSERT_TRUE(run);
  const Json& s = *run;
  const Json& l = s["latency"];
  expect_ordered(l, "arrival_to_substep_ms", true);
  expect_ordered(l, "arrival_to_frame_ms", false);
  // Every sample that reached the sim was measured (a sample the kernel dropped never did).
  EXPECT_EQ(l["arrival_to_substep_ms.count"].number(),
            s["samples_applied"].number() + s["samples_ended"].number() + s["samples_rejected"].number());
  EXPECT_LE(l["arrival_to_substep_ms.count"].number(), sent);
}

// In a real window (Xvfb + Mesa), each sample is also measured to the first frame drawn
// after its substep. The frame comes after the substep, so no sample's frame latency is
// the smaller, and only the samples of the frame the run ends in can go unmeasured.
#ifdef CURTAIN_TEST_WINDOW  // a build with the window (the tsan preset has none)
TEST(Latency, InAWindowEachSampleIsAlsoMeasuredToTheFrameThatFirstShowsIt) {
  const int port = free_udp_port();
  const std::string state = unique("window.json");
  std::vector<std::string> argv = {"xvfb-run", "-a", "-s", "-screen 0 1280x720x24 -noreset"};
  for (std::string& a : run_args(port, state, {"--duration", "3.5"}, {"render.window=\"required\""})) {
    if (a != "--headless") argv.push_back(std::move(a));
  }
  int sent = 0;
  const std::optional<Json> run = state_after_a_hand(argv, port, state, sent);
  ASSERT_TRUE(run);
  const Json& l = (*run)["latency"];
  expect_ordered(l, "arrival_to_substep_ms", true);
  expect_ordered(l, "arrival_to_frame_ms", true);
  const double substeps = l["arrival_to_substep_ms.count"].number(), frames = l["arrival_to_frame_ms.count"].number();
  EXPECT_LE(frames, substeps);
  EXPECT_GE(frames, substeps - 10) << "a sample's frame went unmeasured before the last frame";
  EXPECT_GE(l["arrival_to_frame_ms.max"].number(), l["arrival_to_substep_ms.p50"].number());
}
#endif

// Replays `pcap` to sim time 3 s with `sets` (the live run's own) and expects the live
// run's end: as many samples applied, as many substeps, the same state hash. Returns the
// replay's state file.
Json expect_replay_ends_as_live(const std::string& pcap, const Json& live, const std::vector<std::string>& sets) {
  const std::string replayed = unique("replayed.json");
  std::vector<std::string> argv = {curtain_bin(), "replay", pcap, "--stop-at", "3", "--state-out", replayed};
  for (const std::string& set : sets) argv.insert(argv.end(), {"--set", set});
  const ProcessResult p = run_process(argv);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  const Json rep = Json::parse(read_file(replayed));
  EXPECT_EQ(live["samples_applied"].number(), rep["samples_applied"].number());
  EXPECT_EQ(live["substeps"].number(), rep["substeps"].number());
  EXPECT_EQ(live["state_hash"].string(), rep["state_hash"].string());
  return rep;
}

// The loop runs a substep as soon as its start boundary passes (the sim up to h ahead of
// the wall clock): a live run with a steady 60 Hz hand still replays to the same hash.
TEST(Latency, ALiveRunWhoseSubstepsRunAtTheirStartReplaysToTheSameHash) {
  const int port = free_udp_port();
  const std::string state = unique("live.json"), pcap = unique("live.pcap");
  // A generous max_substeps: a stall of the loaded test machine must not drop time.
  const std::vector<std::string> sets = {"sim.max_substeps=1000"};
  auto curtain = start_headless(run_args(port, state, {"--stop-at", "3"}, sets, pcap));
  send_hand(port, 60.0, 2000ms);
  const Json live = state_at_end(*curtain, state);
  ASSERT_EQ(live["dropped_time_s"].number(), 0.0) << "the guarantee holds only when no time was dropped";
  EXPECT_GT(live["samples_applied"].number(), 0);
  const Json rep = expect_replay_ends_as_live(pcap, live, sets);
  EXPECT_FALSE(rep.has("latency")) << "a replay measures no latency: it has no socket";
}

// h changed by /curtain/set while a hand streams, up and down: the loop deals the rest of
// a frame's substeps again at the new h (sim::FixedStepClock::redeal), so no substep
// starts before the wall reaches its boundary, and the run replays to its hash. Starting
// at h = 1 ms makes frames that owe several substeps common; dealt at the old h, the
// rest of such a frame would start early at 20 ms each, before samples a replay applies in them.
TEST(Latency, HChangedMidRunByCurtainSetStillReplaysToTheSameHash) {
  const int port = free_udp_port();
  const std::string state = unique("h-live.json"), pcap = unique("h-live.pcap");
  // A small cloth: the test is about the loop, and a TSan build must keep up with h = 1 ms.
  const std::vector<std::string> sets = {"sim.max_substeps=1000", "sim.timestep_ms=1", "cloth.columns=20",
                                         "cloth.rows=15"};
  auto curtain = start_headless(run_args(port, state, {"--stop-at", "3"}, sets, pcap));
  std::thread hand([&] { send_hand(port, 250.0, 2200ms); });
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  const sockaddr_in to = loopback(port);
  constexpr int kChanges = 12;
  for (int i = 0; i < kChanges; ++i) {
    std::this_thread::sleep_for(150ms);
    const input::Bytes set =
        input::OscMessage("/curtain/set").string("sim.timestep_ms").string(i % 2 == 0 ? "20" : "1").bytes();
    sendto(fd, set.data(), set.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }
  close(fd);
  hand.join();
  ProcessResult r;
  const Json live = state_at_end(*curtain, state, &r);
  std::size_t applied = 0;
  for (std::size_t at = r.err.find("sim.timestep_ms: "); at != std::string::npos;
       at = r.err.find("sim.timestep_ms: ", at + 1)) {
    ++applied;
  }
  EXPECT_EQ(applied, static_cast<std::size_t>(kChanges)) << r.err;
  ASSERT_EQ(live["dropped_time_s"].number(), 0.0) << "the guarantee holds only when no time was dropped";
  EXPECT_GT(live["samples_applied"].number(), 400);
  expect_replay_ends_as_live(pcap, live, sets);
}

}  // namespace
}  // namespace curtain::testing
