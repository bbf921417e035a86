// The decode entry, dialect by dialect: byte-exact wire vectors of the messages curtain
// accepts (docs/bridges.md, What curtain reads of each bridge; each vector's message is
// spelled out above it), and
// messages built with oscpack (a client we did not write).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <oscpack/osc/OscOutboundPacketStream.h>

#include "curtain/input/osc_decoder.hpp"
#include "curtain/input/osc_encode.hpp"
#include "curtain/input/osc_scan.hpp"
#include "tests/input/decode_recorder.hpp"

namespace curtain::input {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes from_hex(const std::string& hex) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

constexpr std::uint32_t kLocalhost = 0x7f000001;
const Sender kFrom{kLocalhost, 50000, 12345};

class Decoder : public ::testing::Test {
 protected:
  Decoder() : input(def(), context(), rec, rec) {}
  static InputDef def() {
    InputDef d;
    for (auto& m : d.mappings) {  // raw mapping: no filter, no dead zone, for exact checks
      m.filter_min_cutoff_hz = 0.0f;
      m.dead_zone_px = 0.0f;
    }
    return d;
  }
  static TrackerContext context() { return TrackerContext{640.0f, 480.0f, 1.0f, 500'000'000}; }
  DatagramOutcome feed(const Bytes& b, std::int64_t t = 0, Sender from = kFrom) {
    return input.decode(b.data(), b.size(), from, t);
  }
  DecodeRecorder rec;
  OscDecoder input;
};

TEST_F(Decoder, SynapseWireVectorBecomesAPointerAtItsScreenPosition) {
  // /righthand_pos_screen ,fff 320.5 240.25 1500: Synapse's screen position, x y in depth-image px, z in mm
  const Bytes b = from_hex("2f726967687468616e645f706f735f73637265656e0000002c6666660000000043a040004370400044bb8000");
  EXPECT_EQ(feed(b), DatagramOutcome::decoded);
  ASSERT_EQ(rec.samples.size(), 1u);
  EXPECT_FLOAT_EQ(rec.samples[0].x, 320.5f);  // 640×480 depth pixels onto the 640×480 world
  EXPECT_FLOAT_EQ(rec.samples[0].y, 240.25f);
  EXPECT_EQ(rec.samples[0].action, sim::PointerAction::influence);
  EXPECT_EQ(input.counters().messages, 1u);
  EXPECT_EQ(input.source_counters().by_dialect[static_cast<int>(Dialect::synapse)], 1u);
  ASSERT_EQ(rec.events.size(), 1u);
  EXPECT_TRUE(rec.events[0].entered);
  EXPECT_EQ(rec.events[0].id, "synapse:127.0.0.1:50000::righthand");
}

TEST_F(Decoder, SynapseBundledFrameOnlyUsesTheConfiguredJoints) {
  const Bytes b = osc([](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate;
    for (const char* j : {"/righthand_pos_screen", "/lefthand_pos_screen", "/head_pos_screen", "/torso_pos_screen"}) {
      p << osc::BeginMessage(j) << 100.0f << 200.0f << 2000.0f << osc::EndMessage;
    }
    p << osc::BeginMessage("/righthand_pos_world") << 1.0f << 2.0f << 3.0f << osc::EndMessage;
    p << osc::EndBundle;
  });
  EXPECT_EQ(feed(b), DatagramOutcome::decoded);
  EXPECT_EQ(rec.samples.size(), 2u);  // the two hands
  EXPECT_EQ(input.counters().messages, 5u);
  EXPECT_EQ(input.counters().bundles, 1u);
  EXPECT_EQ(input.counters().unknown, 0u);
}

TEST_F(Decoder, SynapseTrackingLostEndsItsSources) {
  feed(osc([](auto& p) {
    p << osc::BeginMessage("/righthand_pos_screen") << 10.0f << 10.0f << 1000.0f << osc::EndMessage;
  }));
  feed(osc([](auto& p) { p << osc::BeginMessage("/tracking_skeleton") << osc::int32{0} << osc::EndMessage; }), 1000);
  ASSERT_EQ(rec.samples.size(), 2u);
  EXPECT_EQ(rec.samples[1].kind, sim::SampleKind::end);
  EXPECT_EQ(input.source_counters().active, 0u);
}

// Every observation the tracker reports (what `curtain monitor` prints), copied out.
struct Seen {
  Dialect dialect;
  std::string user, joint;
  float x, y;
  bool has_depth;
  float z_sent, z_m;
  std::string z_unit;
  GateReading gate;
};
struct SeenRecorder final : ObservationListener {
  void observed(const ObservationReport& r) override {
    const Observation& o = r.observation;
    seen.push_back(
        {o.dialect, std::string(o.user), std::string(o.joint), o.x, o.y, o.has_depth, o.z_sent, o.z, o.z_unit, r.gate});
  }
  std::vector<Seen> seen;
};

// Each bridge that sends a depth: the number as it came (for the monitor), its unit, and
// the metres the depth gate measures. Distinct numbers in every argument, so reading the
// depth from the wrong one shows.
TEST(DecoderDepth, EachBridgeReportsItsDepthAsSentInItsUnitAndInMetres) {
  struct Case {
    const char* what;
    Bytes message;
    Dialect dialect;
    const char* joint;
    float x, y, z_sent;
    const char* unit;
    float z_m;
  };
  auto msg = [](const char* address, auto... args) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage(address);
      (p << ... << args);
      p << osc::EndMessage;
    });
  };
  using osc::int32;
  const std::vector<Case> cases = {
      {"Synapse, z in mm", msg("/righthand_pos_screen", 100.0f, 200.0f, 1500.0f), Dialect::synapse, "righthand", 100.0f,
       200.0f, 1500.0f, "mm", 1.5f},
      {"OSCeleton, normalised z (1.28 m per unit)", msg("/joint", "r_hand", int32{1}, 0.25f, 0.75f, 2.0f),
       Dialect::osceleton, "r_hand", 0.25f, 0.75f, 2.0f, "normalised", 2.56f},
      {"OSCeleton -xr, raw mm", msg("/joint", "r_hand", int32{1}, 0.0f, 0.0f, 1500.0f), Dialect::osceleton, "r_hand",
       0.5f, 0.5f, 1500.0f, "mm", 1.5f},
      {"OSCeleton -q", msg("/joint/l_hand/2", 0.25f, 0.75f, 3.0f), Dialect::osceleton, "l_hand", 0.25f, 0.75f, 3.0f,
       "normalised", 3.84f},
      {"nuitrack, z in mm", msg("/joint", int32{1}, "r_hand", 0.25f, 0.75f, 2500.0f), Dialect::nuitrack, "r_hand",
       0.25f, 0.75f, 2500.0f, "mm", 2.5f},
      {"OSCeleton-KinectSDK2 joint, mm",
       msg("/osceleton2/joint", "r_hand", int32{0}, int32{1}, 100.0f, -200.0f, 1800.0f, 1.0f, 12345.0f),
       Dialect::osceleton2, "r_hand", 100.0f, -200.0f, 1800.0f, "mm", 1.8f},
      {"OSCeleton-KinectSDK2 hand, mm",
       msg("/osceleton2/hand", int32{0}, int32{1}, int32{2}, 100.0f, -200.0f, 1700.0f, 1.0f, int32{2}, 1.0f, 5.0f),
       Dialect::osceleton2, "hand_right", 100.0f, -200.0f, 1700.0f, "mm", 1.7f},
      {"azure-kinect-osc, mm", msg("/bodies/0/joints/15", 100.0f, 200.0f, 2200.0f), Dialect::azure, "HAND_RIGHT",
       100.0f, 200.0f, 2200.0f, "mm", 2.2f},
      {"KinectV2-OSC, m", msg("/bodies/7/joints/HandRight", 0.1f, 0.2f, 2.5f, "Tracked"), Dialect::kinectv2,
       "HandRight", 0.1f, 0.2f, 2.5f, "m", 2.5f},
      {"NI mate, m along -z", msg("/Right_Hand", 0.1f, 0.2f, -2.5f), Dialect::nimate, "Right_Hand", 0.1f, 0.2f, -2.5f,
       "m", 2.5f},
  };
  for (const Case& c : cases) {
    InputDef def;
    for (auto& m : def.mappings) {
      m.gate = GateMode::depth;  // the gate's reading is the depth in metres
      m.gate_min_m = -10.0f;
      m.gate_max_m = 10.0f;
    }
    def.mappings[static_cast<std::size_t>(Dialect::osceleton2)].joints = {"r_hand", "hand_right"};
    DecodeRecorder rec;
    SeenRecorder listener;
    OscDecoder input(def, TrackerContext{640.0f, 480.0f, 1.0f, 500'000'000}, rec, rec);
    input.set_listener(&listener);
    EXPECT_EQ(input.decode(c.message.data(), c.message.size(), kFrom, 0), DatagramOutcome::decoded) << c.what;
    ASSERT_EQ(listener.seen.size(), 1u) << c.what;
    const Seen& s = listener.seen[0];
    EXPECT_EQ(s.dialect, c.dialect) << c.what;
    EXPECT_EQ(s.joint, c.joint) << c.what;
    EXPECT_FLOAT_EQ(s.x, c.x) << c.what;
    EXPECT_FLOAT_EQ(s.y, c.y) << c.what;
    EXPECT_TRUE(s.has_depth) << c.what;
    EXPECT_FLOAT_EQ(s.z_sent, c.z_sent) << c.what;
    EXPECT_EQ(s.z_unit, c.unit) << c.what;
    EXPECT_FLOAT_EQ(s.z_m, c.z_m) << c.what;
    EXPECT_TRUE(s.gate.measured) << c.what;
    EXPECT_FLOAT_EQ(s.gate.value_m, c.z_m) << c.what;
    EXPECT_EQ(input.counters().unknown, 0u) << c.what;
  }
}

