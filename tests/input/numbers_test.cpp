// Numbers as sent (src/osc_message.hpp): every number curtain reads takes i, f, d and h,
// and T or F where it is on or off; an integer field takes an integral float or double and
// refuses what it cannot hold. Each form through the decode entry, built with oscpack.
// Also: how a loose number is resolved where two dialects share /joint, what a bundle's
// time tag does, and a TUIO cursor held still.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "curtain/input/osc_decoder.hpp"
#include "tests/input/decode_recorder.hpp"

namespace curtain::input {
namespace {

using Bytes = std::vector<std::uint8_t>;

const Sender kFrom{0x7f000001, 50000, 12345};

// One argument: a string, a number written with the given type letter, or T/F.
struct Num {
  char tag;
  double value;
};
using Arg = std::variant<std::string, Num, bool>;

void put(osc::OutboundPacketStream& p, const Arg& a) {
  if (const auto* s = std::get_if<std::string>(&a)) {
    p << s->c_str();
  } else if (const auto* b = std::get_if<bool>(&a)) {
    p << *b;
  } else {
    const Num n = std::get<Num>(a);
    switch (n.tag) {
      case 'i':
        p << static_cast<osc::int32>(n.value);
        break;
      case 'h':
        p << static_cast<osc::int64>(n.value);
        break;
      case 'f':
        p << static_cast<float>(n.value);
        break;
      default:
        p << n.value;
        break;
    }
  }
}

Bytes message(const std::string& address, const std::vector<Arg>& args) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage(address.c_str());
    for (const Arg& a : args) put(p, a);
    p << osc::EndMessage;
  });
}

Bytes bundle(const std::vector<std::pair<std::string, std::vector<Arg>>>& messages, std::uint64_t timetag = 1) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundle(timetag);
    for (const auto& [address, args] : messages) {
      p << osc::BeginMessage(address.c_str());
      for (const Arg& a : args) put(p, a);
      p << osc::EndMessage;
    }
    p << osc::EndBundle;
  });
}

InputDef raw_def() {
  InputDef d;
  for (auto& m : d.mappings) {
    m.filter_min_cutoff_hz = 0.0f;
    m.dead_zone_px = 0.0f;
  }
  return d;
}

struct Harness {
  explicit Harness(const InputDef& def = raw_def())
      : input(def, TrackerContext{640.0f, 480.0f, 1.0f, 500'000'000}, rec, rec) {}
  void feed(const Bytes& b, std::int64_t t = 0) {
    ASSERT_EQ(input.decode(b.data(), b.size(), kFrom, t), DatagramOutcome::decoded);
  }
  std::uint64_t seen(Dialect d) const { return input.source_counters().by_dialect[static_cast<std::size_t>(d)]; }
  std::uint64_t wrong(Dialect d) const { return input.counters().unknown_by_dialect[static_cast<std::size_t>(d)]; }
  DecodeRecorder rec;
  OscDecoder input;
};

// ---- every dialect's numbers in each type ------------------------------------------

struct Form {
  const char* name;
  Dialect dialect;
  std::vector<Bytes> (*build)(char tag);
};

Num n(char tag, double v) { return Num{tag, v}; }

