// Every drop counted, at the decode entry: what the decoder refuses moves the counter the
// state file documents for it (README, Commands; docs/architecture.md, Bridges), and what a
// bridge says it does not see (a NaN visibility or confidence) is not taken as seen.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <oscpack/osc/OscOutboundPacketStream.h>

#include "curtain/input/osc_decoder.hpp"
#include "tests/input/decode_recorder.hpp"

namespace curtain::input {
namespace {

using Bytes = std::vector<std::uint8_t>;

const Sender kTable{0x7f000001, 40000, 3333};
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

InputDef raw_def() {
  InputDef d;
  for (auto& m : d.mappings) {  // no filter, dead zone or speed limit, so positions are exact
    m.filter_min_cutoff_hz = 0.0f;
    m.dead_zone_px = 0.0f;
    m.max_speed_px_s = 1e9f;
  }
  d.osc.max_datagram = 65507;
  return d;
}

struct Harness {
  explicit Harness(const InputDef& def = raw_def())
      : input(def, TrackerContext{640.0f, 480.0f, 1.0f, 500'000'000}, rec, rec) {}
  void feed(const Bytes& b, std::int64_t t = 0, const Sender& from = kTable) {
    ASSERT_EQ(input.decode(b.data(), b.size(), from, t), DatagramOutcome::decoded);
  }
  const OscCounters& counters() const { return input.counters(); }
  DecodeRecorder rec;
  OscDecoder input;
};

// ---- TUIO 2.0 ------------------------------------------------------------------------

void frm(osc::OutboundPacketStream& p, std::uint32_t id) {
  p << osc::BeginMessage("/tuio2/frm") << static_cast<osc::int32>(id) << osc::TimeTag(0) << osc::int32{0} << "table"
    << osc::EndMessage;
}
void ptr(osc::OutboundPacketStream& p, std::int32_t id, float x) {
  p << osc::BeginMessage("/tuio2/ptr") << id << osc::int32{0} << osc::int32{0} << x << 0.5f << 0.0f << 0.0f << 0.0f
    << 0.0f << osc::EndMessage;
}
void alv(osc::OutboundPacketStream& p, std::int32_t id) {
  p << osc::BeginMessage("/tuio2/alv") << id << osc::EndMessage;
}
// One whole frame: frm `id`, pointer 1 at x, alv 1.
Bytes tuio2_frame(std::uint32_t id, float x) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate;
    frm(p, id);
    ptr(p, 1, x);
    alv(p, 1);
    p << osc::EndBundle;
  });
}