// NI mate's forms: 3, 7 or 12 floats carry a position (first three); 4 and 9 are an
// orientation alone, NI mate's and not wrong; any other count is its wrong form. A
// trailing _N is the user, and /skeleton_<joint> is the lower-case spelling of a joint.
TEST_F(Decoder, NimatePositionsComeIn3Or7Or12FloatsAndOrientationsAloneIn4Or9) {
  SeenRecorder listener;
  input.set_listener(&listener);
  for (int floats = 1; floats <= 13; ++floats) {
    SCOPED_TRACE(floats);
    const Bytes b = osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage("/Right_Hand");
      for (int k = 0; k < floats; ++k) p << (k == 0 ? 0.25f : k == 1 ? 0.5f : -2.0f);
      p << osc::EndMessage;
    });
    const std::size_t seen = listener.seen.size();
    const std::uint64_t wrong = input.counters().unknown_by_dialect[static_cast<int>(Dialect::nimate)];
    EXPECT_EQ(feed(b), DatagramOutcome::decoded);
    const bool position = floats == 3 || floats == 7 || floats == 12;
    const bool orientation = floats == 4 || floats == 9;
    EXPECT_EQ(listener.seen.size(), seen + (position ? 1 : 0));
    EXPECT_EQ(input.counters().unknown_by_dialect[static_cast<int>(Dialect::nimate)],
              wrong + (position || orientation ? 0 : 1));
    if (position) {
      EXPECT_FLOAT_EQ(listener.seen.back().z_m, 2.0f);
    }
  }
  listener.seen.clear();
  const auto msg3 = [](const char* address) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage(address) << 0.25f << 0.5f << -2.0f << osc::EndMessage;
    });
  };
  feed(msg3("/Right_Hand_2"));
  feed(msg3("/skeleton_left_hand_3"));
  feed(msg3("/Right_Wrist"));  // no NI mate joint
  ASSERT_EQ(listener.seen.size(), 2u);
  EXPECT_EQ(listener.seen[0].joint, "Right_Hand");
  EXPECT_EQ(listener.seen[0].user, "2");
  EXPECT_EQ(listener.seen[1].joint, "Left_Hand");
  EXPECT_EQ(listener.seen[1].user, "3");
}

// Synapse's other addresses: its torso's screen depth is what the torso gate compares a
// hand with; world and body positions, tuning echoes and hit events are Synapse's but
// make no point; a position with the wrong arguments is counted as Synapse's wrong form,
// and an address of no bridge is left for the others.
TEST_F(Decoder, SynapseTorsoDepthGatesTheHandsAndItsOtherAddressesMakeNoPoint) {
  InputDef d = def();
  auto& m = d.mappings[static_cast<int>(Dialect::synapse)];
  m.gate = GateMode::torso_distance;
  m.gate_min_m = 0.3f;
  m.gate_max_m = 1.0f;
  input.configure(d, context());
  SeenRecorder listener;
  input.set_listener(&listener);
  auto screen = [](const char* joint, float z) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage((std::string("/") + joint + "_pos_screen").c_str()) << 100.0f << 200.0f << z
        << osc::EndMessage;
    });
  };
  feed(screen("torso", 2500.0f));
  feed(screen("righthand", 2300.0f), 1000);  // 0.2 m in front of the torso: gated off
  feed(screen("righthand", 2000.0f), 2000);  // 0.5 m in front: acts
  ASSERT_EQ(listener.seen.size(), 2u);       // the torso is no joint in use
  EXPECT_NEAR(listener.seen[0].gate.value_m, 0.2f, 1e-5f);
  EXPECT_NEAR(listener.seen[1].gate.value_m, 0.5f, 1e-5f);
  ASSERT_EQ(rec.samples.size(), 2u);
  EXPECT_EQ(rec.samples[0].action, sim::PointerAction::none);
  EXPECT_EQ(rec.samples[1].action, sim::PointerAction::influence);

  const auto message = [](const char* address, auto... args) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage(address);
      (p << ... << args);
      p << osc::EndMessage;
    });
  };
  for (const Bytes& b :
       {message("/righthand_pos_world", 1.0f, 2.0f, 3.0f), message("/lefthand_pos_body", 1.0f, 2.0f, 3.0f),
        message("/righthand_requiredlength", 0.5f), message("/rightHand_pointhistorysize", osc::int32{5}),
        message("/righthand", "up"), message("/closesthand", "forward")}) {
    EXPECT_EQ(feed(b, 3000), DatagramOutcome::decoded);
  }
  EXPECT_EQ(listener.seen.size(), 2u);
  EXPECT_EQ(rec.samples.size(), 2u);
  EXPECT_EQ(input.counters().unknown, 0u);

  feed(message("/righthand_pos_screen", 1.0f, 2.0f), 4000);  // no depth
  feed(message("/lefthand_pos_world", "a", 2.0f, 3.0f), 4000);
  EXPECT_EQ(input.counters().unknown_by_dialect[static_cast<int>(Dialect::synapse)], 2u);
  ASSERT_EQ(rec.forms.size(), 2u);
  EXPECT_EQ(rec.forms[0], "synapse /righthand_pos_screen ,ff");
  EXPECT_EQ(rec.forms[1], "synapse /lefthand_pos_world ,sff");
  EXPECT_EQ(rec.samples.size(), 2u);
}