// Integral values, so that 'i' and 'h' can carry them too; each lands inside the world.
const std::vector<Form>& forms() {
  static const std::vector<Form> all = {
      {"synapse", Dialect::synapse,
       [](char t) {
         return std::vector<Bytes>{message("/righthand_pos_screen", {n(t, 320), n(t, 240), n(t, 1500)})};
       }},
      {"osceleton", Dialect::osceleton,
       [](char t) {
         return std::vector<Bytes>{message("/joint", {std::string("r_hand"), n(t, 1), n(t, 1), n(t, 0), n(t, 1)})};
       }},
      {"osceleton_k", Dialect::osceleton,
       [](char t) {
         return std::vector<Bytes>{message("/joint", {std::string("r_hand"), n(t, 1), n(t, 0)})};
       }},
      {"osceleton_q", Dialect::osceleton,
       [](char t) {
         return std::vector<Bytes>{message("/joint/r_hand/1", {n(t, 1), n(t, 0), n(t, 1)})};
       }},
      {"nuitrack", Dialect::nuitrack,
       [](char t) {
         return std::vector<Bytes>{message("/joint", {n(t, 1), std::string("r_hand"), n(t, 1), n(t, 0), n(t, 2000)})};
       }},
      {"osceleton2", Dialect::osceleton2,
       [](char t) {
         return std::vector<Bytes>{message("/osceleton2/joint", {std::string("r_hand"), n(t, 0), n(t, 1), n(t, 100),
                                                                 n(t, -100), n(t, 2000), n(t, 1), n(t, 12345)})};
       }},
      {"kinectv2", Dialect::kinectv2,
       [](char t) {
         return std::vector<Bytes>{message("/bodies/7/joints/HandRight", {n(t, 0), n(t, 0), n(t, 2)})};
       }},
      {"azure", Dialect::azure,
       [](char t) {
         return std::vector<Bytes>{message("/bodies/0/joints/15", {n(t, 100), n(t, 100), n(t, 2000)})};
       }},
      {"tuio", Dialect::tuio,
       [](char t) {
         return std::vector<Bytes>{
             bundle({{"/tuio/2Dcur", {std::string("alive"), n(t, 3)}},
                     {"/tuio/2Dcur", {std::string("set"), n(t, 3), n(t, 1), n(t, 0), n(t, 0), n(t, 0), n(t, 0)}},
                     {"/tuio/2Dcur", {std::string("fseq"), n(t, 10)}}})};
       }},
      {"tuio_2dobj", Dialect::tuio,
       [](char t) {
         return std::vector<Bytes>{bundle({{"/tuio/2Dobj", {std::string("alive"), n(t, 4)}},
                                           {"/tuio/2Dobj",
                                            {std::string("set"), n(t, 4), n(t, 9), n(t, 1), n(t, 1), n(t, 0), n(t, 0),
                                             n(t, 0), n(t, 0), n(t, 0), n(t, 0)}},
                                           {"/tuio/2Dobj", {std::string("fseq"), n(t, 10)}}})};
       }},
      {"tuio2", Dialect::tuio2,
       [](char t) {
         return std::vector<Bytes>{osc([&](osc::OutboundPacketStream& p) {
           p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio2/frm");
           put(p, n(t, 5));
           p << osc::TimeTag(1);
           put(p, n(t, 640 << 16 | 480));
           p << "source" << osc::EndMessage << osc::BeginMessage("/tuio2/ptr");
           for (double v : {6.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0}) put(p, n(t, v));
           p << osc::EndMessage << osc::BeginMessage("/tuio2/alv");
           put(p, n(t, 6));
           p << osc::EndMessage << osc::EndBundle;
         })};
       }},
      {"mediapipe", Dialect::mediapipe,
       [](char t) {
         std::vector<Arg> args{n(t, 1)};
         for (int k = 0; k < 21 * 4; ++k) args.push_back(n(t, 1));
         return std::vector<Bytes>{message("/mediapipe/hands", args)};
       }},
      {"ofxsynapse", Dialect::ofxsynapse,
       [](char t) {
         return std::vector<Bytes>{message("/joint", {std::string("rightHand"), n(t, 320), n(t, 240)})};
       }},
      {"kinect2osc", Dialect::kinect2osc,
       [](char t) {
         return std::vector<Bytes>{message("/count", {n(t, 1)}), message("/centroid/0", {n(t, 1), n(t, 1)})};
       }},
      {"nimate", Dialect::nimate,
       [](char t) {
         return std::vector<Bytes>{message("/Right_Hand", {n(t, 0), n(t, 0), n(t, 2)})};
       }},
      {"pointer", Dialect::pointer,
       [](char t) {
         return std::vector<Bytes>{message("/curtain/pointer", {std::string("a"), n(t, 0), n(t, 1), n(t, 2)})};
       }},
  };
  return all;
}

class NumbersAsSent : public ::testing::TestWithParam<char> {};

