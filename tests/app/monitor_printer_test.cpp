// What `curtain monitor` says about a sample, in process: the datagrams a bridge sends go
// through the decoder into MonitorPrinter, and each JSON line is read back. Why a hand
// does nothing is named precisely (the gate's limits, no torso yet, no depth), and raw is
// what was on the wire, in its units.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "curtain/app/monitor_printer.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/input/osc_encode.hpp"
#include "tests/support/config_with.hpp"
#include "tests/support/json.hpp"

namespace curtain::testing {
namespace {

class Monitor {
 public:
  explicit Monitor(const std::vector<std::string>& sets) : Monitor(config_with(sets)) {}
  explicit Monitor(config::Config config)
      : config_(std::move(config)),
        printer_(config_, [this](std::string_view line) { lines_.emplace_back(line); }),
        decoder_(config_.input, input::TrackerContext{}, printer_, printer_) {
    decoder_.set_listener(&printer_);
  }
  // Every line printed so far, parsed.
  std::vector<Json> lines() const {
    std::vector<Json> out;
    for (const std::string& line : lines_) out.push_back(Json::parse(line));
    return out;
  }
  app::MonitorPrinter& printer() { return printer_; }
  // Decodes raw bytes at `t_ms` from 10.0.0.5:9000.
  void send_bytes(const input::Bytes& bytes, int t_ms) {
    printer_.datagram(decoder_, bytes.data(), bytes.size(), input::Sender{0x0a000005, 9000, 12345},
                      std::int64_t{t_ms} * 1'000'000);
  }
  // Decodes one datagram at `t_ms` and returns the sample lines it printed.
  std::vector<Json> send(const input::OscMessage& message, int t_ms) {
    const std::size_t before = lines_.size();
    const input::Bytes bytes = message.bytes();
    printer_.datagram(decoder_, bytes.data(), bytes.size(), input::Sender{0x7f000001, 50000, 12345},
                      std::int64_t{t_ms} * 1'000'000);
    std::vector<Json> samples;
    for (std::size_t i = before; i < lines_.size(); ++i) {
      Json j = Json::parse(lines_[i]);
      if (j["kind"].string() == "sample") samples.push_back(std::move(j));
    }
    return samples;
  }

 private:
  config::Config config_;
  std::vector<std::string> lines_;
  app::MonitorPrinter printer_;
  input::OscDecoder decoder_;
};

input::OscMessage synapse(const char* joint, float x, float y, float z_mm) {
  input::OscMessage m(std::string("/") + joint + "_pos_screen");
  m.float32(x).float32(y).float32(z_mm);
  return m;
}

// Synapse with the torso-distance gate: the hand's first samples, before any torso, are
// "no_torso" (not "gate", which would say the hand was measured outside the limits); once
// the torso is there, the reading and the limits are in the line.
TEST(MonitorReasons, ATorsoGateBeforeTheTorsoSaysNoTorsoNotGate) {
  Monitor monitor(
      {"mapping.synapse.gate=\"torso_distance\"", "mapping.synapse.gate_min_m=0.2", "mapping.synapse.gate_max_m=0.8"});
  const std::vector<Json> first = monitor.send(synapse("righthand", 320, 240, 2000), 0);
  ASSERT_EQ(first.size(), 1u);
  const Json& early = first[0];
  EXPECT_FALSE(early["accepted"].boolean());
  EXPECT_EQ(early["reason"].string(), "no_torso");
  EXPECT_EQ(early["gate"].string(), "torso_distance");
  EXPECT_NEAR(early["gate_min_m"].number(), 0.2, 1e-6);
  EXPECT_NEAR(early["gate_max_m"].number(), 0.8, 1e-6);
  EXPECT_FALSE(early.has("gate_m")) << "nothing was measured";

  // The torso 2.5 m away, then the hand 0.5 m in front of it: inside [0.2, 0.8].
  monitor.send(synapse("torso", 320, 240, 2500), 20);
  const std::vector<Json> inside = monitor.send(synapse("righthand", 320, 240, 2000), 40);
  ASSERT_EQ(inside.size(), 1u);
  EXPECT_TRUE(inside[0]["accepted"].boolean());
  EXPECT_TRUE(inside[0]["reason"].is_null());
  EXPECT_NEAR(inside[0]["gate_m"].number(), 0.5, 1e-6);
  // 0.05 m in front: measured, outside the limits.
  const std::vector<Json> near = monitor.send(synapse("righthand", 320, 240, 2450), 60);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0]["reason"].string(), "gate");
  EXPECT_NEAR(near[0]["gate_m"].number(), 0.05, 1e-6);
}