TEST_F(Decoder, OsceletonWireVectorMapsNormalisedCoordinates) {
  // /joint ,sifff "r_hand" 1 0.123456789 0.25 2.0: OSCeleton's joint, user 1, x y normalised, z
  const Bytes b = from_hex("2f6a6f696e7400002c73696666660000725f68616e640000000000013dfcd6ea3e80000040000000");
  EXPECT_EQ(feed(b), DatagramOutcome::decoded);
  ASSERT_EQ(rec.samples.size(), 1u);
  EXPECT_FLOAT_EQ(rec.samples[0].x, 0.123456789f * 640.0f);
  EXPECT_FLOAT_EQ(rec.samples[0].y, 0.25f * 480.0f);
  EXPECT_EQ(rec.events[0].id, "osceleton:127.0.0.1:50000:1:r_hand");
}

TEST_F(Decoder, OsceletonLostUserEndsThatUserOnly) {
  for (int user : {1, 2}) {
    feed(osc([&](auto& p) {
      p << osc::BeginBundleImmediate << osc::BeginMessage("/joint") << "r_hand" << osc::int32{user} << 0.5f << 0.5f
        << 2.0f << osc::EndMessage << osc::BeginMessage("/joint") << "l_hand" << osc::int32{user} << 0.4f << 0.5f
        << 2.0f << osc::EndMessage << osc::EndBundle;
    }));
  }
  EXPECT_EQ(input.source_counters().active, 4u);
  feed(osc([](auto& p) { p << osc::BeginMessage("/lost_user") << osc::int32{1} << osc::EndMessage; }), 1000);
  EXPECT_EQ(input.source_counters().active, 2u);
  EXPECT_EQ(input.source_counters().seen, 4u);
}

// A number in an address (an OSCeleton user, a Kinect2OSC blob index) is read as up to 9
// digits, which always fit an int: 999999999 is a user, a tenth digit makes the message a
// wrong form (counted), never an overflow.
TEST_F(Decoder, ANumberInAnAddressIsUpToNineDigits) {
  auto user = [](const char* address) {
    return osc([&](auto& p) { p << osc::BeginMessage(address) << 1.0f << 2.0f << 3.0f << osc::EndMessage; });
  };
  EXPECT_EQ(feed(user("/user/999999999")), DatagramOutcome::decoded);
  EXPECT_EQ(input.counters().unknown, 0u);
  feed(user("/user/1234567890"));
  EXPECT_EQ(input.counters().unknown, 1u);
  feed(osc([](auto& p) { p << osc::BeginMessage("/centroid/999999999") << 0.5f << 0.5f << osc::EndMessage; }));
  EXPECT_EQ(input.counters().unknown, 1u);
  ASSERT_EQ(rec.samples.size(), 1u) << "blob 999999999 is a pointer";
  feed(osc([](auto& p) { p << osc::BeginMessage("/centroid/9999999999") << 0.5f << 0.5f << osc::EndMessage; }));
  EXPECT_EQ(input.counters().unknown, 2u);
  EXPECT_EQ(rec.samples.size(), 1u);
}

TEST_F(Decoder, OsceletonLookAlikeWithOtherArgumentsIsUnknown) {
  feed(osc([](auto& p) {
    p << osc::BeginMessage("/joint") << "r_hand" << osc::int32{0} << osc::int32{1} << 1.0f << 2.0f << 3.0f << 0.9f
      << 12.0 << osc::EndMessage;  // Zillode's ,siiffffd
  }));
  EXPECT_EQ(rec.samples.size(), 0u);
  EXPECT_EQ(input.counters().unknown, 1u);
}

Bytes tuio_frame(std::vector<std::int32_t> alive, std::vector<std::tuple<std::int32_t, float, float>> sets,
                 std::int32_t fseq) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate;
    p << osc::BeginMessage("/tuio/2Dcur") << "source"
      << "kinect@127.0.0.1" << osc::EndMessage;
    p << osc::BeginMessage("/tuio/2Dcur") << "alive";
    for (auto id : alive) p << id;
    p << osc::EndMessage;
    for (auto [id, x, y] : sets) {
      p << osc::BeginMessage("/tuio/2Dcur") << "set" << id << x << y << 0.0f << 0.0f << 0.0f << osc::EndMessage;
    }
    p << osc::BeginMessage("/tuio/2Dcur") << "fseq" << fseq << osc::EndMessage;
    p << osc::EndBundle;
  });
}