TEST_P(NumbersAsSent, EveryDialectReadsItsNumbersInThisType) {
  for (const Form& f : forms()) {
    Harness h;
    for (const Bytes& b : f.build(GetParam())) h.feed(b);
    EXPECT_EQ(h.seen(f.dialect), 1u) << f.name;
    EXPECT_EQ(h.input.counters().unknown, 0u) << f.name << ": " << (h.rec.forms.empty() ? "" : h.rec.forms[0]);
    EXPECT_EQ(h.input.counters().invalid_coordinates, 0u) << f.name;
    EXPECT_FALSE(h.rec.samples.empty()) << f.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Tags, NumbersAsSent, ::testing::Values('i', 'f', 'd', 'h'),
                         [](const auto& tag) { return std::string(1, tag.param); });

TEST(NumbersAsSentDecode, EachTypeGivesTheSamePosition) {
  std::vector<float> xs;
  for (char t : {'i', 'f', 'd', 'h'}) {
    Harness h;
    h.feed(message("/curtain/pointer", {std::string("a"), n(t, 0), n(t, 1)}));
    ASSERT_EQ(h.rec.samples.size(), 1u) << t;
    EXPECT_FLOAT_EQ(h.rec.samples[0].x, 0.0f) << t << ": x = 0 is the image's edge, not a lost joint";
    EXPECT_FLOAT_EQ(h.rec.samples[0].y, 480.0f) << t;
  }
  // A fraction in each type that holds one.
  for (char t : {'f', 'd'}) {
    Harness h;
    h.feed(message("/curtain/pointer", {std::string("a"), n(t, 0.25), n(t, 0.5), n(t, 1)}));
    ASSERT_EQ(h.rec.samples.size(), 1u) << t;
    EXPECT_FLOAT_EQ(h.rec.samples[0].x, 160.0f) << t;
    EXPECT_EQ(h.rec.samples[0].action, sim::PointerAction::influence) << t << ": the action as a float";
  }
}

TEST(NumbersAsSentDecode, AnIntegerFieldRefusesWhatItCannotHold) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Harness h;
  // A fractional action, user id and session id; an int64 past int32; a NaN id.
  h.feed(message("/curtain/pointer", {std::string("a"), n('f', 0.5), n('f', 0.5), n('f', 1.5)}));
  h.feed(message("/joint", {std::string("r_hand"), n('f', 1.5), n('f', 0.5), n('f', 0.5), n('f', 1)}));
  h.feed(message("/joint", {std::string("r_hand"), n('h', 4294967296.0), n('f', 0.5), n('f', 0.5), n('f', 1)}));
  h.feed(message("/joint", {std::string("r_hand"), n('d', nan), n('f', 0.5), n('f', 0.5), n('f', 1)}));
  h.feed(bundle(
      {{"/tuio/2Dcur", {std::string("alive"), n('d', 3.5)}},
       {"/tuio/2Dcur", {std::string("set"), n('d', 3.5), n('f', 0.5), n('f', 0.5), n('f', 0), n('f', 0), n('f', 0)}},
       {"/tuio/2Dcur", {std::string("fseq"), n('d', inf)}}}));
  EXPECT_TRUE(h.rec.samples.empty());
  EXPECT_EQ(h.wrong(Dialect::pointer), 1u);
  EXPECT_EQ(h.wrong(Dialect::osceleton), 3u);
  EXPECT_EQ(h.wrong(Dialect::tuio), 3u);
  EXPECT_EQ(h.input.counters().unknown, 7u);
  // A non-finite coordinate in any type is counted where it always was.
  h.feed(message("/curtain/pointer", {std::string("b"), n('d', inf), n('d', 0.5)}));
  h.feed(message("/curtain/pointer", {std::string("b"), n('d', 1e300), n('d', 0.5)}));  // past float: inf
  EXPECT_EQ(h.input.counters().invalid_coordinates, 2u);
  EXPECT_TRUE(h.rec.samples.empty());
}

TEST(NumbersAsSentDecode, OsceletonTwoHandsOnlyReadsAnyNumberType) {
  InputDef def = raw_def();
  def.mappings[static_cast<std::size_t>(Dialect::osceleton2)].joints = {"hand_right"};
  for (char t : {'i', 'f', 'd', 'h'}) {
    Harness h(def);
    h.feed(message("/osceleton2/hand", {n(t, 0), n(t, 1), n(t, 2), n(t, 100), n(t, -100), n(t, 2000), n(t, 1), n(t, 2),
                                        n(t, 1), n(t, 12345)}));
    EXPECT_EQ(h.seen(Dialect::osceleton2), 1u) << t;
  }
}

