// Every bridge curtain reads, through the decode entry: each emulator's frames
// (tests/support/bridge_emulators.cpp, built as the bridge's own source builds them) land
// where the default mapping says, counted under their dialect, with nothing unknown. Then
// the forms around them: OSCeleton's modes and user events, TUIO's alive list and frame
// rules, messages with a dialect's address in a form it does not send, custom mappings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <oscpack/osc/OscOutboundPacketStream.h>

#include "curtain/input/osc_decoder.hpp"
#include "tests/input/decode_recorder.hpp"
#include "tests/support/bridge_emulators.hpp"

namespace curtain::input {
namespace {

using testing::BridgeEmulator;
using testing::BridgeFrame;
using testing::Datagram;

constexpr std::int64_t kFrameNs = 33'333'333;
const Sender kFrom{0x7f000001, 50000, 7110};

// No filter and no dead zone, so positions can be checked exactly.
InputDef raw_def() {
  InputDef d;
  for (auto& m : d.mappings) {
    m.filter_min_cutoff_hz = 0.0f;
    m.dead_zone_px = 0.0f;
  }
  return d;
}

struct Harness {
  explicit Harness(InputDef def = raw_def())
      : input(def, TrackerContext{640.0f, 480.0f, 1.0f, 500'000'000}, rec, rec) {}
  void feed(const Datagram& d, std::int64_t t, Sender from = kFrom) {
    EXPECT_EQ(input.decode(d.data(), d.size(), from, t), DatagramOutcome::decoded);
  }
  void frames(const BridgeEmulator& e, int count, float u0 = 0.2f, float du = 0.01f, std::int64_t start = 0) {
    for (int i = 0; i < count; ++i) {
      for (const Datagram& d : e.frame(BridgeFrame{i, u0 + du * static_cast<float>(i), 0.4f, 2.0f})) {
        feed(d, start + kFrameNs * i);
      }
    }
  }
  std::uint64_t by_dialect(Dialect d) const { return input.source_counters().by_dialect[static_cast<std::size_t>(d)]; }
  DecodeRecorder rec;
  OscDecoder input;
};

Dialect dialect_named(const std::string& name) {
  for (std::size_t d = 0; d < kDialectCount; ++d) {
    if (name == dialect_name(static_cast<Dialect>(d))) return static_cast<Dialect>(d);
  }
  ADD_FAILURE() << "no dialect " << name;
  return Dialect::pointer;
}

class Bridge : public ::testing::TestWithParam<BridgeEmulator> {};

TEST_P(Bridge, ItsFramesBecomeItsHandsWhereTheDefaultMappingPutsThem) {
  const BridgeEmulator& e = GetParam();
  Harness h;
  h.frames(e, 10);
  const Dialect d = dialect_named(e.dialect);
  EXPECT_EQ(h.by_dialect(d), static_cast<std::uint64_t>(e.hands));
  EXPECT_EQ(h.input.source_counters().seen, static_cast<std::uint64_t>(e.hands)) << "no other dialect saw it";
  EXPECT_EQ(h.input.counters().unknown, 0u);
  EXPECT_EQ(h.input.counters().malformed, 0u);
  EXPECT_EQ(h.input.counters().late_frames, 0u);
  EXPECT_TRUE(h.rec.forms.empty()) << h.rec.forms.front();
  // The right hand's last sample: u = 0.29, v = 0.4 → (185.6, 192) px. It is the source
  // whose samples moved; the still left hand stays at (192, 264).
  ASSERT_FALSE(h.rec.samples.empty());
  const sim::PointerSample* right = nullptr;
  for (const auto& s : h.rec.samples) {
    if (std::fabs(s.y - 192.0f) < 2.0f && s.time_ns == kFrameNs * 9) right = &s;
  }
  ASSERT_NE(right, nullptr) << "no sample of the right hand in the last frame";
  const float tolerance = e.dialect == "mediapipe" ? 0.5f : 0.05f;
  EXPECT_NEAR(right->x, 640.0f * 0.29f, tolerance);
  EXPECT_EQ(right->action, sim::PointerAction::influence);
}

INSTANTIATE_TEST_SUITE_P(Emulated, Bridge, ::testing::ValuesIn(testing::bridge_emulators()),
                         [](const auto& param_info) {
                           std::string n = param_info.param.name;
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

// ---- OSCeleton's modes and events ----------------------------------------------------

TEST(Osceleton, RawMillimetresAreToldFromTheDefaultByDepthAndMapAlike) {
  Harness raw, normalised;
  raw.frames(testing::bridge_emulator("osceleton-xr"), 3);
  // The same hand in the default form.
  for (int i = 0; i < 3; ++i) {
    const float u = 0.2f + 0.01f * static_cast<float>(i);
    normalised.feed(osc([&](osc::OutboundPacketStream& p) {
                      p << osc::BeginMessage("/joint") << "r_hand" << osc::int32{1} << u << 0.4f
                        << 2000.0f * 7.8125f / 10000.0f << osc::EndMessage;
                    }),
                    kFrameNs * i);
  }
  ASSERT_FALSE(raw.rec.samples.empty());
  const auto& a = raw.rec.samples[raw.rec.samples.size() - 2];  // the right hand, last frame
  const auto& b = normalised.rec.samples.back();
  EXPECT_NEAR(a.x, b.x, 0.01f);
  EXPECT_NEAR(a.y, b.y, 0.01f);
}

TEST(Osceleton, ExplicitCoordinatesAndTheZMultiplierReachTheDepthGate) {
  // -mz 2: z doubled, so a hand 2 m away reads as 4 m; with z_multiplier = 2 the depth
  // gate (1.5 .. 2.5 m) sees 2 m again.
  auto hand_at = [](float z) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage("/joint") << "r_hand" << osc::int32{1} << 0.5f << 0.5f << z << osc::EndMessage;
    });
  };
  InputDef def = raw_def();
  auto& m = def.mappings[static_cast<std::size_t>(Dialect::osceleton)];
  m.gate = GateMode::depth;
  m.gate_min_m = 1.5f;
  m.gate_max_m = 2.5f;
  const float doubled = 2.0f * 2000.0f * 7.8125f / 10000.0f;
  Harness without(def);
  without.feed(hand_at(doubled), 0);
  EXPECT_EQ(without.rec.samples.back().action, sim::PointerAction::none) << "read as 4 m: outside the gate";
  m.z_multiplier = 2.0f;
  Harness with(def);
  with.feed(hand_at(doubled), 0);
  EXPECT_EQ(with.rec.samples.back().action, sim::PointerAction::influence);
  // raw_mm forced: 2000 (mm) is 2 m, and x, y are converted from mm.
  m.z_multiplier = 1.0f;
  m.coordinates = OsceletonCoordinates::raw_mm;
  Harness raw(def);
  raw.feed(osc([&](osc::OutboundPacketStream& p) {
             p << osc::BeginMessage("/joint") << "r_hand" << osc::int32{1} << 0.0f << 0.0f << 2000.0f
               << osc::EndMessage;
           }),
           0);
  EXPECT_EQ(raw.rec.samples.back().action, sim::PointerAction::influence);
  EXPECT_FLOAT_EQ(raw.rec.samples.back().x, 320.0f);  // X = 0 mm is the middle
  EXPECT_FLOAT_EQ(raw.rec.samples.back().y, 240.0f);
}

TEST(Osceleton, LostUserEndsOsceletonAndNuitrackUsersAndHandModeLosesUserZero) {
  Harness h;
  h.frames(testing::bridge_emulator("osceleton-xr"), 2);
  h.frames(testing::bridge_emulator("nuitrack"), 2);
  h.frames(testing::bridge_emulator("osceleton-n"), 2);
  EXPECT_EQ(h.input.source_counters().active, 5u);
  h.feed(osc([](osc::OutboundPacketStream& p) {
           p << osc::BeginMessage("/lost_user") << osc::int32{1} << osc::EndMessage;
         }),
         kFrameNs * 3);
  EXPECT_EQ(h.input.source_counters().active, 3u) << "OSCeleton's user 1 (two hands) ended";
  h.feed(osc([](osc::OutboundPacketStream& p) {
           p << osc::BeginMessage("/lost_user") << osc::int32{3} << osc::EndMessage;
         }),
         kFrameNs * 3);
  EXPECT_EQ(h.input.source_counters().active, 1u) << "nuitrack's user 3 ended";
  h.feed(osc([](osc::OutboundPacketStream& p) { p << osc::BeginMessage("/lost_user") << osc::EndMessage; }),
         kFrameNs * 3);
  EXPECT_EQ(h.input.source_counters().active, 0u) << "hand mode's lost hand";
  EXPECT_EQ(h.input.counters().unknown, 0u);
}

TEST(Osceleton, KitchenModeAndOfxSynapseShareJointSffAndAreToldApartByTheirNames) {
  Harness h;
  h.frames(testing::bridge_emulator("osceleton-k"), 2);
  h.frames(testing::bridge_emulator("ofxsynapse"), 2);
  EXPECT_EQ(h.by_dialect(Dialect::osceleton), 2u);
  EXPECT_EQ(h.by_dialect(Dialect::ofxsynapse), 2u);
  h.feed(osc([](osc::OutboundPacketStream& p) {
           p << osc::BeginMessage("/tracking_skeleton") << osc::int32{0} << osc::EndMessage;
         }),
         kFrameNs * 3);
  EXPECT_EQ(h.input.source_counters().active_by_dialect[static_cast<std::size_t>(Dialect::ofxsynapse)], 0u);
}

// ---- Wrong forms: counted per dialect and reported once each -------------------------

TEST(WrongForm, AMessageWithADialectsAddressButNotItsFormIsCountedUnderThatDialect) {
  Harness h;
  struct Case {
    Datagram bytes;
    Dialect dialect;
  };
  const std::vector<Case> cases = {
      {osc([](auto& p) {
         p << osc::BeginMessage("/joint") << "r_hand" << 1.0f << 2.0f << 3.0f << "x" << osc::EndMessage;
       }),
       Dialect::osceleton},
      {osc([](auto& p) { p << osc::BeginMessage("/tuio/3Dcur") << "set" << osc::int32{1} << osc::EndMessage; }),
       Dialect::tuio},
      {osc([](auto& p) { p << osc::BeginMessage("/tuio/2Dcur") << "set" << osc::int32{1} << 0.5f << osc::EndMessage; }),
       Dialect::tuio},
      {osc([](auto& p) { p << osc::BeginMessage("/tuio2/ptr") << osc::int32{1} << 0.5f << osc::EndMessage; }),
       Dialect::tuio2},
      {osc([](auto& p) { p << osc::BeginMessage("/bodies/0/joints/40") << 1.0f << 2.0f << 3.0f << osc::EndMessage; }),
       Dialect::azure},
      {osc([](auto& p) { p << osc::BeginMessage("/bodies/7/joints/HandLeft") << 1.0f << 2.0f << osc::EndMessage; }),
       Dialect::kinectv2},
      {osc([](auto& p) { p << osc::BeginMessage("/mediapipe/pose") << osc::int32{1} << 0.5f << osc::EndMessage; }),
       Dialect::mediapipe},
      {osc([](auto& p) { p << osc::BeginMessage("/osceleton2/joint") << "r_hand" << 1.0f << osc::EndMessage; }),
       Dialect::osceleton2},
      {osc([](auto& p) { p << osc::BeginMessage("/centroid/x") << 0.5f << 0.5f << osc::EndMessage; }),
       Dialect::kinect2osc},
      {osc([](auto& p) { p << osc::BeginMessage("/Right_Hand") << 1.0f << 2.0f << osc::EndMessage; }), Dialect::nimate},
      {osc([](auto& p) { p << osc::BeginMessage("/curtain/pointer") << 1.0f << osc::EndMessage; }), Dialect::pointer},
  };
  std::array<std::uint64_t, kDialectCount> expected{};
  for (const Case& c : cases) {
    h.feed(c.bytes, 0);
    h.feed(c.bytes, 1);  // the same form again: counted, not reported again
    expected[static_cast<std::size_t>(c.dialect)] += 2;
  }
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/nobody/sends/this") << 1.0f << osc::EndMessage; }), 0);
  EXPECT_EQ(h.input.counters().unknown_by_dialect, expected);
  EXPECT_EQ(h.input.counters().unknown, 2 * cases.size() + 1);
  EXPECT_EQ(h.input.source_counters().seen, 0u);
  // The sink hears every one; InputHandoff keeps the first of each form for the log.
  ASSERT_EQ(h.rec.forms.size(), 2 * cases.size() + 1);
  EXPECT_EQ(h.rec.forms[0], "osceleton /joint ,sfffs");
  EXPECT_EQ(h.rec.forms.back(), "- /nobody/sends/this ,f");
}

// ---- TUIO: the alive list decides ----------------------------------------------------

TEST(Tuio, ACursorHeldStillAndSilentStaysUntilTheAliveListDropsIt) {
  Harness h;
  const auto& split = testing::bridge_emulator("tuio-split");
  h.frames(split, 2);
  EXPECT_EQ(h.input.source_counters().active, 30u);
  // Nothing for 3 s (TuioServer sends nothing while nothing moves): pointer.timeout_ms
  // (500 ms) ends other sources; TUIO's cursors stay.
  h.input.expire(kFrameNs + 3'000'000'000);
  EXPECT_EQ(h.input.source_counters().active, 30u);
  // Their samples tell the sim the same: their own timeout, and a spread limit.
  EXPECT_EQ(h.rec.samples.back().timeout_ns, MappingDef::kHeldCursorBackstopNs);
  EXPECT_EQ(h.rec.samples.back().spread_limit_ns, SourceTracker::kHeldSpreadLimitNs);
  // A frame whose alive list has only cursors 1 and 2 ends the other 28.
  const std::int64_t later = kFrameNs + 3'100'000'000;
  h.feed(osc([](osc::OutboundPacketStream& p) {
           p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio/2Dcur") << "source"
             << "emulator@127.0.0.1" << osc::EndMessage << osc::BeginMessage("/tuio/2Dcur") << "alive" << osc::int32{1}
             << osc::int32{2} << osc::EndMessage << osc::BeginMessage("/tuio/2Dcur") << "fseq" << osc::int32{5}
             << osc::EndMessage << osc::EndBundle;
         }),
         later);
  EXPECT_EQ(h.input.source_counters().active, 2u);
  // The backstop: two minutes of silence end them too.
  h.input.expire(later + MappingDef::kHeldCursorBackstopNs);
  EXPECT_EQ(h.input.source_counters().active, 0u);
}

TEST(Tuio, ProfilesAreJointsSoFiducialsCanBeLeftOut) {
  InputDef def = raw_def();
  def.mappings[static_cast<std::size_t>(Dialect::tuio)].joints = {"2Dcur"};
  Harness h(def);
  h.frames(testing::bridge_emulator("tuio-2dobj"), 3);
  h.frames(testing::bridge_emulator("tuio-split"), 1);
  EXPECT_EQ(h.by_dialect(Dialect::tuio), 30u) << "the objects are read, not used";
  EXPECT_EQ(h.input.counters().unknown, 0u);
}

TEST(Tuio2, AFrameSplitOverBundlesCommitsAtItsAliveListAndLateFramesAreDropped) {
  Harness h;
  auto frm = [](osc::OutboundPacketStream& p, std::int32_t id) {
    p << osc::BeginMessage("/tuio2/frm") << id << osc::TimeTag(0) << osc::int32{0} << "t2" << osc::EndMessage;
  };
  auto ptr = [](osc::OutboundPacketStream& p, std::int32_t id, float x) {
    p << osc::BeginMessage("/tuio2/ptr") << id << osc::int32{0} << osc::int32{0} << x << 0.5f << 0.0f << 0.0f << 0.0f
      << 0.0f << osc::EndMessage;  // the short form, without the motion
  };
  // Frame 7 in two bundles: only the second has alv.
  h.feed(osc([&](auto& p) {
           p << osc::BeginBundleImmediate;
           frm(p, 7);
           ptr(p, 1, 0.25f);
           p << osc::EndBundle;
         }),
         0);
  EXPECT_TRUE(h.rec.samples.empty()) << "nothing commits before alv";
  h.feed(osc([&](auto& p) {
           p << osc::BeginBundleImmediate;
           frm(p, 7);
           ptr(p, 2, 0.75f);
           p << osc::BeginMessage("/tuio2/alv") << osc::int32{1} << osc::int32{2} << osc::EndMessage << osc::EndBundle;
         }),
         1);
  ASSERT_EQ(h.rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(h.rec.samples[0].x, 160.0f);
  EXPECT_FLOAT_EQ(h.rec.samples[1].x, 480.0f);
  // Frame 6 a moment later is late; frame 8 with only pointer 2 alive ends pointer 1.
  h.feed(osc([&](auto& p) {
           p << osc::BeginBundleImmediate;
           frm(p, 6);
           ptr(p, 1, 0.3f);
           p << osc::BeginMessage("/tuio2/alv") << osc::int32{1} << osc::int32{2} << osc::EndMessage << osc::EndBundle;
         }),
         2);
  EXPECT_EQ(h.input.counters().late_frames, 1u);
  EXPECT_EQ(h.rec.samples.size(), 2u);
  h.feed(osc([&](auto& p) {
           p << osc::BeginBundleImmediate;
           frm(p, 8);
           p << osc::BeginMessage("/tuio2/alv") << osc::int32{2} << osc::EndMessage << osc::EndBundle;
         }),
         3);
  EXPECT_EQ(h.input.source_counters().active, 1u);
  EXPECT_EQ(h.input.counters().unknown, 0u);
}

// A component whose frame's own alv leaves it out is not there: not followed, not ended
// later, and not taken up by a later alv that names it without a component of its own.
TEST(Tuio2, AComponentAbsentFromItsFramesAliveListIsNotThere) {
  Harness h;
  auto frame = [&](std::int32_t id, std::vector<std::pair<std::int32_t, float>> pointers,
                   std::vector<std::int32_t> alive, std::int64_t t) {
    h.feed(osc([&](osc::OutboundPacketStream& p) {
             p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio2/frm") << id << osc::TimeTag(0) << osc::int32{0}
               << "t2" << osc::EndMessage;
             for (const auto& [s_id, x] : pointers) {
               p << osc::BeginMessage("/tuio2/ptr") << s_id << osc::int32{0} << osc::int32{0} << x << 0.5f << 0.0f
                 << 0.0f << 0.0f << 0.0f << osc::EndMessage;
             }
             p << osc::BeginMessage("/tuio2/alv");
             for (const std::int32_t a : alive) p << a;
             p << osc::EndMessage << osc::EndBundle;
           }),
           t);
  };
  frame(3, {{5, 0.25f}, {6, 0.75f}}, {6}, 0);
  ASSERT_EQ(h.rec.samples.size(), 1u);
  EXPECT_FLOAT_EQ(h.rec.samples[0].x, 480.0f) << "pointer 6, not 5";
  EXPECT_EQ(h.input.source_counters().active, 1u);
  EXPECT_EQ(h.input.source_counters().seen, 1u);
  frame(4, {}, {5, 6}, 33'000'000);
  EXPECT_EQ(h.input.source_counters().active, 1u);
  EXPECT_EQ(h.rec.samples.size(), 1u);
  frame(5, {}, {}, 66'000'000);
  EXPECT_EQ(h.input.source_counters().active, 0u);
  ASSERT_EQ(h.rec.samples.size(), 2u);
  EXPECT_EQ(h.rec.samples[1].kind, sim::SampleKind::end);
  ASSERT_EQ(h.rec.events.size(), 2u) << "pointer 6 entered and left; 5 never did";
  EXPECT_FALSE(h.rec.events[1].entered);
  EXPECT_NE(h.rec.events[1].id.find("#6"), std::string::npos) << h.rec.events[1].id;
}

// One object may be sent as several components with one session id (a token and its
// bounds, say): each kind is its own joint, followed, held and ended by the alive list
// alike, and an id's components are kept apart from the next id's.
TEST(Tuio2, AComponentOfEachKindUnderOneSessionIdIsFollowedAndEndedOnItsOwn) {
  Harness h;
  auto frame = [&](std::int32_t id, const std::vector<std::int32_t>& with_components,
                   const std::vector<std::int32_t>& alive, std::int64_t t) {
    h.feed(osc([&](osc::OutboundPacketStream& p) {
             p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio2/frm") << id << osc::TimeTag(0) << osc::int32{0}
               << "t2" << osc::EndMessage;
             for (const std::int32_t s_id : with_components) {
               const float x = 0.1f * static_cast<float>(s_id);
               for (const char* kind : {"/tuio2/ptr", "/tuio2/tok"}) {
                 p << osc::BeginMessage(kind) << s_id << osc::int32{0} << osc::int32{0} << x << 0.5f << 0.0f
                   << osc::EndMessage;
               }
               p << osc::BeginMessage("/tuio2/bnd") << s_id << x << 0.5f << 0.0f << 0.1f << 0.1f << 0.01f
                 << osc::EndMessage;
             }
             p << osc::BeginMessage("/tuio2/alv");
             for (const std::int32_t a : alive) p << a;
             p << osc::EndMessage << osc::EndBundle;
           }),
           t);
  };
  auto left = [&](std::size_t from) {
    std::vector<std::string> out;
    for (std::size_t i = from; i < h.rec.events.size(); ++i) {
      const std::string& id = h.rec.events[i].id;
      if (!h.rec.events[i].entered) out.push_back(id.substr(id.find('#')));
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  frame(1, {4, 5, 6}, {4, 5, 6}, 0);
  EXPECT_EQ(h.rec.samples.size(), 9u);
  EXPECT_EQ(h.input.source_counters().active, 9u) << "three ids, three kinds each";
  // Named again without components: all nine held, none ended.
  frame(2, {}, {4, 5, 6}, kFrameNs);
  EXPECT_EQ(h.input.source_counters().active, 9u);
  EXPECT_TRUE(left(0).empty());
  // Sent again, then named again: still nine, each followed once.
  frame(3, {4, 5, 6}, {4, 5, 6}, 2 * kFrameNs);
  EXPECT_EQ(h.input.source_counters().active, 9u);
  const std::size_t before_drop = h.rec.events.size();
  frame(4, {}, {5}, 3 * kFrameNs);
  EXPECT_EQ(h.input.source_counters().active, 3u);
  EXPECT_EQ(left(before_drop), (std::vector<std::string>{"#4:bnd", "#4:ptr", "#4:tok", "#6:bnd", "#6:ptr", "#6:tok"}));
  const std::size_t before_end = h.rec.events.size();
  frame(5, {}, {}, 4 * kFrameNs);
  EXPECT_EQ(h.input.source_counters().active, 0u);
  EXPECT_EQ(left(before_end), (std::vector<std::string>{"#5:bnd", "#5:ptr", "#5:tok"}));
  EXPECT_EQ(h.input.counters().unknown, 0u);
}

// Frame state (the last frame number, to drop late frames) is kept for 64 senders ×
// profiles or sources; a 65th takes the place of the one heard from longest ago.
template <class Send>
void expect_the_oldest_of_64_frames_gives_way(Send send) {
  Harness h;
  constexpr int kKept = 64;
  auto sender = [](int i) { return Sender{0x7f000001, static_cast<std::uint16_t>(50000 + i), 3333}; };
  std::int64_t t = 0;
  for (int i = 0; i < kKept; ++i) send(h, sender(i), 10, t += 1000);
  // Each is heard from again, out of order, so the oldest is neither the first nor the
  // last sender: frame 9 is late for all 64.
  constexpr int kOldest = 37;
  for (int k = 0; k < kKept; ++k) send(h, sender((kOldest + k) % kKept), 9, t += 1000);
  EXPECT_EQ(h.input.counters().late_frames, std::uint64_t{kKept}) << "64 frames are kept";
  send(h, sender(kKept), 10, t += 1000);
  for (int i = 0; i <= kKept; ++i) {
    if (i != kOldest) send(h, sender(i), 9, t += 1000);
  }
  EXPECT_EQ(h.input.counters().late_frames, std::uint64_t{2 * kKept}) << "the other 63 and the new one are kept";
  send(h, sender(kOldest), 9, t += 1000);
  EXPECT_EQ(h.input.counters().late_frames, std::uint64_t{2 * kKept}) << "the oldest was dropped: it starts afresh";
}

TEST(Tuio, SixtyFourSendersKeepTheirFrameNumbersAndANewOneReplacesTheOldest) {
  expect_the_oldest_of_64_frames_gives_way([](Harness& h, const Sender& from, std::int32_t fseq, std::int64_t t) {
    h.feed(osc([&](osc::OutboundPacketStream& p) {
             p << osc::BeginMessage("/tuio/2Dcur") << "fseq" << fseq << osc::EndMessage;
           }),
           t, from);
  });
}

TEST(Tuio2, SixtyFourSourcesKeepTheirFrameIdsAndANewOneReplacesTheOldest) {
  expect_the_oldest_of_64_frames_gives_way([](Harness& h, const Sender& from, std::int32_t id, std::int64_t t) {
    h.feed(osc([&](osc::OutboundPacketStream& p) {
             p << osc::BeginMessage("/tuio2/frm") << id << osc::TimeTag(0) << osc::int32{0} << "t2" << osc::EndMessage;
           }),
           t, from);
  });
}

// ---- Users that leave by count -------------------------------------------------------

TEST(Counts, FewerHandsOrBlobsThanBeforeEndTheOthers) {
  Harness h;
  h.frames(testing::bridge_emulator("mediapipe-hands"), 2);
  h.frames(testing::bridge_emulator("kinect2osc"), 2);
  EXPECT_EQ(h.input.source_counters().active, 4u);
  h.feed(osc([](auto& p) {
           p << osc::BeginMessage("/mediapipe/hands") << osc::int32{1};
           for (int k = 0; k < 21 * 4; ++k) p << 0.5f;
           p << osc::EndMessage;
         }),
         kFrameNs * 3);
  EXPECT_EQ(h.input.source_counters().active_by_dialect[static_cast<std::size_t>(Dialect::mediapipe)], 1u);
  h.feed(osc([](auto& p) {
           p << osc::BeginBundleImmediate << osc::BeginMessage("/count") << osc::int32{0} << osc::EndMessage
             << osc::EndBundle;
         }),
         kFrameNs * 3);
  EXPECT_EQ(h.input.source_counters().active_by_dialect[static_cast<std::size_t>(Dialect::kinect2osc)], 0u);
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/mediapipe/pose") << osc::int32{0} << osc::EndMessage; }),
         kFrameNs * 4);
  EXPECT_EQ(h.input.counters().unknown, 0u);
}

TEST(Azure, TheTorsoGateUsesTheSpineChest) {
  InputDef def = raw_def();
  auto& m = def.mappings[static_cast<std::size_t>(Dialect::azure)];
  m.gate = GateMode::torso_distance;
  m.gate_min_m = 0.3f;
  m.gate_max_m = 1.0f;
  Harness h(def);
  // The emulator puts the hands 0.4 m in front of the other joints, SPINE_CHEST among them.
  h.frames(testing::bridge_emulator("azure"), 2);
  ASSERT_FALSE(h.rec.samples.empty());
  EXPECT_EQ(h.rec.samples.back().action, sim::PointerAction::influence);
  EXPECT_EQ(h.rec.events[0].id, "azure:127.0.0.1:50000:0:HAND_LEFT");
}

// ---- Custom mappings -----------------------------------------------------------------

// A [custom.<name>] table reading `address`, unfiltered and without a dead zone, so a
// sample lands exactly where its mapping puts it.
CustomMappingDef raw_custom(std::string name, std::string address) {
  CustomMappingDef c;
  c.name = std::move(name);
  c.address = std::move(address);
  c.mapping.filter_min_cutoff_hz = 0.0f;
  c.mapping.dead_zone_px = 0.0f;
  return c;
}

TEST(Custom, AnAddressPatternWithCapturesAndPointsDrivesTheTracker) {
  InputDef def = raw_def();
  CustomMappingDef hands = raw_custom("hands", "/person/{id}/*/{joint}");
  hands.types = "ff";
  hands.mapping.joints = {"right"};
  hands.end_address = "/person/{id}/gone";
  CustomMappingDef packed = raw_custom("packed", "/landmarks");
  packed.id_arg = 0;
  packed.x_arg = 1;
  packed.y_arg = 2;
  packed.points = 3;
  packed.stride = 2;
  packed.point_names = {"a", "b", "c"};
  packed.mapping.x_min = 0.0f, packed.mapping.x_max = 100.0f;
  def.custom = {hands, packed};
  Harness h(def);
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/person/7/hand/right") << 0.25f << 0.5f << osc::EndMessage; }), 0);
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/person/7/hand/left") << 0.25f << 0.5f << osc::EndMessage; }), 0);
  ASSERT_EQ(h.rec.samples.size(), 1u) << "only the joints listed";
  EXPECT_FLOAT_EQ(h.rec.samples[0].x, 160.0f);
  EXPECT_EQ(h.rec.events[0].id, "custom.hands:127.0.0.1:50000:7:right");
  h.feed(osc([](auto& p) {
           p << osc::BeginMessage("/landmarks") << "p1" << 10.0f << 0.1f << 50.0f << 0.2f << osc::int32{100} << 0.3f
             << osc::EndMessage;
         }),
         0);
  ASSERT_EQ(h.rec.samples.size(), 4u);
  EXPECT_FLOAT_EQ(h.rec.samples[1].x, 64.0f);
  EXPECT_FLOAT_EQ(h.rec.samples[2].x, 320.0f);
  EXPECT_FLOAT_EQ(h.rec.samples[3].x, 640.0f) << "an int is a number too";
  EXPECT_EQ(h.by_dialect(Dialect::custom), 4u);
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/person/7/gone") << osc::EndMessage; }), 1);
  EXPECT_EQ(h.input.source_counters().active, 3u);
  // The right address in the wrong form is counted under custom.
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/person/7/hand/right") << 0.25f << osc::EndMessage; }), 2);
  EXPECT_EQ(h.input.counters().unknown_by_dialect[static_cast<std::size_t>(Dialect::custom)], 1u);
  // A pattern takes whole parts only.
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/person/7/hand/right/extra") << 0.25f << 0.5f << osc::EndMessage; }),
         2);
  EXPECT_EQ(h.input.counters().unknown_by_dialect[static_cast<std::size_t>(Dialect::custom)], 1u);
  EXPECT_EQ(h.input.counters().unknown, 2u);
}

// Each part of a pattern matches exactly one non-empty part of the address: a capture or
// a "*" never takes an empty part, literals are case-sensitive, and neither side may
// have parts left over.
TEST(Custom, EachPatternPartTakesExactlyOneNonEmptyAddressPart) {
  InputDef def = raw_def();
  CustomMappingDef hands = raw_custom("hands", "/person/{id}/*/{joint}");
  hands.types = "ff";
  hands.mapping.joints = {};  // every joint
  def.custom = {hands};
  Harness h(def);
  auto send = [&](const char* address) {
    h.feed(osc([&](auto& p) { p << osc::BeginMessage(address) << 0.25f << 0.5f << osc::EndMessage; }), 0);
  };
  for (const char* address : {"/person//hand/right", "/person/7//right", "/person/7/hand/", "/person/7/hand",
                              "/Person/7/hand/right", "/person/7/hand/right/", "/person", "/"}) {
    SCOPED_TRACE(address);
    send(address);
    EXPECT_TRUE(h.rec.samples.empty());
  }
  EXPECT_EQ(h.input.counters().unknown, 8u);
  EXPECT_EQ(h.input.counters().unknown_by_dialect[static_cast<std::size_t>(Dialect::custom)], 0u);
  send("/person/12/x/left_hand");
  ASSERT_EQ(h.rec.samples.size(), 1u);
  ASSERT_EQ(h.rec.events.size(), 1u);
  EXPECT_EQ(h.rec.events[0].id, "custom.hands:127.0.0.1:50000:12:left_hand");
}

// The other ways a custom table names and ends what it reads: the joint from an argument,
// points past the named ones named by their index, an end message whose id is the
// address's {id} (or an argument that must be there), and addresses claimed to be ignored.
TEST(Custom, JointArgumentsIndexNamesEndMessagesAndIgnoredAddresses) {
  InputDef def = raw_def();
  CustomMappingDef named = raw_custom("named", "/j/{id}");
  named.joint_arg = 0;
  named.x_arg = 1;
  named.y_arg = 2;
  named.end_address = "/j/{id}/gone";
  named.ignore_addresses = {"/j/{id}/hello", "/meta/*"};
  CustomMappingDef packed = raw_custom("packed", "/p");
  packed.id_arg = 0;
  packed.x_arg = 1;
  packed.y_arg = 2;
  packed.points = 3;
  packed.stride = 2;
  packed.point_names = {"first"};
  packed.end_address = "/p/off";
  packed.end_id_arg = 0;
  def.custom = {named, packed};
  Harness h(def);
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/j/4") << "thumb" << 0.25f << 0.5f << osc::EndMessage; }), 0);
  h.feed(osc([](auto& p) {
           p << osc::BeginMessage("/p") << osc::int32{9} << 0.1f << 0.1f << 0.2f << 0.2f << 0.3f << 0.3f
             << osc::EndMessage;
         }),
         0);
  ASSERT_EQ(h.rec.events.size(), 4u);
  EXPECT_EQ(h.rec.events[0].id, "custom.named:127.0.0.1:50000:4:thumb");
  EXPECT_EQ(h.rec.events[1].id, "custom.packed:127.0.0.1:50000:9:first");
  EXPECT_EQ(h.rec.events[2].id, "custom.packed:127.0.0.1:50000:9:1");
  EXPECT_EQ(h.rec.events[3].id, "custom.packed:127.0.0.1:50000:9:2");
  EXPECT_EQ(h.input.source_counters().active, 4u);
  // Ignored addresses are claimed, not unknown, and change nothing.
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/j/4/hello") << osc::EndMessage; }), 1);
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/meta/fps") << 30.0f << osc::EndMessage; }), 1);
  EXPECT_EQ(h.input.counters().unknown, 0u);
  EXPECT_EQ(h.input.source_counters().active, 4u);
  // An end without the argument that holds its id is the table's wrong form.
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/p/off") << osc::EndMessage; }), 2);
  EXPECT_EQ(h.input.counters().unknown_by_dialect[static_cast<std::size_t>(Dialect::custom)], 1u);
  EXPECT_EQ(h.input.source_counters().active, 4u);
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/p/off") << osc::int32{9} << osc::EndMessage; }), 3);
  EXPECT_EQ(h.input.source_counters().active, 1u) << "user 9's three points ended";
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/j/5/gone") << osc::EndMessage; }), 4);
  EXPECT_EQ(h.input.source_counters().active, 1u) << "user 5 is not user 4";
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/j/4/gone") << osc::EndMessage; }), 4);
  EXPECT_EQ(h.input.source_counters().active, 0u);
}

}  // namespace
}  // namespace curtain::input