TEST_F(Decoder, TuioCommitsOnFseqAndRemovesThroughAlive) {
  Sender tuio{kLocalhost, 40000, 3333};
  feed(tuio_frame({5, 6}, {{5, 0.25f, 0.5f}, {6, 0.75f, 0.5f}}, 10), 0, tuio);
  ASSERT_EQ(rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(rec.samples[0].x, 160.0f);
  EXPECT_FLOAT_EQ(rec.samples[1].x, 480.0f);
  EXPECT_EQ(input.source_counters().active, 2u);
  // Cursor 5 leaves the alive list: it ends, without any explicit message.
  feed(tuio_frame({6}, {{6, 0.7f, 0.5f}}, 11), 33'000'000, tuio);
  EXPECT_EQ(input.source_counters().active, 1u);
  ASSERT_EQ(rec.samples.size(), 4u);  // set 6, then the end of 5
  EXPECT_EQ(rec.samples[2].x, 0.7f * 640.0f);
  EXPECT_EQ(rec.samples[3].kind, sim::SampleKind::end);
  const auto ends =
      std::count_if(rec.samples.begin(), rec.samples.end(), [](auto& s) { return s.kind == sim::SampleKind::end; });
  EXPECT_EQ(ends, 1);
  // An empty alive list removes everyone.
  feed(tuio_frame({}, {}, 12), 66'000'000, tuio);
  EXPECT_EQ(input.source_counters().active, 0u);
}

// A later set of the same cursor in one frame replaces the earlier one in its place: the
// frame commits one sample per cursor, the later position, in the order the cursors
// first came.
TEST_F(Decoder, TuioALaterSetOfTheSameCursorInOneFrameReplacesTheEarlierInItsPlace) {
  Sender tuio{kLocalhost, 40000, 3333};
  feed(tuio_frame({1, 2}, {{1, 0.1f, 0.5f}, {2, 0.5f, 0.5f}, {1, 0.75f, 0.25f}}, 10), 0, tuio);
  ASSERT_EQ(rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(rec.samples[0].x, 480.0f);
  EXPECT_FLOAT_EQ(rec.samples[0].y, 120.0f);
  EXPECT_FLOAT_EQ(rec.samples[1].x, 320.0f);
  ASSERT_EQ(rec.events.size(), 2u);
  EXPECT_NE(rec.events[0].id.find("#1"), std::string::npos) << rec.events[0].id;
  EXPECT_EQ(input.source_counters().active, 2u);
  // The next frame starts empty: one set of cursor 2 is one sample.
  feed(tuio_frame({1, 2}, {{2, 0.25f, 0.5f}}, 11), 33'000'000, tuio);
  ASSERT_EQ(rec.samples.size(), 3u);
  EXPECT_FLOAT_EQ(rec.samples[2].x, 160.0f);
}

// TuioClient's rule (TUIO11_CPP TUIO/TuioClient.cpp): a positive fseq commits at or after
// the current frame, or more than 100 behind it (a restart); 1..100 behind is late. 0 and
// below always commit and leave the current frame as it is.
TEST_F(Decoder, TuioLateFramesAreDroppedAndMinusOneAlwaysCommits) {
  Sender tuio{kLocalhost, 40000, 3333};
  feed(tuio_frame({1}, {{1, 0.5f, 0.5f}}, 100), 0, tuio);
  feed(tuio_frame({1}, {{1, 0.1f, 0.1f}}, 99), 1000, tuio);  // late
  EXPECT_EQ(input.counters().late_frames, 1u);
  EXPECT_EQ(rec.samples.size(), 1u);
  feed(tuio_frame({1}, {{1, 0.6f, 0.5f}}, -1), 2000, tuio);
  EXPECT_EQ(rec.samples.size(), 2u);
  feed(tuio_frame({1}, {{1, 0.6f, 0.5f}}, 101), 3000, tuio);
  EXPECT_EQ(rec.samples.size(), 3u);
  // 0 commits and does not move the current frame, so 5 after it is still late.
  feed(tuio_frame({1}, {{1, 0.65f, 0.5f}}, 0), 4000, tuio);
  EXPECT_EQ(rec.samples.size(), 4u);
  feed(tuio_frame({1}, {{1, 0.7f, 0.5f}}, 5), 5000, tuio);
  EXPECT_EQ(rec.samples.size(), 4u);
  EXPECT_EQ(input.counters().late_frames, 2u);
  feed(tuio_frame({1}, {{1, 0.75f, 0.5f}}, 151), 6000, tuio);  // ahead
  feed(tuio_frame({1}, {{1, 0.8f, 0.5f}}, 1), 7000, tuio);     // 150 behind: a restarted tracker
  EXPECT_EQ(rec.samples.size(), 6u);
  EXPECT_EQ(input.counters().late_frames, 2u);
  // -1 and 0 commit right after a small fseq too, where any other value that far below
  // would count as late.
  feed(tuio_frame({1}, {{1, 0.85f, 0.5f}}, -1), 8000, tuio);
  feed(tuio_frame({1}, {{1, 0.9f, 0.5f}}, 0), 9000, tuio);
  EXPECT_EQ(rec.samples.size(), 8u);
  EXPECT_EQ(input.counters().late_frames, 2u);
}

// The late window's edges: 100 behind the current frame is still late, 101 behind is a
// restarted tracker that commits and becomes the current frame.
TEST_F(Decoder, TuioOneHundredBehindIsLateAndOneHundredAndOneIsARestart) {
  Sender tuio{kLocalhost, 40000, 3333};
  feed(tuio_frame({1}, {{1, 0.5f, 0.5f}}, 200), 0, tuio);
  feed(tuio_frame({1}, {{1, 0.1f, 0.5f}}, 100), 1000, tuio);
  EXPECT_EQ(input.counters().late_frames, 1u);
  EXPECT_EQ(rec.samples.size(), 1u);
  feed(tuio_frame({1}, {{1, 0.25f, 0.5f}}, 99), 2000, tuio);
  EXPECT_EQ(input.counters().late_frames, 1u);
  EXPECT_EQ(rec.samples.size(), 2u);
  // 99 is now the current frame: 98 is late, 99 again commits (a split frame).
  feed(tuio_frame({1}, {{1, 0.3f, 0.5f}}, 98), 3000, tuio);
  EXPECT_EQ(input.counters().late_frames, 2u);
  feed(tuio_frame({1}, {{1, 0.75f, 0.5f}}, 99), 4000, tuio);
  EXPECT_EQ(rec.samples.size(), 3u);
  EXPECT_EQ(input.counters().late_frames, 2u);
}

// A frame too big for one packet comes as several bundles with the same fseq, each with
// the full alive list (TUIO11_CPP TuioServer::commitFrame): every part commits.
TEST_F(Decoder, TuioSplitFrameWithOneFseqKeepsEveryCursor) {
  Sender tuio{kLocalhost, 40000, 3333};
  std::vector<std::int32_t> alive;
  for (std::int32_t id = 1; id <= 30; ++id) alive.push_back(id);
  for (int part = 0; part < 3; ++part) {
    std::vector<std::tuple<std::int32_t, float, float>> sets;
    for (std::int32_t id = 1 + part * 10; id <= 10 + part * 10; ++id)
      sets.emplace_back(id, 0.02f * static_cast<float>(id), 0.5f);
    feed(tuio_frame(alive, sets, 7), 1000, tuio);
  }
  EXPECT_EQ(rec.samples.size(), 30u);
  EXPECT_EQ(input.source_counters().active, 30u);
  EXPECT_EQ(input.counters().late_frames, 0u);
}

TEST_F(Decoder, KinectV2JointsWithAndWithoutTheTrackingState) {
  auto joint = [](const char* name, float x, float y, float z, const char* state) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage((std::string("/bodies/72057594037928243/joints/") + name).c_str()) << x << y << z;
      if (state) p << state;
      p << osc::EndMessage;
    });
  };
  feed(joint("HandRight", 0.0f, 0.15f, 2.0f, "Tracked"));
  feed(joint("HandLeft", -0.5f, 0.9f, 2.0f, nullptr));
  feed(joint("HandLeft", -0.5f, 0.9f, 2.0f, "NotTracked"));
  feed(joint("Head", 0.0f, 0.5f, 2.0f, "Tracked"));  // not a joint in use
  ASSERT_EQ(rec.samples.size(), 2u);
  // Default box: x -1..1 m -> 0..640, y 0.9..-0.6 m -> 0..480.
  EXPECT_FLOAT_EQ(rec.samples[0].x, 320.0f);
  EXPECT_FLOAT_EQ(rec.samples[0].y, 240.0f);
  EXPECT_FLOAT_EQ(rec.samples[1].x, 160.0f);
  EXPECT_FLOAT_EQ(rec.samples[1].y, 0.0f);
  EXPECT_EQ(input.counters().unknown, 0u);
  EXPECT_EQ(rec.events[0].id, "kinectv2:127.0.0.1:50000:72057594037928243:HandRight");
}

TEST_F(Decoder, TorsoDistanceGateLetsOnlyAnExtendedHandAct) {
  InputDef d = def();
  auto& m = d.mappings[static_cast<int>(Dialect::kinectv2)];
  m.gate = GateMode::torso_distance;
  m.gate_min_m = 0.3f;
  input.configure(d, context());
  auto joint = [](const char* name, float z) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage((std::string("/bodies/7/joints/") + name).c_str()) << 0.1f << 0.2f << z << "Tracked"
        << osc::EndMessage;
    });
  };
  feed(joint("HandRight", 2.0f));  // no torso seen yet: gated off
  feed(joint("SpineMid", 2.5f));
  feed(joint("HandRight", 2.4f), 1000);  // 0.1 m in front of the torso
  feed(joint("HandRight", 2.0f), 2000);  // 0.5 m in front: acts
  ASSERT_EQ(rec.samples.size(), 3u);
  EXPECT_EQ(rec.samples[0].action, sim::PointerAction::none);
  EXPECT_EQ(rec.samples[1].action, sim::PointerAction::none);
  EXPECT_EQ(rec.samples[2].action, sim::PointerAction::influence);
}