TEST(NumbersAsSentDecode, OnAndOffTakeTFAndNumbers) {
  Harness h;
  const std::vector<std::pair<Arg, int>> cases = {{true, 1},      {false, 0},     {n('i', 0), 0}, {n('i', 3), 1},
                                                  {n('f', 0), 0}, {n('f', 1), 1}, {n('d', 1), 1}, {n('h', 0), 0}};
  for (const auto& [arg, on] : cases) h.feed(message("/curtain/gravity", {arg}));
  ASSERT_EQ(h.rec.controls.size(), cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) {
    EXPECT_EQ(h.rec.controls[k].kind, ControlRequest::Kind::gravity);
    EXPECT_EQ(h.rec.controls[k].value, cases[k].second) << k;
  }
  // Synapse's tracking flag is on/off too.
  h.feed(message("/righthand_pos_screen", {n('f', 320), n('f', 240), n('f', 1500)}));
  h.feed(message("/tracking_skeleton", {false}));
  EXPECT_EQ(h.input.source_counters().active, 0u);
  // A string is not on/off; NaN is neither.
  h.feed(message("/curtain/gravity", {std::string("on")}));
  h.feed(message("/curtain/gravity", {n('d', std::numeric_limits<double>::quiet_NaN())}));
  EXPECT_EQ(h.rec.controls.size(), cases.size());
  EXPECT_EQ(h.input.counters().unknown_control, 2u);
  EXPECT_EQ(h.input.counters().unknown, 2u);
}

// Negative numbers keep their sign in each type; infinities and NaN become the words a
// TOML file spells them with, so the schema refuses them as it would in a file.
TEST(NumbersAsSentDecode, SetWritesNegativesAndNonFiniteNumbersAsAFileWould) {
  Harness h;
  constexpr double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<Arg, std::string>> cases = {{n('i', -7), "-7"},
                                                          {n('h', -1099511627776.0), "-1099511627776"},
                                                          {n('f', -2.5), "-2.5"},
                                                          {n('d', -0.125), "-0.125"},
                                                          {n('f', inf), "inf"},
                                                          {n('d', -inf), "-inf"},
                                                          {n('f', std::numeric_limits<double>::quiet_NaN()), "nan"},
                                                          {n('d', 1e15), "1000000000000000"}};
  for (const auto& [arg, text] : cases) h.feed(message("/curtain/set", {std::string("sim.gravity"), arg}));
  ASSERT_EQ(h.rec.controls.size(), cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) EXPECT_EQ(h.rec.controls[k].text, cases[k].second) << k;
}

TEST(NumbersAsSentDecode, SetTakesAStringANumberOrABooleanAsAFileWouldHoldIt) {
  Harness h;
  const std::vector<std::pair<Arg, std::string>> cases = {
      {std::string("5"), "5"}, {n('i', 5), "5"},          {n('f', 5), "5"},           {n('d', 5), "5"},
      {n('h', 5), "5"},        {n('f', 0.1), "0.1"},      {n('d', 0.1), "0.1"},       {true, "true"},
      {false, "false"},        {n('d', 1e300), "1e+300"}, {std::string("top"), "top"}};
  for (const auto& [arg, text] : cases) h.feed(message("/curtain/set", {std::string("sim.iterations"), arg}));
  ASSERT_EQ(h.rec.controls.size(), cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) {
    EXPECT_EQ(h.rec.controls[k].kind, ControlRequest::Kind::set);
    EXPECT_EQ(h.rec.controls[k].key, "sim.iterations");
    EXPECT_EQ(h.rec.controls[k].text, cases[k].second) << k;
  }
  h.feed(message("/curtain/set", {std::string("sim.iterations")}));
  h.feed(message("/curtain/set", {n('i', 1), n('i', 5)}));
  EXPECT_EQ(h.input.counters().unknown_control, 2u);
}

// A whole float or double is written as an integer while every integer is exact (up to
// 2^53); past that, and for a fraction, in its shortest exact form in its own type.
TEST(NumbersAsSentDecode, SetWritesWholeNumbersAsIntegersUpToTwoToTheFiftyThree) {
  Harness h;
  const std::vector<std::pair<Arg, std::string>> cases = {{n('d', 9007199254740992.0), "9007199254740992"},
                                                          {n('d', -9007199254740992.0), "-9007199254740992"},
                                                          {n('d', 1e20), "1e+20"},
                                                          {n('f', 3e38), "3e+38"},
                                                          {n('d', -0.0), "0"},
                                                          {n('f', 16777216.0), "16777216"},
                                                          {n('h', 4611686018427387904.0), "4611686018427387904"},
                                                          {n('d', 2.5e-8), "2.5e-08"}};
  for (const auto& [arg, text] : cases) h.feed(message("/curtain/set", {std::string("sim.iterations"), arg}));
  ASSERT_EQ(h.rec.controls.size(), cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) EXPECT_EQ(h.rec.controls[k].text, cases[k].second) << k;
}