TEST(Tuio2Accounting, PointersAndAliveListsBeforeAnyFrameAreCountedAsOrphaned) {
  Harness h;
  h.feed(osc([](auto& p) { ptr(p, 1, 0.25f); }));
  h.feed(osc([](auto& p) { alv(p, 1); }));
  h.feed(osc([](auto& p) {
    p << osc::BeginMessage("/tuio2/tok") << osc::int32{2} << osc::int32{0} << osc::int32{0} << 0.5f << 0.5f << 0.0f
      << osc::EndMessage;
  }));
  EXPECT_EQ(h.counters().orphaned, 3u);
  EXPECT_TRUE(h.rec.samples.empty());
  EXPECT_EQ(h.counters().unknown, 0u) << "the forms are right; only the frame is missing";
  EXPECT_EQ(h.counters().late_frames, 0u);
  // Another sender's frame does not adopt them, and once this sender has a frame its
  // components count nowhere but in its samples.
  h.feed(tuio2_frame(1, 0.25f), 1, Sender{0x7f000001, 40001, 3333});
  h.feed(osc([](auto& p) { ptr(p, 1, 0.25f); }), 2);
  EXPECT_EQ(h.counters().orphaned, 4u);
  h.feed(tuio2_frame(1, 0.75f), 3);
  EXPECT_EQ(h.counters().orphaned, 4u);
  ASSERT_EQ(h.rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(h.rec.samples[1].x, 480.0f);
}

TEST(Tuio2Accounting, AFrameIdThatWrapsPastTheTopIsNewerNotLate) {
  Harness h;
  const std::uint32_t ids[] = {0xFFFFFFFEu, 0xFFFFFFFFu, 1u, 2u};  // 0 is reserved: a server skips it
  for (int k = 0; k < 4; ++k) h.feed(tuio2_frame(ids[k], 0.1f * static_cast<float>(k + 1)), k * 10'000'000);
  EXPECT_EQ(h.counters().late_frames, 0u);
  ASSERT_EQ(h.rec.samples.size(), 4u) << "every frame committed";
  EXPECT_FLOAT_EQ(h.rec.samples[3].x, 0.4f * 640.0f);
  // A frame from before the wrap, arriving now, is late.
  h.feed(tuio2_frame(0xFFFFFFF0u, 0.9f), 40'000'000);
  EXPECT_EQ(h.counters().late_frames, 1u);
  EXPECT_EQ(h.rec.samples.size(), 4u);
}

TEST(Tuio2Accounting, TheSerialWindowIsHalfTheIdSpace) {
  Harness h;
  h.feed(tuio2_frame(5, 0.1f), 0);
  // 2^31 - 1 behind 5 (modulo 2^32): before it, so late.
  h.feed(tuio2_frame(5u + 0x80000001u, 0.2f), 1);
  EXPECT_EQ(h.counters().late_frames, 1u);
  // Exactly 2^31 away is left undefined by RFC 1982; curtain takes it as newer.
  h.feed(tuio2_frame(5u + 0x80000000u, 0.3f), 2);
  EXPECT_EQ(h.counters().late_frames, 1u);
  ASSERT_EQ(h.rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(h.rec.samples[1].x, 0.3f * 640.0f);
  // An id behind by more than a second's frames is still late within the second; after a
  // second of silence it is a restarted server.
  h.feed(tuio2_frame(6, 0.4f), 3);
  EXPECT_EQ(h.counters().late_frames, 2u) << "6 is 2^31 - 1 behind 2^31 + 5";
  h.feed(tuio2_frame(6, 0.5f), 2'000'000'000);
  EXPECT_EQ(h.counters().late_frames, 2u);
  EXPECT_EQ(h.rec.samples.size(), 3u);
}

// ptr, tok and bnd are read as points (bnd's x y come right after its session id); the
// other TUIO 2.0 components (chg, sym, ocg, ...) are read past, whatever their arguments,
// once they start with a session id. Each read component has its own wrong form.
TEST(Tuio2Accounting, PtrTokAndBndArePointsAndTheOtherComponentsAreReadPast) {
  Harness h;
  h.feed(osc([](auto& p) {
    p << osc::BeginBundleImmediate;
    frm(p, 1);
    ptr(p, 1, 0.25f);
    p << osc::BeginMessage("/tuio2/tok") << osc::int32{2} << osc::int32{0} << osc::int32{0} << 0.5f << 0.5f << 0.0f
      << osc::EndMessage;
    p << osc::BeginMessage("/tuio2/bnd") << osc::int32{3} << 0.75f << 0.25f << 0.0f << 0.1f << 0.1f << 0.01f
      << osc::EndMessage;
    // Addresses before and after bnd's, with a session id and two numbers like a bnd.
    for (const char* address : {"/tuio2/chg", "/tuio2/sym", "/tuio2/ocg", "/tuio2/s3d", "/tuio2/zzz", "/tuio2/a2d"}) {
      p << osc::BeginMessage(address) << osc::int32{4} << 0.1f << 0.9f << osc::EndMessage;
    }
    p << osc::BeginMessage("/tuio2/sym") << osc::int32{5} << osc::int32{0} << osc::int32{0} << "group"
      << "data" << osc::EndMessage;
    p << osc::BeginMessage("/tuio2/alv") << osc::int32{1} << osc::int32{2} << osc::int32{3} << osc::int32{4}
      << osc::int32{5} << osc::EndMessage << osc::EndBundle;
  }));
  ASSERT_EQ(h.rec.samples.size(), 3u) << "ptr, tok and bnd; nothing else";
  EXPECT_FLOAT_EQ(h.rec.samples[0].x, 0.25f * 640.0f);
  EXPECT_FLOAT_EQ(h.rec.samples[0].y, 0.5f * 480.0f);
  EXPECT_FLOAT_EQ(h.rec.samples[1].x, 0.5f * 640.0f);
  EXPECT_FLOAT_EQ(h.rec.samples[1].y, 0.5f * 480.0f);
  EXPECT_FLOAT_EQ(h.rec.samples[2].x, 0.75f * 640.0f);
  EXPECT_FLOAT_EQ(h.rec.samples[2].y, 0.25f * 480.0f);
  // Each named by the frame's source, its session id and its kind.
  std::vector<std::string> entered;
  for (const SourceEvent& e : h.rec.events) entered.push_back(e.id.substr(e.id.rfind(':', e.id.rfind(':') - 1) + 1));
  EXPECT_EQ(entered, (std::vector<std::string>{"table#1:ptr", "table#2:tok", "table#3:bnd"}));
  EXPECT_EQ(h.counters().unknown, 0u);
  EXPECT_TRUE(h.rec.forms.empty());
  // Wrong forms: bnd without its y, tok without its ids, an unread one not led by an id.
  h.feed(osc([](auto& p) {
    p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio2/bnd") << osc::int32{3} << 0.75f << osc::EndMessage
      << osc::BeginMessage("/tuio2/tok") << osc::int32{2} << 0.5f << 0.5f << osc::EndMessage
      << osc::BeginMessage("/tuio2/chg") << "x" << 0.5f << 0.5f << osc::EndMessage << osc::BeginMessage("/tuio2/zzz")
      << 0.5f << osc::EndMessage << osc::EndBundle;
  }));
  const std::vector<std::string> forms = {"tuio2 /tuio2/bnd ,if", "tuio2 /tuio2/tok ,iff", "tuio2 /tuio2/chg ,sff",
                                          "tuio2 /tuio2/zzz ,f"};
  EXPECT_EQ(h.rec.forms, forms);
  EXPECT_EQ(h.counters().unknown, 4u);
  EXPECT_EQ(h.rec.samples.size(), 3u);
}

TEST(Tuio2Accounting, ComponentsPastTheFrameLimitAreCounted) {
  Harness h;
  // One frame split over six bundles with the same id, 1,200 pointers in all.
  for (int bundle = 0; bundle < 6; ++bundle) {
    h.feed(osc([&](auto& p) {
      p << osc::BeginBundleImmediate;
      frm(p, 9);
      for (int k = 0; k < 200; ++k) ptr(p, bundle * 200 + k, 0.5f);
      p << osc::EndBundle;
    }));
  }
  EXPECT_EQ(h.counters().frame_overflow, 1200u - 1024u);
  EXPECT_EQ(h.counters().orphaned, 0u);
}

// Components their frame's alv leaves out take no room in the alive list: a frame of
// 1,000 pointers that its alv does not name, beside the 40 it does (alive from the frame
// before), overflows nothing (1,040 would), and the 40 stay followed.
TEST(Tuio2Accounting, ComponentsAbsentFromTheAliveListTakeNoRoomInIt) {
  Harness h;
  h.feed(osc([&](auto& p) {
    p << osc::BeginBundleImmediate;
    frm(p, 1);
    for (int k = 0; k < 40; ++k) ptr(p, k, 0.5f);
    p << osc::BeginMessage("/tuio2/alv");
    for (int k = 0; k < 40; ++k) p << osc::int32{k};
    p << osc::EndMessage << osc::EndBundle;
  }));
  ASSERT_EQ(h.input.source_counters().active, 40u);
  for (int bundle = 0; bundle < 5; ++bundle) {
    h.feed(osc([&](auto& p) {
      p << osc::BeginBundleImmediate;
      frm(p, 2);
      for (int k = 0; k < 200; ++k) ptr(p, 1000 + bundle * 200 + k, 0.25f);
      if (bundle == 4) {
        p << osc::BeginMessage("/tuio2/alv");
        for (int k = 0; k < 40; ++k) p << osc::int32{k};
        p << osc::EndMessage;
      }
      p << osc::EndBundle;
    }));
  }
  EXPECT_EQ(h.counters().frame_overflow, 0u);
  EXPECT_EQ(h.input.source_counters().active, 40u);
  EXPECT_EQ(h.input.source_counters().seen, 40u) << "none of the 1,000 was there";
}

// ---- TUIO 1.1 ------------------------------------------------------------------------

TEST(TuioAccounting, SetsPastTheFrameLimitAreCounted) {
  Harness h;
  for (int bundle = 0; bundle < 11; ++bundle) {
    h.feed(osc([&](auto& p) {
      p << osc::BeginBundleImmediate;
      for (int k = 0; k < 100; ++k) {
        p << osc::BeginMessage("/tuio/2Dcur") << "set" << osc::int32{bundle * 100 + k} << 0.5f << 0.5f << 0.0f << 0.0f
          << 0.0f << osc::EndMessage;
      }
      p << osc::EndBundle;
    }));
  }
  EXPECT_EQ(h.counters().frame_overflow, 1100u - 1024u);
  // The same cursor set again in the frame replaces its entry: no overflow.
  h.feed(osc([](auto& p) {
    p << osc::BeginMessage("/tuio/2Dcur") << "set" << osc::int32{3} << 0.25f << 0.5f << 0.0f << 0.0f << 0.0f
      << osc::EndMessage;
  }));
  EXPECT_EQ(h.counters().frame_overflow, 1100u - 1024u);
}

// ---- MediaPipe, OSCeleton-KinectSDK2 ------------------------------------------------

// A /mediapipe/pose with every landmark at (0.5, 0.5) and visibility 1, except the two
// wrists' visibility.
Bytes pose(float left_wrist_visibility, float right_wrist_visibility) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage("/mediapipe/pose") << osc::int32{1};
    for (int landmark = 0; landmark < 33; ++landmark) {
      const float visibility = landmark == 15 ? left_wrist_visibility : landmark == 16 ? right_wrist_visibility : 1.0f;
      p << 0.5f << 0.5f << 0.0f << visibility;
    }
    p << osc::EndMessage;
  });
}