TEST_F(Decoder, GenericPointerWithOptionalAction) {
  feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/pointer") << "a" << 0.5f << 0.25f << osc::EndMessage; }));
  feed(osc([](auto& p) {
    p << osc::BeginMessage("/curtain/pointer") << "b" << 0.5f << 0.5f << osc::int32{2} << osc::EndMessage;
  }));
  feed(osc([](auto& p) {
    p << osc::BeginMessage("/curtain/pointer") << "c" << 0.5f << 0.5f << osc::int32{7} << osc::EndMessage;
  }));
  ASSERT_EQ(rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(rec.samples[0].x, 320.0f);
  EXPECT_FLOAT_EQ(rec.samples[0].y, 120.0f);
  EXPECT_EQ(rec.samples[1].action, sim::PointerAction::tear);
  EXPECT_EQ(input.counters().unknown, 1u);
}

// The action argument's every value: 0 none, 1 influence, 2 tear; -1 and 3, just outside,
// are the pointer's wrong form.
TEST_F(Decoder, GenericPointerActionsAreZeroToTwoAndNothingOutside) {
  auto pointer = [](const char* id, std::int32_t action) {
    return osc([&](auto& p) {
      p << osc::BeginMessage("/curtain/pointer") << id << 0.5f << 0.5f << osc::int32{action} << osc::EndMessage;
    });
  };
  feed(pointer("a", 0));
  feed(pointer("b", 1));
  feed(pointer("c", 2));
  feed(pointer("d", -1));
  feed(pointer("e", 3));
  ASSERT_EQ(rec.samples.size(), 3u);
  EXPECT_EQ(rec.samples[0].action, sim::PointerAction::none);
  EXPECT_EQ(rec.samples[1].action, sim::PointerAction::influence);
  EXPECT_EQ(rec.samples[2].action, sim::PointerAction::tear);
  EXPECT_EQ(input.counters().unknown_by_dialect[static_cast<int>(Dialect::pointer)], 2u);
}

TEST_F(Decoder, WrongTypesMissingAndExtraArgumentsAreUnknown) {
  feed(osc([](auto& p) { p << osc::BeginMessage("/righthand_pos_screen") << 1.0f << 2.0f << osc::EndMessage; }));
  feed(osc([](auto& p) {
    p << osc::BeginMessage("/righthand_pos_screen") << 1.0f << 2.0f << 3.0f << 4.0f << osc::EndMessage;
  }));
  feed(osc([](auto& p) { p << osc::BeginMessage("/righthand_pos_screen") << "1" << 2.0f << 3.0f << osc::EndMessage; }));
  feed(osc([](auto& p) { p << osc::BeginMessage("/no/such/thing") << 1.0f << osc::EndMessage; }));
  EXPECT_EQ(rec.samples.size(), 0u);
  EXPECT_EQ(input.counters().unknown, 4u);
  EXPECT_EQ(input.counters().malformed, 0u);
}

TEST_F(Decoder, NanInfAndAllZeroCoordinatesAreRejectedAndCounted) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  feed(
      osc([&](auto& p) { p << osc::BeginMessage("/righthand_pos_screen") << nan << 2.0f << 3.0f << osc::EndMessage; }));
  feed(osc([&](auto& p) { p << osc::BeginMessage("/curtain/pointer") << "x" << inf << 0.5f << osc::EndMessage; }));
  feed(osc(
      [&](auto& p) { p << osc::BeginMessage("/righthand_pos_screen") << 0.0f << 0.0f << 0.0f << osc::EndMessage; }));
  EXPECT_EQ(rec.samples.size(), 0u);
  EXPECT_EQ(input.counters().invalid_coordinates, 3u);
}

TEST_F(Decoder, ControlOnlyFromTheAllowList) {
  feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/reset") << osc::EndMessage; }));
  feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/gravity") << osc::int32{0} << osc::EndMessage; }));
  feed(osc([](auto& p) {
    p << osc::BeginMessage("/curtain/set") << "pointer.force_scale"
      << "0.5" << osc::EndMessage;
  }));
  feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/status") << osc::EndMessage; }));
  ASSERT_EQ(rec.controls.size(), 4u);
  EXPECT_EQ(rec.controls[1].kind, ControlRequest::Kind::gravity);
  EXPECT_EQ(rec.controls[1].value, 0);
  EXPECT_EQ(rec.controls[2].key, "pointer.force_scale");
  EXPECT_EQ(rec.controls[3].sender.port, 50000);
  const Sender stranger{0x0a000005, 50000, 12345};  // 10.0.0.5
  feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/reset") << osc::EndMessage; }), 0, stranger);
  EXPECT_EQ(rec.controls.size(), 4u);
  EXPECT_EQ(input.counters().rejected, 1u);
  EXPECT_EQ(input.counters().control, 4u);
}

// Each kind of control request is named by the address it arrives on: the monitor and the
// run log print that name, so sent back through the decoder it is the same kind again.
TEST_F(Decoder, EachControlKindsAddressDecodesToThatKind) {
  using Kind = ControlRequest::Kind;
  const Kind kinds[] = {Kind::reset, Kind::gravity, Kind::status, Kind::set, Kind::quality};
  for (const Kind kind : kinds) {
    const char* address = control_address(kind);
    feed(osc([&](auto& p) {
      p << osc::BeginMessage(address);
      if (kind == Kind::gravity || kind == Kind::quality) p << osc::int32{1};
      if (kind == Kind::set)
        p << "pointer.force_scale"
          << "0.5";
      p << osc::EndMessage;
    }));
    ASSERT_FALSE(rec.controls.empty()) << address;
    EXPECT_EQ(rec.controls.back().kind, kind) << address;
  }
  EXPECT_EQ(rec.controls.size(), 5u);
  EXPECT_STREQ(control_address(Kind::quality), "/curtain/quality");
}

TEST_F(Decoder, InputAllowListRejectsOtherSenders) {
  InputDef d = def();
  d.allow = {"127.0.0.1"};
  input.configure(d, context());
  const Sender stranger{0x0a000005, 50000, 12345};
  feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/pointer") << "a" << 0.5f << 0.5f << osc::EndMessage; }), 0,
       stranger);
  EXPECT_EQ(rec.samples.size(), 0u);
  EXPECT_EQ(input.counters().rejected, 1u);
  feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/pointer") << "a" << 0.5f << 0.5f << osc::EndMessage; }));
  EXPECT_EQ(rec.samples.size(), 1u);
}

TEST_F(Decoder, NestedBundlesAreUnpacked) {
  const Bytes b = osc([](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate << osc::BeginBundleImmediate;
    p << osc::BeginMessage("/curtain/pointer") << "n" << 0.5f << 0.5f << osc::EndMessage;
    p << osc::EndBundle << osc::BeginMessage("/curtain/pointer") << "m" << 0.5f << 0.5f << osc::EndMessage;
    p << osc::EndBundle;
  });
  EXPECT_EQ(feed(b), DatagramOutcome::decoded);
  EXPECT_EQ(rec.samples.size(), 2u);
  EXPECT_EQ(input.counters().bundles, 2u);
}

TEST_F(Decoder, MalformedInputIsCountedAndDecodingCarriesOn) {
  const std::vector<Bytes> bad = {
      {},                                                         // empty
      {'/', 'a', 'b'},                                            // not a multiple of 4
      {'/', 'a', 'b', 0},                                         // no type tags (oscpack accepts it)
      {'a', 'b', 'c', 0, ',', 0, 0, 0},                           // address without '/'
      {'/', 'a', 0, 0, ',', 'b', 0, 0, 0, 0, 0, 16, 1, 2, 3, 4},  // blob claims 16 bytes, has 4
      {'/', 'a', 0, 0, ',', 'b', 0, 0},                           // blob with no size
      {'/', 'a', 0, 0, ',', 'Z', 0, 0},                           // unknown type tag
      {'/', 'a', 0, 0, ',', 'i', 0, 0},                           // int missing
      {'/', 'a', 0, 0, ',', '[', 'i', 0, 0, 0, 0, 1},             // unbalanced array
      {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0},                     // bundle without a time tag
      {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0,  0,   0,   0, 0,
       0,   0,   0,   1,   0,   0,   0,   64, '/', 'a', 0, 0},  // element past the end
  };
  for (const Bytes& b : bad) EXPECT_EQ(feed(b), DatagramOutcome::malformed) << "datagram of " << b.size() << " bytes";
  EXPECT_EQ(input.counters().malformed, bad.size());
  EXPECT_EQ(input.counters().datagrams, bad.size());
  feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/pointer") << "ok" << 0.5f << 0.5f << osc::EndMessage; }));
  EXPECT_EQ(rec.samples.size(), 1u);
}