// raw is what the bridge sent, with its units: Synapse's depth in mm stays 2000, not 2.
TEST(MonitorReasons, RawIsAsSentWithItsUnits) {
  Monitor monitor(std::vector<std::string>{});
  const std::vector<Json> s = monitor.send(synapse("righthand", 320, 240, 2000), 0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["raw"][0].number(), 320);
  EXPECT_EQ(s[0]["raw"][1].number(), 240);
  EXPECT_EQ(s[0]["raw"][2].number(), 2000);
  EXPECT_EQ(s[0]["raw_units"][0].string(), "depth-image px");
  EXPECT_EQ(s[0]["raw_units"][2].string(), "mm");
  EXPECT_FALSE(s[0].has("gate")) << "no gate configured, none in the line";
  EXPECT_TRUE(s[0]["accepted"].boolean());

  // KinectV2-OSC sends metres: 2.0 stays 2.0, in m.
  input::OscMessage hand("/bodies/1/joints/HandRight");
  hand.float32(0.1f).float32(0.2f).float32(2.0f).string("Tracked");
  const std::vector<Json> k = monitor.send(hand, 20);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_NEAR(k[0]["raw"][2].number(), 2.0, 1e-6);
  EXPECT_EQ(k[0]["raw_units"][2].string(), "m");
}

// A depth gate on a bridge that sends no depth (OSCeleton -k: x and y only): "no_depth".
TEST(MonitorReasons, ADepthGateWithoutADepthSaysNoDepth) {
  Monitor monitor(
      {"mapping.osceleton.gate=\"depth\"", "mapping.osceleton.gate_min_m=0.5", "mapping.osceleton.gate_max_m=3"});
  input::OscMessage joint("/joint");
  joint.string("r_hand").float32(0.4f).float32(0.5f);
  const std::vector<Json> s = monitor.send(joint, 0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["reason"].string(), "no_depth");
  EXPECT_EQ(s[0]["gate"].string(), "depth");
  EXPECT_NEAR(s[0]["gate_max_m"].number(), 3.0, 1e-6);
  EXPECT_TRUE(s[0]["raw"][2].is_null());
  EXPECT_TRUE(s[0]["raw_units"][2].is_null());
}

input::CustomMappingDef custom_mapping(const char* name, const char* address, float gate_max_m) {
  input::CustomMappingDef def;
  def.name = name;
  def.address = address;
  def.types = "fff";
  def.z_arg = 2;
  def.mapping.gate = input::GateMode::depth;
  def.mapping.gate_min_m = 0.5f;
  def.mapping.gate_max_m = gate_max_m;
  return def;
}

// A custom mapping's sample names its mapping after the dialect ("custom.<name>") and
// shows that mapping's gate, not a built-in dialect's: the second of two customs shows
// its own limits.
TEST(MonitorReasons, ACustomSampleNamesItsMappingAndShowsItsGate) {
  config::Config config = config_with({});
  config.input.custom = {custom_mapping("near", "/near", 1.5f), custom_mapping("far", "/far", 4.0f)};
  Monitor monitor(std::move(config));
  input::OscMessage far("/far");
  far.float32(0.5f).float32(0.5f).float32(2.0f);
  const std::vector<Json> s = monitor.send(far, 0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["dialect"].string(), "custom.far");
  EXPECT_EQ(s[0]["gate"].string(), "depth");
  EXPECT_NEAR(s[0]["gate_min_m"].number(), 0.5, 1e-6);
  EXPECT_NEAR(s[0]["gate_max_m"].number(), 4.0, 1e-6);
  EXPECT_NEAR(s[0]["gate_m"].number(), 2.0, 1e-6);
  EXPECT_TRUE(s[0]["accepted"].boolean());
  input::OscMessage near("/near");
  near.float32(0.5f).float32(0.5f).float32(2.0f);
  const std::vector<Json> n = monitor.send(near, 20);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0]["dialect"].string(), "custom.near");
  EXPECT_NEAR(n[0]["gate_max_m"].number(), 1.5, 1e-6);
  EXPECT_EQ(n[0]["reason"].string(), "gate") << "2 m is beyond near's 1.5 m";
  // A built-in dialect's sample shows its own mapping: Synapse's has no gate.
  const std::vector<Json> b = monitor.send(synapse("righthand", 320, 240, 2000), 40);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0]["dialect"].string(), "synapse");
  EXPECT_FALSE(b[0].has("gate"));
}