TEST(MediapipeAccounting, ANanOrInfiniteVisibilityIsNotVisible) {
  Harness h;
  h.feed(pose(0.9f, kNaN));
  ASSERT_EQ(h.rec.samples.size(), 1u) << "the right wrist, NaN, is not seen";
  ASSERT_EQ(h.rec.events.size(), 1u);
  EXPECT_NE(h.rec.events[0].id.find("left_wrist"), std::string::npos) << h.rec.events[0].id;
  h.feed(pose(kInf, -kInf), 1'000'000);
  h.feed(pose(0.4f, kNaN), 2'000'000);
  EXPECT_EQ(h.rec.samples.size(), 1u);
  EXPECT_EQ(h.input.source_counters().seen, 1u);
  // MediaPipe saying it does not see a landmark is no drop: nothing else moves.
  EXPECT_EQ(h.counters().invalid_coordinates, 0u);
  EXPECT_EQ(h.counters().unknown, 0u);
  h.feed(pose(0.5f, 0.5f), 3'000'000);
  EXPECT_EQ(h.rec.samples.size(), 3u) << "0.5 is visible";
}

TEST(Osceleton2Accounting, ANanConfidenceIsNotTrackedAndAHandBeyondTwoIsAWrongForm) {
  InputDef def = raw_def();
  def.mappings[static_cast<std::size_t>(Dialect::osceleton2)].joints = {"r_hand", "hand_right"};
  Harness h(def);
  auto joint = [](float confidence) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage("/osceleton2/joint") << "r_hand" << osc::int32{0} << osc::int32{1} << 100.0f << -200.0f
        << 1500.0f << confidence << 0.0 << osc::EndMessage;
    });
  };
  auto hand = [](std::int32_t which, float confidence) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage("/osceleton2/hand") << osc::int32{0} << osc::int32{1} << which << 100.0f << -200.0f
        << 1500.0f << confidence << osc::int32{2} << 1.0f << 0.0 << osc::EndMessage;
    });
  };
  h.feed(joint(kNaN));
  h.feed(joint(kInf));
  h.feed(hand(2, kNaN));
  EXPECT_TRUE(h.rec.samples.empty());
  h.feed(joint(1.0f));
  h.feed(hand(2, 1.0f));
  EXPECT_EQ(h.rec.samples.size(), 2u);
  EXPECT_EQ(h.counters().unknown, 0u);
  h.feed(hand(3, 1.0f));
  h.feed(hand(0, 1.0f));
  EXPECT_EQ(h.counters().unknown_by_dialect[static_cast<std::size_t>(Dialect::osceleton2)], 2u);
  EXPECT_EQ(h.rec.samples.size(), 2u);
}