TEST_F(Decoder, OversizedDatagramsAreDroppedUnread) {
  Bytes big(9000, 0);
  big[0] = '/';
  EXPECT_EQ(feed(big), DatagramOutcome::oversized);
  EXPECT_EQ(input.counters().oversized, 1u);
  EXPECT_EQ(input.counters().malformed, 0u);
}

TEST_F(Decoder, SourceTableIsBoundedAndEvictsTheLongestSilent) {
  InputDef d = def();
  d.max_sources = 4;
  input.configure(d, context());
  for (int i = 0; i < 10; ++i) {
    const std::string id = "spoof" + std::to_string(i);
    feed(osc([&](auto& p) {
           p << osc::BeginMessage("/curtain/pointer") << id.c_str() << 0.5f << 0.5f << osc::EndMessage;
         }),
         i * 1000);
  }
  const SourceCounters c = input.source_counters();
  EXPECT_EQ(c.seen, 10u);
  EXPECT_EQ(c.evicted, 6u);
  EXPECT_EQ(c.active, 4u);
  EXPECT_EQ(input.tracker().capacity(), 4u);
  for (const auto& s : rec.samples) EXPECT_LT(s.source, 4u);
  const auto ends =
      std::count_if(rec.samples.begin(), rec.samples.end(), [](auto& s) { return s.kind == sim::SampleKind::end; });
  EXPECT_EQ(ends, 6);
}

TEST_F(Decoder, ReentryAfterTimeoutIsANewAppearanceOfTheSameSource) {
  auto point = [](float x) {
    return osc([&](auto& p) { p << osc::BeginMessage("/curtain/pointer") << "a" << x << 0.5f << osc::EndMessage; });
  };
  feed(point(0.1f), 0);
  feed(point(0.2f), 100'000'000);
  input.expire(700'000'000);
  EXPECT_EQ(input.source_counters().active, 0u);
  feed(point(0.9f), 900'000'000);
  const SourceCounters c = input.source_counters();
  EXPECT_EQ(c.seen, 1u);
  EXPECT_EQ(c.appearances, 2u);
  EXPECT_EQ(rec.events.size(), 3u);  // enter, leave, enter
  EXPECT_FALSE(rec.events[1].entered);
}

// 100,000 random and mutated datagrams: nothing crashes, every one is counted, and the
// decoder still works afterwards.
TEST_F(Decoder, FuzzedDatagramsAreAllCountedAndNothingBreaks) {
  std::mt19937_64 rng(2026);
  const std::vector<Bytes> seeds = {
      from_hex("2f726967687468616e645f706f735f73637265656e0000002c6666660000000043a040004370400044bb8000"),
      from_hex("2f6a6f696e7400002c73696666660000725f68616e640000000000013dfcd6ea3e80000040000000"),
      tuio_frame({1, 2}, {{1, 0.2f, 0.3f}, {2, 0.4f, 0.5f}}, 7),
      osc([](auto& p) {
        p << osc::BeginMessage("/bodies/1/joints/HandRight") << 0.1f << 0.2f << 2.0f << "Tracked" << osc::EndMessage;
      }),
      osc([](auto& p) {
        p << osc::BeginBundleImmediate << osc::BeginBundleImmediate << osc::BeginMessage("/curtain/pointer") << "z"
          << 0.5f << 0.5f << osc::EndMessage << osc::EndBundle << osc::EndBundle;
      }),
      osc([](auto& p) {
        const char blob[8] = {1, 2, 3, 4, 5, 6, 7, 8};
        p << osc::BeginMessage("/blob") << osc::Blob(blob, 8) << "s" << osc::EndMessage;
      }),
  };
  std::uniform_int_distribution<int> byte(0, 255);
  const int total = 100000;
  std::uint64_t outcomes[3] = {};
  for (int i = 0; i < total; ++i) {
    Bytes b;
    const int kind = i % 6;
    if (kind == 0) {  // random bytes, random length
      b.resize(static_cast<std::size_t>(byte(rng)) * 4 % 256);
      for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
    } else {
      b = seeds[static_cast<std::size_t>(i) % seeds.size()];
      if (kind == 1) {  // bit flips
        for (int k = 0; k < 3; ++k)
          b[static_cast<std::size_t>(rng() % b.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      } else if (kind == 2) {  // truncation (truncated bundles among them)
        b.resize(static_cast<std::size_t>(rng() % (b.size() + 1)));
      } else if (kind == 3) {  // a size field (bundle element or blob) that lies
        const std::size_t at = (rng() % (b.size() / 4)) * 4;
        const std::uint32_t lie = static_cast<std::uint32_t>(rng());
        for (int k = 0; k < 4; ++k)
          b[at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(lie >> (24 - 8 * k));
      } else if (kind == 4) {  // a type tag replaced
        for (auto& x : b) {
          if (x == 'f' || x == 'i' || x == 's') {
            x = static_cast<std::uint8_t>("bfisZ[]hdT"[rng() % 10]);
            break;
          }
        }
      } else {  // random tail appended
        for (int k = 0; k < 8; ++k) b.push_back(static_cast<std::uint8_t>(byte(rng)));
      }
    }
    ++outcomes[static_cast<int>(feed(b, i * 1000))];
  }
  const OscCounters& c = input.counters();
  EXPECT_EQ(c.datagrams, static_cast<std::uint64_t>(total));
  EXPECT_EQ(outcomes[0] + outcomes[1] + outcomes[2], static_cast<std::uint64_t>(total));
  EXPECT_EQ(c.malformed, outcomes[static_cast<int>(DatagramOutcome::malformed)]);
  EXPECT_GT(c.malformed, 10000u);
  EXPECT_GT(outcomes[static_cast<int>(DatagramOutcome::decoded)], 10000u);
  // Still decodes correctly.
  rec.samples.clear();
  feed(seeds[0], total * 1000LL + 10'000'000'000LL);
  ASSERT_FALSE(rec.samples.empty());
  EXPECT_FLOAT_EQ(rec.samples.back().x, 320.5f);
}

TEST(OscScan, BlobSizeIsCheckedAgainstTheBytesPresent) {
  const std::uint8_t ok[] = {'/', 'a', 0, 0, ',', 'b', 0, 0, 0, 0, 0, 4, 1, 2, 3, 4};
  const std::uint8_t lie[] = {'/', 'a', 0, 0, ',', 'b', 0, 0, 0, 0, 0, 5, 1, 2, 3, 4};
  EXPECT_EQ(scan_packet(ok, sizeof ok), ScanResult::ok);
  EXPECT_EQ(scan_packet(lie, sizeof lie), ScanResult::arguments_overrun);
}

}  // namespace
}  // namespace curtain::input

namespace curtain::input {
namespace {

// 16 bytes that kill a server whose scan reads strings differently from oscpack. A scan
// that ends "/a" at its first NUL approves "/a" ,i <int>; oscpack ends a string at a NUL in
// the last byte of a word, so it reads the address "/a\0X,i\0\0", the tags ",bb" and a
// 64-byte blob (the first variant libFuzzer found said 1 GiB) and then reads far past the
// datagram. The scan must refuse the non-NUL padding.
TEST(OscScan, AStringWithNonNulPaddingIsRefusedSoOscpackNeverSeesIt) {
  const std::uint8_t killer[] = {'/', 'a', 0, 'X', ',', 'i', 0, 0, ',', 'b', 'b', 0, 0, 0, 0, 0x40};
  EXPECT_EQ(scan_packet(killer, sizeof killer), ScanResult::bad_address);
  DecodeRecorder rec;
  InputDef def;
  def.allow = {"10.9.9.9"};  // the sender is not allowed, and that was no protection
  OscDecoder input(def, TrackerContext{}, rec, rec);
  EXPECT_EQ(input.decode(killer, sizeof killer, Sender{0x7f000001, 5, 12345}, 0), DatagramOutcome::malformed);
  EXPECT_EQ(input.counters().malformed, 1u);
  EXPECT_TRUE(rec.samples.empty());
}

TEST(OscScan, PaddingMustBeNulInTypeTagsAndStringArguments) {
  // /x ,s "ab" with the string's last padding byte set.
  std::uint8_t message[] = {'/', 'x', 0, 0, ',', 's', 0, 0, 'a', 'b', 0, 0};
  EXPECT_EQ(scan_packet(message, sizeof message), ScanResult::ok);
  message[11] = 'Z';
  EXPECT_EQ(scan_packet(message, sizeof message), ScanResult::arguments_overrun);
  message[11] = 0;
  message[7] = 'Z';  // the type tags' padding
  EXPECT_EQ(scan_packet(message, sizeof message), ScanResult::bad_type_tags);
}

TEST(OscScan, AnArgumentMissingAtTheEndIsRefused) {
  // /x ,ii with one int: the second would be read past the message.
  const std::uint8_t message[] = {'/', 'x', 0, 0, ',', 'i', 'i', 0, 0, 0, 0, 7};
  EXPECT_EQ(scan_packet(message, sizeof message), ScanResult::arguments_overrun);
  const std::uint8_t doubles[] = {'/', 'x', 0, 0, ',', 'd', 0, 0, 0, 0, 0, 7};  // 4 of a double's 8 bytes
  EXPECT_EQ(scan_packet(doubles, sizeof doubles), ScanResult::arguments_overrun);
  DecodeRecorder rec;
  OscDecoder input(InputDef{}, TrackerContext{}, rec, rec);
  EXPECT_EQ(input.decode(message, sizeof message, Sender{0x7f000001, 5, 12345}, 0), DatagramOutcome::malformed);
}

// Each way a message's header can be wrong has its own result: fewer than 4 bytes, a
// size not a multiple of 4, an address without its '/' or its NUL, no type tags (OSC
// 1.0's older form) or tags that do not start with ',', tags without their NUL, an
// unknown tag, unbalanced array brackets. The smallest valid message has no arguments.
TEST(OscScan, EachWayAHeaderIsWrongHasItsOwnResult) {
  auto scan = [](const Bytes& b) { return scan_packet(b.data(), b.size()); };
  EXPECT_EQ(scan({}), ScanResult::too_short);
  EXPECT_EQ(scan({'/', 'a', 0}), ScanResult::too_short);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ','}), ScanResult::not_aligned);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', 0}), ScanResult::not_aligned);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', 0, 0}), ScanResult::not_aligned);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', 0, 0, 0}), ScanResult::ok);
  EXPECT_EQ(scan({'/', 0, 0, 0, ',', 0, 0, 0}), ScanResult::ok) << "the root address";
  EXPECT_EQ(scan({'a', 'b', 0, 0, ',', 0, 0, 0}), ScanResult::bad_address);
  EXPECT_EQ(scan({0, 0, 0, 0, ',', 0, 0, 0}), ScanResult::bad_address);
  EXPECT_EQ(scan({'/', 'a', 'b', 'c'}), ScanResult::bad_address) << "no NUL";
  EXPECT_EQ(scan({'/', 'a', 0, 0}), ScanResult::no_type_tags);
  EXPECT_EQ(scan({'/', 'a', 0, 0, 0, 0, 0, 7}), ScanResult::no_type_tags);
  EXPECT_EQ(scan({'/', 'a', 0, 0, 'i', 0, 0, 0}), ScanResult::no_type_tags);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', 'i', 'i', 'i'}), ScanResult::bad_type_tags) << "no NUL";
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', 'x', 0, 0}), ScanResult::bad_type_tags);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', ']', 0, 0}), ScanResult::bad_type_tags);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', '[', 0, 0}), ScanResult::bad_type_tags);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', ']', '[', 0}), ScanResult::bad_type_tags);
  EXPECT_EQ(scan({'/', 'a', 0, 0, ',', '[', ']', 0}), ScanResult::ok);
  // A bundle: its own size is checked first, then each element's.
  const Bytes bundle = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1};
  EXPECT_EQ(scan(bundle), ScanResult::ok) << "an empty bundle";
  Bytes ragged = bundle;
  ragged.insert(ragged.end(), {0, 0});
  EXPECT_EQ(scan(ragged), ScanResult::not_aligned);
  Bytes odd_element = bundle;
  odd_element.insert(odd_element.end(), {0, 0, 0, 6, '/', 'a', 0, 0, ',', 0, 0, 0});
  EXPECT_EQ(scan(odd_element), ScanResult::bad_bundle);
  Bytes one = bundle;
  one.insert(one.end(), {0, 0, 0, 8, '/', 'a', 0, 0, ',', 0, 0, 0});
  EXPECT_EQ(scan(one), ScanResult::ok);
}

