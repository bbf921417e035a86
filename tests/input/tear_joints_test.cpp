// mapping.<dialect>.tear_joints: the listed joints tear, the others do what `action` says,
// so one visitor cuts with one hand and pushes with the other. Decoded from real OSC
// frames of each dialect with joints (Synapse, OSCeleton, KinectV2-OSC), and driven in
// process into the sim: the tear hand tears links, the push hand does not.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <oscpack/osc/OscOutboundPacketStream.h>

#include "curtain/input/osc_decoder.hpp"
#include "curtain/sim/executor.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/simulation.hpp"

namespace curtain::input {
namespace {

using Bytes = std::vector<std::uint8_t>;
constexpr std::int64_t kMs = 1'000'000;
const Sender kFrom{0x7f000001, 50000, 12345};

struct Hand {
  float x, y;  // world px
};

// One frame of the dialect with both hands at world positions (default calibration),
// as its bridge sends it: Synapse and OSCeleton bundle the joints, KinectV2-OSC sends one
// message per joint (here: two datagrams, returned in order).
std::vector<Bytes> frame(Dialect d, Hand right, Hand left) {
  std::vector<Bytes> out;
  auto packet = [&](auto&& write) {
    std::vector<char> buffer(1024);
    osc::OutboundPacketStream p(buffer.data(), buffer.size());
    write(p);
    out.emplace_back(reinterpret_cast<const std::uint8_t*>(p.Data()),
                     reinterpret_cast<const std::uint8_t*>(p.Data()) + p.Size());
  };
  switch (d) {
    case Dialect::synapse:  // depth-image px = world px, z in mm
      packet([&](osc::OutboundPacketStream& p) {
        p << osc::BeginBundleImmediate;
        p << osc::BeginMessage("/righthand_pos_screen") << right.x << right.y << 1500.0f << osc::EndMessage;
        p << osc::BeginMessage("/lefthand_pos_screen") << left.x << left.y << 1500.0f << osc::EndMessage;
        p << osc::EndBundle;
      });
      break;
    case Dialect::osceleton:  // normalised 0..1
      packet([&](osc::OutboundPacketStream& p) {
        p << osc::BeginBundleImmediate;
        p << osc::BeginMessage("/joint") << "r_hand" << osc::int32{1} << right.x / 640.0f << right.y / 480.0f << 1.5f
          << osc::EndMessage;
        p << osc::BeginMessage("/joint") << "l_hand" << osc::int32{1} << left.x / 640.0f << left.y / 480.0f << 1.5f
          << osc::EndMessage;
        p << osc::EndBundle;
      });
      break;
    case Dialect::kinectv2:  // metres: x -1..1 -> 0..640, y 0.9..-0.6 -> 0..480
      for (const auto& [name, h] : {std::pair{"HandRight", right}, std::pair{"HandLeft", left}}) {
        packet([&](osc::OutboundPacketStream& p) {
          p << osc::BeginMessage((std::string("/bodies/72057594037928243/joints/") + name).c_str())
            << -1.0f + h.x / 320.0f << 0.9f - h.y / 480.0f * 1.5f << 2.0f << "Tracked" << osc::EndMessage;
        });
      }
      break;
    default:
      ADD_FAILURE() << "no joints in " << dialect_name(d);
  }
  return out;
}

const char* left_hand(Dialect d) {
  return d == Dialect::synapse ? "lefthand" : d == Dialect::osceleton ? "l_hand" : "HandLeft";
}
const char* right_hand(Dialect d) {
  return d == Dialect::synapse ? "righthand" : d == Dialect::osceleton ? "r_hand" : "HandRight";
}

constexpr Dialect kJointDialects[] = {Dialect::synapse, Dialect::osceleton, Dialect::kinectv2};

struct Recorder final : SourceSink, ControlSink {
  std::vector<sim::PointerSample> samples;
  bool sample(const sim::PointerSample& s) override {
    samples.push_back(s);
    return true;
  }
  void source_event(const SourceEvent&) override {}
  void control(const ControlRequest&) override {}
};

InputDef tearing_left(Dialect d, sim::PointerAction action = sim::PointerAction::influence) {
  InputDef def;
  MappingDef& m = def.mappings[static_cast<std::size_t>(d)];
  m.tear_joints = {left_hand(d)};
  m.action = action;
  return def;
}

const TrackerContext kContext{640.0f, 480.0f, 1.0f, 500'000'000};

TEST(TearJoints, DefaultIsEmptySoEveryJointDoesWhatActionSays) {
  for (const MappingDef& m : default_mappings()) EXPECT_TRUE(m.tear_joints.empty());
  for (Dialect d : kJointDialects) {
    Recorder rec;
    OscDecoder input(InputDef{}, kContext, rec, rec);
    for (const Bytes& b : frame(d, {400, 200}, {200, 200})) input.decode(b.data(), b.size(), kFrom, 0);
    ASSERT_EQ(rec.samples.size(), 2u) << dialect_name(d);
    EXPECT_EQ(rec.samples[0].action, sim::PointerAction::influence);
    EXPECT_EQ(rec.samples[1].action, sim::PointerAction::influence);
  }
}

TEST(TearJoints, AFrameWithBothHandsGivesOneInfluenceAndOneTearPointer) {
  for (Dialect d : kJointDialects) {
    SCOPED_TRACE(dialect_name(d));
    Recorder rec;
    OscDecoder input(tearing_left(d), kContext, rec, rec);
    for (const Bytes& b : frame(d, {400, 200}, {200, 250})) {
      EXPECT_EQ(input.decode(b.data(), b.size(), kFrom, 0), DatagramOutcome::decoded);
    }
    ASSERT_EQ(rec.samples.size(), 2u);
    EXPECT_NE(rec.samples[0].source, rec.samples[1].source) << "two hands, two sources";
    // The right hand comes first in every frame above and pushes; the left tears.
    EXPECT_EQ(rec.samples[0].action, sim::PointerAction::influence);
    EXPECT_NEAR(rec.samples[0].x, 400.0f, 0.01f);
    EXPECT_EQ(rec.samples[1].action, sim::PointerAction::tear);
    EXPECT_NEAR(rec.samples[1].x, 200.0f, 0.01f);
    EXPECT_NEAR(rec.samples[1].y, 250.0f, 0.01f);
    EXPECT_EQ(input.counters().unknown, 0u);
  }
}

TEST(TearJoints, TheOtherJointsFollowActionAndTheGateStillApplies) {
  for (Dialect d : kJointDialects) {
    SCOPED_TRACE(dialect_name(d));
    {
      Recorder rec;
      OscDecoder input(tearing_left(d, sim::PointerAction::none), kContext, rec, rec);
      for (const Bytes& b : frame(d, {400, 200}, {200, 250})) input.decode(b.data(), b.size(), kFrom, 0);
      ASSERT_EQ(rec.samples.size(), 2u);
      EXPECT_EQ(rec.samples[0].action, sim::PointerAction::none) << "action = none for the right hand";
      EXPECT_EQ(rec.samples[1].action, sim::PointerAction::tear);
    }
    {
      // A torso gate with no torso seen: neither hand acts, not even the tear hand.
      InputDef def = tearing_left(d);
      def.mappings[static_cast<std::size_t>(d)].gate = GateMode::torso_distance;
      Recorder rec;
      OscDecoder input(def, kContext, rec, rec);
      for (const Bytes& b : frame(d, {400, 200}, {200, 250})) input.decode(b.data(), b.size(), kFrom, 0);
      ASSERT_EQ(rec.samples.size(), 2u);
      EXPECT_EQ(rec.samples[0].action, sim::PointerAction::none);
      EXPECT_EQ(rec.samples[1].action, sim::PointerAction::none);
    }
  }
}

// The decoder's samples straight into the sim, as the live server queues them.
struct SimSink final : SourceSink, ControlSink {
  explicit SimSink(sim::Simulation& s) : sim(s) {}
  sim::Simulation& sim;
  bool sample(const sim::PointerSample& s) override {
    sim.push(s);
    return true;
  }
  void source_event(const SourceEvent&) override {}
  void control(const ControlRequest&) override {}
};

struct Outcome {
  std::uint64_t tears = 0;
  int torn_near_right = 0;  // links torn around the right hand's path (y = 100)
  int torn_near_left = 0;   // links torn around the left hand's path (y = 220)
};

// A visitor sweeps both hands across the default curtain for 2 s at 30 Hz, at gallery
// speed (about 150 px/s, far too slow to tear by stretching): the right hand at y = 100,
// the left at y = 220. Counts the torn links by the rest row they belong to.
Outcome session(Dialect d, const InputDef& def) {
  sim::SimDef sdef;
  sdef.step.sleep = false;
  sim::Simulation sim(sdef, static_cast<std::size_t>(def.max_sources) + 1);
  SimSink sink(sim);
  OscDecoder input(def, kContext, sink, sink);
  sim::InlineExecutor exec;
  const std::int64_t frame_ns = 33'333'333;
  for (int k = 0; k <= 60; ++k) {
    const std::int64_t t = k * frame_ns;
    const float f = static_cast<float>(k) / 60.0f;
    for (const Bytes& b : frame(d, {470.0f - 300.0f * f, 100.0f}, {170.0f + 300.0f * f, 220.0f})) {
      input.decode(b.data(), b.size(), kFrom, t);
    }
    while (sim.time_ns() < t + frame_ns) sim.substep(exec);
  }
  for (int i = 0; i < 60; ++i) sim.substep(exec);  // the hands time out; the cloth settles
  const sim::Cloth& c = sim.cloth();
  Outcome o;
  o.tears = sim.counters().tears_total;
  // Rest rows: y = 25 + 5r, so the right hand's path is row 15 and the left's row 39.
  auto torn_in_rows = [&](int from, int to) {
    int torn = 0;
    for (int r = from; r <= to; ++r) {
      for (int col = 0; col + 1 < c.columns(); ++col)
        torn += c.horizontal_alive[c.horizontal_link_slot(r, col)] == 0.0f;
      for (int col = 0; col < c.columns() && r + 1 < c.rows(); ++col) {
        torn += c.vertical_alive[c.vertical_link_slot(r, col)] == 0.0f;
      }
    }
    return torn;
  };
  o.torn_near_right = torn_in_rows(8, 22);
  o.torn_near_left = torn_in_rows(32, 46);
  return o;
}

TEST(TearJoints, InASessionTheTearHandTearsLinksAndThePushHandDoesNot) {
  for (Dialect d : kJointDialects) {
    SCOPED_TRACE(dialect_name(d));
    const Outcome both_push = session(d, InputDef{});
    EXPECT_EQ(both_push.tears, 0u) << "two pushing hands at this speed tear nothing";

    const Outcome left_tears = session(d, tearing_left(d));
    EXPECT_GT(left_tears.torn_near_left, 20) << "the tear hand cut along its path";
    EXPECT_EQ(left_tears.torn_near_right, 0) << "the push hand tore nothing";
    EXPECT_GE(static_cast<double>(left_tears.torn_near_left), 0.9 * static_cast<double>(left_tears.tears))
        << "nearly every tear is on the tear hand's path (a few more follow as the cut opens)";

    InputDef swapped;
    swapped.mappings[static_cast<std::size_t>(d)].tear_joints = {right_hand(d)};
    const Outcome right_tears = session(d, swapped);
    EXPECT_GT(right_tears.torn_near_right, 20);
    EXPECT_EQ(right_tears.torn_near_left, 0);
  }
}

}  // namespace
}  // namespace curtain::input