// ---- /curtain/set ---------------------------------------------------------------------

TEST(ControlAccounting, ASetTooLongToReadIsPassedOnAsTooLongNotCut) {
  InputDef def = raw_def();
  def.control.allow = {"127.0.0.1"};
  Harness h(def);
  // "0.5" then 2,000 spaces: cut to 1,024 bytes it would still read as 0.5.
  const std::string padded = "0.5" + std::string(2000, ' ');
  h.feed(osc([&](auto& p) {
    p << osc::BeginMessage("/curtain/set") << "pointer.force_scale" << padded.c_str() << osc::EndMessage;
  }));
  h.feed(osc([&](auto& p) {
    p << osc::BeginMessage("/curtain/set") << std::string(200, 'k').c_str() << "1" << osc::EndMessage;
  }));
  const std::string longest(1024, '7');
  h.feed(osc([&](auto& p) {
    p << osc::BeginMessage("/curtain/set") << "cloth.columns" << longest.c_str() << osc::EndMessage;
  }));
  ASSERT_EQ(h.rec.controls.size(), 3u);
  EXPECT_TRUE(h.rec.controls[0].too_long);
  EXPECT_EQ(h.rec.controls[0].text, "") << "nothing of the value is kept";
  EXPECT_EQ(h.rec.controls[0].key, "pointer.force_scale");
  EXPECT_TRUE(h.rec.controls[1].too_long);
  EXPECT_EQ(h.rec.controls[1].key.size(), ControlRequest::kMaxSetKeyBytes) << "for the log line";
  EXPECT_FALSE(h.rec.controls[2].too_long);
  EXPECT_EQ(h.rec.controls[2].text, longest);
}