TEST(OscScan, TheLayoutNamesEveryMessageAndArgument) {
  const Bytes b = osc([](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate << osc::BeginMessage("/a") << 1.5f << "hello" << osc::EndMessage
      << osc::BeginMessage("/bb") << osc::int32{7} << osc::EndMessage << osc::EndBundle;
  });
  std::vector<ScannedMessage> layout;
  ASSERT_EQ(scan_layout(b.data(), b.size(), layout), ScanResult::ok);
  ASSERT_EQ(layout.size(), 2u);
  EXPECT_EQ(layout[0].address, "/a");
  EXPECT_EQ(layout[0].tags, "fs");
  ASSERT_EQ(layout[0].arguments.size(), 2u);
  EXPECT_EQ(layout[0].arguments[1].size, 8u);  // "hello" + 3 NULs
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + layout[0].arguments[1].offset)), "hello");
  EXPECT_EQ(layout[1].address, "/bb");
  EXPECT_EQ(layout[1].arguments[0].tag, 'i');
  EXPECT_EQ(b[layout[1].arguments[0].offset + 3], 7);
}

// Every type tag OSC 1.0 and 1.1 define takes its own size in the layout: 4 bytes for
// i f c r m, 8 for h d t, a padded string for s S, a size word and padded bytes for b,
// nothing for T F N I and the array brackets. One byte short of the last is an overrun.
TEST(OscScan, EveryTypeTagTakesItsOwnSize) {
  Bytes b = {'/', 't', 0, 0};
  const std::string tags = ",ifcrmhdtsSbTFNI[i]";
  b.insert(b.end(), tags.begin(), tags.end());
  b.push_back(0);  // 19 + NUL = 20 bytes, aligned
  const std::size_t sizes[] = {4, 4, 4, 4, 4, 8, 8, 8, 4, 8, 12, 0, 0, 0, 0, 0, 4, 0};
  const std::size_t first = b.size();
  for (std::size_t k = 0; k < std::size(sizes); ++k) {
    for (std::size_t n = 0; n < sizes[k]; ++n) b.push_back(static_cast<std::uint8_t>(k + 1));
  }
  // The string arguments and the blob's size word must read as such.
  const std::size_t s_at = first + 44, big_s_at = s_at + 4, blob_at = big_s_at + 8;
  b[s_at + 2] = b[s_at + 3] = 0;  // "\x09\x09"
  b[big_s_at + 5] = b[big_s_at + 6] = b[big_s_at + 7] = 0;
  b[blob_at] = b[blob_at + 1] = b[blob_at + 2] = 0, b[blob_at + 3] = 5;  // 5 bytes, 3 of padding
  std::vector<ScannedMessage> layout;
  ASSERT_EQ(scan_layout(b.data(), b.size(), layout), ScanResult::ok);
  ASSERT_EQ(layout.size(), 1u);
  EXPECT_EQ(layout[0].tags, tags.substr(1));
  EXPECT_EQ(layout[0].size, b.size());
  ASSERT_EQ(layout[0].arguments.size(), std::size(sizes));
  std::size_t at = first;
  for (std::size_t k = 0; k < std::size(sizes); ++k) {
    SCOPED_TRACE(tags[k + 1]);
    EXPECT_EQ(layout[0].arguments[k].tag, tags[k + 1]);
    EXPECT_EQ(layout[0].arguments[k].offset, at);
    EXPECT_EQ(layout[0].arguments[k].size, sizes[k]);
    at += sizes[k];
  }
  EXPECT_EQ(scan_packet(b.data(), b.size() - 4), ScanResult::arguments_overrun) << "the last int cut off";
}