TEST(NumbersAsSentDecode, StatusTakesThePortToReplyTo) {
  Harness h;
  h.feed(message("/curtain/status", {}));
  h.feed(message("/curtain/status", {n('i', 9001)}));
  h.feed(message("/curtain/status", {n('f', 9002)}));
  h.feed(message("/curtain/status", {n('i', 70000)}));  // no such port
  h.feed(message("/curtain/status", {std::string("9003")}));
  ASSERT_EQ(h.rec.controls.size(), 3u);
  EXPECT_EQ(h.rec.controls[0].reply_port, 0);
  EXPECT_EQ(h.rec.controls[1].reply_port, 9001);
  EXPECT_EQ(h.rec.controls[2].reply_port, 9002);
  EXPECT_EQ(h.input.counters().unknown_control, 2u);
}

TEST(NumbersAsSentDecode, AWrongControlFormIsCountedAsControlAndNamesItsForm) {
  struct Seen final : SourceSink, ControlSink {
    std::vector<UnrecognisedMessage> all;  // their views are of the datagram: read at once
    std::vector<std::string> form_texts;
    bool sample(const sim::PointerSample&) override { return true; }
    void source_event(const SourceEvent&) override {}
    void control(const ControlRequest&) override {}
    void unrecognised(const UnrecognisedMessage& m) override {
      all.push_back(m);
      form_texts.emplace_back(m.form);
    }
  };
  Seen rec;
  OscDecoder input(raw_def(), TrackerContext{}, rec, rec);
  auto feed = [&](const Bytes& b) { input.decode(b.data(), b.size(), kFrom, 0); };
  feed(message("/curtain/pointer", {std::string("a"), std::string("x"), n('f', 1)}));
  feed(message("/curtain/reset", {n('i', 1)}));
  feed(message("/curtain/nothing", {}));
  feed(message("/no/dialect", {n('f', 1)}));
  ASSERT_EQ(rec.all.size(), 4u);
  EXPECT_EQ(counter_name(rec.all[0]), "osc.unknown_by_dialect.pointer");
  EXPECT_EQ(rec.form_texts[0], ",s id, x y [action]; x, y as i, f, d or h; action 0, 1 or 2");
  EXPECT_EQ(counter_name(rec.all[1]), "osc.unknown_by_dialect.control");
  EXPECT_EQ(rec.form_texts[1], "no arguments");
  EXPECT_EQ(counter_name(rec.all[2]), "osc.unknown_by_dialect.control");
  EXPECT_TRUE(rec.all[2].control);
  EXPECT_EQ(counter_name(rec.all[3]), "osc.unknown");
  EXPECT_TRUE(rec.form_texts[3].empty());
  EXPECT_EQ(input.counters().unknown_control, 2u);
  EXPECT_EQ(input.counters().unknown, 4u);
}

TEST(NumbersAsSentDecode, ACustomTableReadsAnyNumberTypeWhereItsTypesSayANumber) {
  InputDef def = raw_def();
  CustomMappingDef c;
  c.name = "hands";
  c.address = "/hand";
  c.types = "iff";  // what Max sends: an int id, float x and y
  c.id_arg = 0;
  c.x_arg = 1;
  c.y_arg = 2;
  def.custom.push_back(c);
  Harness h(def);
  h.feed(message("/hand", {n('i', 1), n('f', 0.5), n('f', 0.5)}));
  h.feed(message("/hand", {n('f', 2), n('d', 0.5), n('h', 1)}));           // osc.js and friends
  h.feed(message("/hand", {n('f', 2.5), n('f', 0.5), n('f', 0.5)}));       // a fractional id names no one
  h.feed(message("/hand", {std::string("1"), n('f', 0.5), n('f', 0.5)}));  // a string where "i" is declared
  EXPECT_EQ(h.seen(Dialect::custom), 2u);
  EXPECT_EQ(h.wrong(Dialect::custom), 2u);
  ASSERT_GE(h.rec.events.size(), 2u);
  EXPECT_EQ(h.rec.events[1].id, "custom.hands:127.0.0.1:50000:2") << "an id without a joint ends at the user";
}