// A datagram that is not OSC, one over osc.max_datagram, a message no dialect claims and
// the kernel's drops each get their own line, with the sender and what it began with.
TEST(MonitorLines, MalformedOversizedUnknownAndDroppedEachSayWhatAndFromWhom) {
  Monitor monitor({"osc.max_datagram=64"});
  monitor.send_bytes(input::Bytes{'/', 'b', 'a', 'd', 0, 0, 0, 0, 'x'}, 1000);
  input::Bytes big = input::OscMessage("/big").string(std::string(100, 'a')).bytes();
  monitor.send_bytes(big, 2000);
  monitor.send_bytes(input::OscMessage("/nobody/here").float32(1.0f).bytes(), 3000);
  monitor.printer().dropped(4'000'000'000, 7, 3);
  const std::vector<Json> l = monitor.lines();
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0]["kind"].string(), "malformed");
  EXPECT_EQ(l[0]["t"].number(), 1.0);
  EXPECT_EQ(l[0]["sender"].string(), "10.0.0.5:9000");
  EXPECT_EQ(l[0]["bytes"].number(), 9);
  EXPECT_EQ(l[0]["address"].string(), "/bad");
  EXPECT_EQ(l[1]["kind"].string(), "oversized");
  EXPECT_EQ(l[1]["bytes"].number(), static_cast<double>(big.size()));
  EXPECT_EQ(l[1]["address"].string(), "/big");
  EXPECT_EQ(l[2]["kind"].string(), "unknown");
  EXPECT_EQ(l[2]["t"].number(), 3.0);
  EXPECT_TRUE(l[2]["dialect"].is_null());
  EXPECT_EQ(l[2]["address"].string(), "/nobody/here");
  EXPECT_EQ(l[2]["tags"].string(), "f");
  EXPECT_EQ(l[2]["counter"].string(), "osc.unknown");
  EXPECT_EQ(l[3]["kind"].string(), "dropped");
  EXPECT_EQ(l[3]["t"].number(), 4.0);
  EXPECT_EQ(l[3]["kernel_dropped"].number(), 7);
  EXPECT_EQ(l[3]["lines_dropped"].number(), 3);
  EXPECT_EQ(monitor.printer().lines(), 4u);
}

// A control request is named by its address; one from outside control.allow is not_allowed.
TEST(MonitorLines, AControlRequestIsNamedByItsAddress) {
  Monitor monitor({"control.allow=[\"127.0.0.1\"]"});
  monitor.send(input::OscMessage("/curtain/gravity").int32(0), 0);
  monitor.send_bytes(input::OscMessage("/curtain/reset").bytes(), 10);
  const std::vector<Json> l = monitor.lines();
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0]["kind"].string(), "control");
  EXPECT_EQ(l[0]["address"].string(), "/curtain/gravity");
  EXPECT_EQ(l[0]["sender"].string(), "127.0.0.1:50000");
  EXPECT_EQ(l[1]["kind"].string(), "not_allowed");
  EXPECT_EQ(l[1]["address"].string(), "/curtain/reset");
  EXPECT_EQ(l[1]["sender"].string(), "10.0.0.5:9000");
}

// Every kind of control request, /curtain/quality too, is a line naming its address,
// from an allowed sender and from one outside control.allow.
TEST(MonitorLines, EveryKindOfControlRequestIsNamedByItsAddress) {
  Monitor monitor({"control.allow=[\"127.0.0.1\"]"});
  const std::vector<std::pair<std::string, input::OscMessage>> requests = {
      {"/curtain/reset", input::OscMessage("/curtain/reset")},
      {"/curtain/gravity", input::OscMessage("/curtain/gravity").int32(1)},
      {"/curtain/status", input::OscMessage("/curtain/status")},
      {"/curtain/set", input::OscMessage("/curtain/set").string("pointer.force_scale").string("0.5")},
      {"/curtain/quality", input::OscMessage("/curtain/quality").int32(1)},
  };
  int t_ms = 0;
  for (const auto& [address, message] : requests) {
    monitor.send(message, t_ms += 10);
    monitor.send_bytes(message.bytes(), t_ms += 10);
  }
  const std::vector<Json> l = monitor.lines();
  ASSERT_EQ(l.size(), 2 * requests.size());
  for (std::size_t i = 0; i < requests.size(); ++i) {
    EXPECT_EQ(l[2 * i]["kind"].string(), "control");
    EXPECT_EQ(l[2 * i]["address"].string(), requests[i].first);
    EXPECT_EQ(l[2 * i + 1]["kind"].string(), "not_allowed");
    EXPECT_EQ(l[2 * i + 1]["address"].string(), requests[i].first);
  }
}

}  // namespace
}  // namespace curtain::testing