// ---- Names from outside are cut ------------------------------------------------------

// The id part of every source key the recorder saw enter ("dialect:address:port:ID:joint").
std::vector<std::string> entered_ids(const DecodeRecorder& rec) {
  std::vector<std::string> ids;
  for (const SourceEvent& e : rec.events) {
    if (!e.entered) continue;
    // dialect:address:port:user[:joint]: the user is the fourth part.
    std::size_t at = 0;
    for (int part = 0; part < 3; ++part) at = e.id.find(':', at) + 1;
    const std::size_t end = e.id.find(':', at);
    ids.push_back(e.id.substr(at, end == std::string::npos ? std::string::npos : end - at));
  }
  return ids;
}

TEST(NameAccounting, AnIdCapturedFromACustomAddressIsCutLikeEveryOtherId) {
  InputDef def = raw_def();
  CustomMappingDef hands;
  hands.name = "hands";
  hands.address = "/hand/{id}/{joint}";
  hands.types = "ff";
  hands.end_address = "/gone/{id}";
  def.custom = {hands};
  Harness h(def);
  const std::string long_id(100, 'a'), other(std::string(64, 'a') + "b");
  h.feed(osc([&](auto& p) {
    p << osc::BeginMessage(("/hand/" + long_id + "/right").c_str()) << 0.5f << 0.5f << osc::EndMessage;
  }));
  h.feed(osc([&](auto& p) {
    p << osc::BeginMessage(("/hand/" + other + "/right").c_str()) << 0.5f << 0.5f << osc::EndMessage;
  }));
  EXPECT_EQ(entered_ids(h.rec), std::vector<std::string>{std::string(64, 'a')})
      << "cut to 64 bytes, the two are one source, as two /curtain/pointer ids are";
  EXPECT_EQ(h.rec.samples.size(), 2u);
  // The end message's {id} is cut the same way, so it ends that source.
  h.feed(osc([&](auto& p) { p << osc::BeginMessage(("/gone/" + long_id).c_str()) << osc::EndMessage; }), 1);
  EXPECT_EQ(h.input.source_counters().active, 0u);
  // A joint from the address is cut too.
  h.feed(
      osc([&](auto& p) { p << osc::BeginMessage(("/hand/1/" + long_id).c_str()) << 0.5f << 0.5f << osc::EndMessage; }),
      2);
  ASSERT_FALSE(h.rec.events.empty());
  EXPECT_EQ(h.rec.events.back().id.substr(h.rec.events.back().id.rfind(':') + 1), std::string(64, 'a'));
}