// ---- /joint: four bridges, one address ------------------------------------------------
// A loose number is resolved by the string's place and the count of numbers, never by a
// number's type (docs/bridges.md, "Numbers as sent").

TEST(SharedAddress, JointIsResolvedByWhereTheStringIsAndHowManyNumbersFollow) {
  Harness h;
  h.feed(message("/joint", {std::string("r_hand"), n('f', 2), n('f', 0.5), n('f', 0.5), n('f', 1)}));     // ,sffff
  h.feed(message("/joint", {n('f', 3), std::string("r_hand"), n('f', 0.5), n('f', 0.5), n('i', 2000)}));  // ,fsffi
  h.feed(message("/joint", {std::string("rightHand"), n('i', 320), n('i', 240)}));  // ,sii camel case
  h.feed(message("/joint", {std::string("r_hand"), n('i', 1), n('i', 0)}));         // ,sii lower case: -k
  EXPECT_EQ(h.seen(Dialect::osceleton), 2u);
  EXPECT_EQ(h.seen(Dialect::nuitrack), 1u);
  EXPECT_EQ(h.seen(Dialect::ofxsynapse), 1u);
  ASSERT_EQ(h.rec.events.size(), 4u);
  EXPECT_EQ(h.rec.events[0].id, "osceleton:127.0.0.1:50000:2:r_hand") << "the integral float is the user";
  EXPECT_EQ(h.rec.events[1].id, "nuitrack:127.0.0.1:50000:3:r_hand");
  // A fractional user fits no bridge: OSCeleton's wrong form, as any other /joint.
  h.feed(message("/joint", {std::string("r_hand"), n('f', 2.5), n('f', 0.5), n('f', 0.5), n('f', 1)}));
  EXPECT_EQ(h.wrong(Dialect::osceleton), 1u);
  EXPECT_EQ(h.input.counters().unknown, 1u);
}

// ---- a bundle's time tag ---------------------------------------------------------------

