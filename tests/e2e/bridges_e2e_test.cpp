// Every emulated bridge (tests/support/bridge_emulators.cpp) live over real UDP on
// loopback into a recording curtain, then the recording replayed: the live run counts the
// bridge's hands under its dialect with nothing unknown and the hands move the cloth, and
// the replay of the pcap ends in the live run's state hash.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "tests/support/bridge_emulators.hpp"
#include "tests/support/headless_run.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

std::string unique(const std::string& name) { return unique_path("bridges", name); }

// A plain UDP socket, as a bridge on the same machine has.
class UdpSender {
 public:
  explicit UdpSender(int port) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    to_.sin_family = AF_INET;
    to_.sin_port = htons(static_cast<std::uint16_t>(port));
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~UdpSender() { close(fd_); }
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  bool send(const Datagram& d) {
    return sendto(fd_, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to_), sizeof to_) ==
           static_cast<ssize_t>(d.size());
  }

 private:
  int fd_;
  sockaddr_in to_{};
};

// A stall of the loaded test machine must not drop time: the replay's hash equals the
// live one's only when no time was dropped.
std::unique_ptr<Background> start_curtain(int port, const std::string& state, double stop_at,
                                          const std::string& record = "") {
  return start_headless(headless_run_args(port_list(port), state, {"--stop-at", std::to_string(stop_at)},
                                          {"sim.max_substeps=1000"}, record));
}

// The same run without the bridge: the recording replayed listening on a port nobody sent
// to (as fast as the machine goes, not in real time).
double still_displacement(const std::string& pcap) {
  const std::string state = unique("still.json");
  ProcessResult r =
      run_process({curtain_bin(), "replay", pcap, "--ports", "1", "--stop-at", "3", "--state-out", state}, 60s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Json::parse(read_file(state))["mean_displacement"].number();
}

class BridgeLive : public ::testing::TestWithParam<BridgeEmulator> {};

TEST_P(BridgeLive, ItsHandsMoveTheCurtainLiveAndTheRecordingReplaysToTheSameState) {
  const BridgeEmulator& e = GetParam();
  const int port = free_udp_port();
  const std::string state = unique(e.name + ".json"), replayed = unique(e.name + "-replayed.json");
  const std::string pcap = unique(e.name + ".pcap");
  auto curtain = start_curtain(port, state, 3.0, pcap);
  {
    // 45 frames at 30 Hz: the right hand sweeps across the middle and back.
    UdpSender bridge(port);
    for (int i = 0; i < 45; ++i) {
      const float phase = static_cast<float>(i) / 44.0f;
      const float u = 0.15f + 0.7f * (1.0f - std::abs(2.0f * phase - 1.0f));
      for (const Datagram& d : e.frame(BridgeFrame{i, u, 0.4f, 2.0f})) ASSERT_TRUE(bridge.send(d));
      std::this_thread::sleep_for(33ms);
    }
  }
  const Json live = state_at_end(*curtain, state);
  EXPECT_EQ(live["sources.by_dialect"][e.dialect].number(), e.hands);
  EXPECT_EQ(live["sources.seen"].number(), e.hands) << "no other dialect saw it";
  EXPECT_EQ(live["osc.unknown"].number(), 0);
  EXPECT_EQ(live["osc.malformed"].number(), 0);
  EXPECT_EQ(live["osc.unknown_by_dialect"][e.dialect].number(), 0);
  EXPECT_GT(live["mean_displacement"].number(), still_displacement(pcap) + 1.0) << "the sweeping hand moves the cloth";
  ASSERT_EQ(live["dropped_time_s"].number(), 0.0) << "the replay guarantee holds only when no time was dropped";

  const ProcessResult rep = run_process(
      {curtain_bin(), "replay", pcap, "--stop-at", "3", "--state-out", replayed, "--set", "sim.max_substeps=1000"},
      60s);
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const Json again = Json::parse(read_file(replayed));
  EXPECT_EQ(again["state_hash"].string(), live["state_hash"].string());
  EXPECT_EQ(again["sources.by_dialect"][e.dialect].number(), e.hands);
  EXPECT_EQ(again["osc.datagrams"].number(), live["osc.datagrams"].number());
}

INSTANTIATE_TEST_SUITE_P(Emulated, BridgeLive, ::testing::ValuesIn(bridge_emulators()), [](const auto& param_info) {
  std::string n = param_info.param.name;
  for (char& c : n) c = c == '-' ? '_' : c;
  return n;
});

}  // namespace
}  // namespace curtain::testing

namespace curtain::testing {
namespace {

// liblo's oscsend (a client we did not write) sends /joint in a form no bridge sends, twice
// (each oscsend from a port of its own: two senders), and one message no dialect has: all
// are counted, and each (sender, address, tags) is logged at the default level with the
// form the address takes and the counter.
TEST(WrongForm, IsCountedUnderItsDialectAndLoggedAtTheDefaultLevel) {
  const int port = free_udp_port();
  const std::string state = unique("wrong-form.json");
  auto curtain = start_curtain(port, state, 1.5);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(
        run_process({"oscsend", "127.0.0.1", std::to_string(port), "/joint", "sfffs", "r_hand", "1", "2", "3", "x"})
            .exit_code,
        0);
  }
  ASSERT_EQ(run_process({"oscsend", "127.0.0.1", std::to_string(port), "/nobody/sends/this", "i", "1"}).exit_code, 0);
  ProcessResult r;
  const Json s = state_at_end(*curtain, state, &r);
  EXPECT_EQ(s["osc.unknown"].number(), 3);
  EXPECT_EQ(s["osc.unknown_by_dialect"]["osceleton"].number(), 2);
  const std::string line = "refused /joint ,sfffs from 127.0.0.1:";
  const auto first = r.err.find(line);
  ASSERT_NE(first, std::string::npos) << r.err;
  const auto second = r.err.find(line, first + 1);
  ASSERT_NE(second, std::string::npos) << "the second sender's first" << r.err;
  EXPECT_EQ(r.err.find(line, second + 1), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": /joint takes ,s joint, user, x y z (OSCeleton)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; counted in osc.unknown_by_dialect.osceleton"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("refused /nobody/sends/this ,i from 127.0.0.1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no dialect reads /nobody/sends/this; counted in osc.unknown"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace curtain::testing