// A source without a joint (/curtain/pointer) is named up to its id: its enter and leave
// events carry the same id, ending in the pointer's own, not in an empty joint's ':'.
TEST(NameAccounting, APointerWithoutAJointIsNamedByItsIdInItsEnterAndLeave) {
  Harness h;
  h.feed(osc([](auto& p) { p << osc::BeginMessage("/curtain/pointer") << "hand" << 0.5f << 0.5f << osc::EndMessage; }));
  h.input.expire(60'000'000'000);
  ASSERT_EQ(h.rec.events.size(), 2u);
  EXPECT_TRUE(h.rec.events[0].entered);
  EXPECT_FALSE(h.rec.events[1].entered);
  for (const SourceEvent& e : h.rec.events) {
    EXPECT_EQ(e.id, "pointer:127.0.0.1:40000:hand") << (e.entered ? "enter" : "leave");
  }
}

TEST(NameAccounting, EveryIdFromOutsideIsCutToSixtyFourBytes) {
  Harness h;
  const std::string long_id(5000, 'b');
  h.feed(osc([&](auto& p) {
    p << osc::BeginMessage(("/bodies/" + long_id + "/joints/HandRight").c_str()) << 0.1f << 0.2f << 1.5f
      << osc::EndMessage;
  }));
  h.feed(osc([&](auto& p) {
    p << osc::BeginMessage("/curtain/pointer") << long_id.c_str() << 0.5f << 0.5f << osc::EndMessage;
  }));
  h.feed(osc([&](auto& p) {
    p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio2/frm") << osc::int32{1} << osc::TimeTag(0)
      << osc::int32{0} << long_id.c_str() << osc::EndMessage;
    ptr(p, 1, 0.5f);
    alv(p, 1);
    p << osc::EndBundle;
  }));
  const std::vector<std::string> ids = entered_ids(h.rec);
  ASSERT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids[0], std::string(64, 'b')) << "a KinectV2-OSC body id";
  EXPECT_EQ(ids[1], std::string(64, 'b')) << "a /curtain/pointer id";
  EXPECT_EQ(ids[2], std::string(64, 'b') + "#1") << "a TUIO 2.0 source name, then the session id";
}

}  // namespace
}  // namespace curtain::input