TEST(TimeTags, EveryBundleActsWhenItArrivesWhateverItsTimeTag) {
  // Immediate (1), long past (1900 + 1 s), and an hour past the arrival's NTP time: each
  // bundle's messages take effect at the datagram's arrival, none is held or dropped.
  const std::uint64_t immediate = 1, past = std::uint64_t{1} << 32, far_future = 0xfffffff000000000ull;
  const std::int64_t arrival[] = {1'000'000'000, 2'000'000'000, 3'000'000'000};
  Harness h;
  int k = 0;
  for (const std::uint64_t tag : {immediate, past, far_future}) {
    h.feed(bundle({{"/curtain/pointer", {std::string("a"), n('f', 0.5), n('f', 0.5)}}, {"/curtain/reset", {}}}, tag),
           arrival[k++]);
  }
  ASSERT_EQ(h.rec.samples.size(), 3u);
  ASSERT_EQ(h.rec.controls.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(h.rec.samples[i].time_ns, arrival[i]);
    EXPECT_EQ(h.rec.controls[i].time_ns, arrival[i]);
  }
  EXPECT_EQ(h.input.counters().bundles, 3u);
}

// ---- a TUIO cursor held still ------------------------------------------------------------
// TuioServer sends a set only for what moved, and nothing at all while nothing moves; its
// TuioClient keeps a cursor until an alive list leaves it out (mkalten/TUIO11_CPP
// TUIO/TuioServer.cpp commitFrame, TUIO/TuioClient.cpp ProcessMessage).

Bytes cursor_frame(const std::vector<int>& alive, const std::vector<std::pair<int, float>>& sets, int fseq) {
  std::vector<std::pair<std::string, std::vector<Arg>>> m;
  std::vector<Arg> list{std::string("alive")};
  for (int id : alive) list.push_back(n('i', id));
  m.push_back({"/tuio/2Dcur", list});
  for (const auto& [id, x] : sets) {
    m.push_back(
        {"/tuio/2Dcur", {std::string("set"), n('i', id), n('f', x), n('f', 0.5), n('f', 0), n('f', 0), n('f', 0)}});
  }
  m.push_back({"/tuio/2Dcur", {std::string("fseq"), n('i', fseq)}});
  return bundle(m);
}

std::size_t count_events(const DecodeRecorder& rec, bool entered) {
  std::size_t k = 0;
  for (const SourceEvent& e : rec.events) k += e.entered == entered ? 1 : 0;
  return k;
}

TEST(HeldCursor, FiveFingersHeldTwelveSecondsEnterOnceAndNeverLeave) {
  Harness h;
  constexpr std::int64_t kFrame = 33'333'333;
  // Five fingers land, one a frame, then hold still: TuioServer sends nothing more.
  std::vector<int> alive;
  for (int k = 1; k <= 5; ++k) {
    alive.push_back(k);
    h.feed(cursor_frame(alive, {{k, 0.1f * static_cast<float>(k)}}, k), k * kFrame);
  }
  for (std::int64_t t = 6 * kFrame; t <= 12'000'000'000; t += 500'000'000) h.input.expire(t);
  EXPECT_EQ(h.input.source_counters().active, 5u);
  EXPECT_EQ(count_events(h.rec, true), 5u);
  EXPECT_EQ(count_events(h.rec, false), 0u) << "no spurious leave";
  // They lift: the alive list is empty.
  h.feed(cursor_frame({}, {}, 6), 12'100'000'000);
  EXPECT_EQ(count_events(h.rec, false), 5u);
  EXPECT_EQ(h.input.source_counters().appearances, 5u);
}

TEST(HeldCursor, ACursorTheAliveListsNameStaysPastTheBackstopWhileAnotherMoves) {
  InputDef def = raw_def();
  def.mappings[static_cast<std::size_t>(Dialect::tuio)].timeout_ns = 1'000'000'000;  // a short backstop
  Harness h(def);
  constexpr std::int64_t kFrame = 33'333'333;
  h.feed(cursor_frame({1, 2}, {{1, 0.2f}, {2, 0.3f}}, 1), 0);
  // For 5 s finger 2 moves, finger 1 is held: every list names 1, no set does.
  int fseq = 2;
  std::int64_t t = kFrame;
  for (; t < 5'000'000'000; t += kFrame) {
    h.feed(cursor_frame({1, 2}, {{2, 0.3f + 0.0001f * static_cast<float>(fseq)}}, fseq++), t);
    h.input.expire(t);
  }
  EXPECT_EQ(h.input.source_counters().active, 2u);
  EXPECT_EQ(count_events(h.rec, false), 0u) << "the held finger stayed";
  // Its position went to the sim again once each half backstop, unmoved, so the sim's
  // timeout agrees with the tracker's.
  std::vector<sim::PointerSample> held;
  for (const sim::PointerSample& s : h.rec.samples) {
    if (s.source == h.rec.samples[0].source) held.push_back(s);
  }
  ASSERT_GE(held.size(), 9u);
  ASSERT_LE(held.size(), 11u);
  for (const sim::PointerSample& s : held) {
    EXPECT_FLOAT_EQ(s.x, held[0].x);
    EXPECT_EQ(s.kind, sim::SampleKind::move);
  }
  // The tracker dies: nothing more. The backstop ends both.
  h.input.expire(t + 1'000'000'000);
  EXPECT_EQ(h.input.source_counters().active, 0u);
  EXPECT_EQ(count_events(h.rec, false), 2u);
}

TEST(HeldCursor, TuioTwoHoldsAComponentTheAliveListNames) {
  InputDef def = raw_def();
  def.mappings[static_cast<std::size_t>(Dialect::tuio2)].timeout_ns = 1'000'000'000;
  Harness h(def);
  auto frame = [](std::uint32_t id, bool with_ptr) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio2/frm") << static_cast<osc::int32>(id)
        << osc::TimeTag(1) << osc::int32{0} << "src" << osc::EndMessage;
      if (with_ptr) {
        p << osc::BeginMessage("/tuio2/ptr") << osc::int32{7} << osc::int32{0} << osc::int32{0} << 0.5f << 0.5f << 0.0f
          << 0.0f << 0.0f << 0.0f << osc::EndMessage;
      }
      p << osc::BeginMessage("/tuio2/alv") << osc::int32{7} << osc::EndMessage << osc::EndBundle;
    });
  };
  h.feed(frame(1, true), 0);
  for (std::uint32_t k = 2; k < 100; ++k) {
    h.feed(frame(k, false), k * 50'000'000);
    h.input.expire(k * 50'000'000);
  }
  EXPECT_EQ(h.input.source_counters().active, 1u);
  EXPECT_EQ(count_events(h.rec, false), 0u);
}

}  // namespace
}  // namespace curtain::input