// A long alive list, handled in n log n (a flood of them must not cost quadratic time),
// ends exactly the ids that left it; the others stay.
TEST(TuioAlive, ALongAliveListEndsExactlyTheIdsThatLeftIt) {
  DecodeRecorder rec;
  InputDef def;
  def.max_sources = 2048;
  OscDecoder input(def, TrackerContext{}, rec, rec);
  auto frame = [&](int first, int count, int fseq, std::int64_t t) {
    const Bytes b = osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio/2Dcur") << "alive";
      for (int id = first; id < first + count; ++id) p << osc::int32{id};
      p << osc::EndMessage;
      for (int id = first; id < first + count; ++id) {
        p << osc::BeginMessage("/tuio/2Dcur") << "set" << osc::int32{id} << 0.5f << 0.5f << 0.0f << 0.0f << 0.0f
          << osc::EndMessage;
      }
      p << osc::BeginMessage("/tuio/2Dcur") << "fseq" << osc::int32{fseq} << osc::EndMessage << osc::EndBundle;
    });
    return input.decode(b.data(), b.size(), Sender{0x7f000001, 40000, 3333}, t);
  };
  ASSERT_EQ(frame(0, 100, 1, 0), DatagramOutcome::decoded);
  EXPECT_EQ(input.source_counters().active, 100u);
  frame(50, 100, 2, 10'000'000);  // 0..49 leave, 100..149 enter
  EXPECT_EQ(input.source_counters().active, 100u);
  EXPECT_EQ(input.source_counters().seen, 150u);
  std::size_t ends = 0;
  for (const auto& e : rec.events) ends += e.entered ? 0 : 1;
  EXPECT_EQ(ends, 50u);
}

// Found by the decode fuzzer: fseq is any int32 a sender likes, and the late-frame test
// subtracted two of them in 32 bits (2^28 + 23 - (-2^31 + 23) overflowed). Under
// TuioClient's rule a negative fseq always commits; the difference is taken in 64 bits.
TEST(TuioAlive, FseqFarBehindIsARestartNotAnOverflow) {
  DecodeRecorder rec;
  OscDecoder input(InputDef{}, TrackerContext{}, rec, rec);
  auto frame = [&](std::int32_t fseq, float x) {
    const Bytes b = osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio/2Dcur") << "alive" << osc::int32{1} << osc::EndMessage
        << osc::BeginMessage("/tuio/2Dcur") << "set" << osc::int32{1} << x << 0.5f << 0.0f << 0.0f << 0.0f
        << osc::EndMessage << osc::BeginMessage("/tuio/2Dcur") << "fseq" << osc::int32{fseq} << osc::EndMessage
        << osc::EndBundle;
    });
    input.decode(b.data(), b.size(), Sender{0x7f000001, 40000, 3333}, 0);
  };
  frame(std::numeric_limits<std::int32_t>::max() - 3, 0.25f);
  frame(std::numeric_limits<std::int32_t>::min() + 23, 0.5f);  // negative: always commits
  frame(23, 0.55f);                                            // far behind: a restarted tracker
  EXPECT_EQ(input.counters().late_frames, 0u);
  ASSERT_EQ(rec.samples.size(), 3u);
  frame(20, 0.75f);  // just behind that: late
  EXPECT_EQ(input.counters().late_frames, 1u);
  EXPECT_EQ(rec.samples.size(), 3u);
}

}  // namespace
}  // namespace curtain::input

namespace curtain::input {
namespace {

// The encoder writes exactly what oscpack writes for the same message, and its sizes are
// the ones the scan checks.
TEST(OscEncode, SizesArePaddedToFourBytes) {
  EXPECT_EQ(osc_padded_size(0), 0u);
  EXPECT_EQ(osc_padded_size(5), 8u);
  EXPECT_EQ(osc_string_size(0), 4u);  // the NUL alone
  EXPECT_EQ(osc_string_size(3), 4u);
  EXPECT_EQ(osc_string_size(4), 8u);
  EXPECT_EQ(osc_blob_size(0), 4u);  // the size word alone
  EXPECT_EQ(osc_blob_size(5), 12u);
}

TEST(OscEncode, MessagesAreWhatOscpackWrites) {
  EXPECT_EQ(synapse_keepalive("righthand"), osc([](osc::OutboundPacketStream& p) {
              p << osc::BeginMessage("/righthand_trackjointpos") << osc::int32{3} << osc::EndMessage;
            }));
  EXPECT_EQ(tear_event(7, 1.5f, -2.25f), osc([](osc::OutboundPacketStream& p) {
              p << osc::BeginMessage("/curtain/tear") << osc::int32{7} << 1.5f << -2.25f << osc::EndMessage;
            }));
  for (const bool entered : {true, false}) {
    EXPECT_EQ(pointer_event(entered, "tuio:127.0.0.1:3333:4:", "tuio"), osc([&](osc::OutboundPacketStream& p) {
                p << osc::BeginMessage(entered ? "/curtain/pointer/enter" : "/curtain/pointer/leave")
                  << "tuio:127.0.0.1:3333:4:"
                  << "tuio" << osc::EndMessage;
              }));
  }
  EXPECT_EQ(reset_event(),
            osc([](osc::OutboundPacketStream& p) { p << osc::BeginMessage("/curtain/reset") << osc::EndMessage; }));
  // Every string length modulo 4, so every amount of padding.
  for (const std::string json : {"", "{", "{}", "{\"a", "{\"a\"", "{\"a\":1}"}) {
    const StatusSummary s{.sim_time_s = 12.5,
                          .fps = 59.9,
                          .active_sources = 3,
                          .links_torn = 40,
                          .links_total = 9000,
                          .dropped_time_s = 0.25,
                          .state_json = json};
    EXPECT_EQ(status_reply(s), osc([&](osc::OutboundPacketStream& p) {
                p << osc::BeginMessage("/curtain/status") << 12.5f << 59.9f << osc::int32{3} << osc::int32{40}
                  << osc::int32{9000} << 0.25f << json.c_str() << osc::EndMessage;
              }))
        << json;
  }
  EXPECT_EQ(OscMessage("/x").int64(-2).string("v").bytes(), osc([](osc::OutboundPacketStream& p) {
              p << osc::BeginMessage("/x") << osc::int64{-2} << "v" << osc::EndMessage;
            }));
}

TEST(OscEncode, AStringEndsAtItsFirstNulSoTheScanAcceptsIt) {
  const Bytes b = OscMessage("/x").string(std::string("ab\0cd", 5)).bytes();
  EXPECT_EQ(b, OscMessage("/x").string("ab").bytes());
  EXPECT_EQ(scan_packet(b.data(), b.size()), ScanResult::ok);
}

}  // namespace
}  // namespace curtain::input
