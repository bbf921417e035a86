// The shipped [custom.<name>] examples (config/custom-*.toml), each loaded as a user loads
// it and fed the packets its bridge sends. Each bridge has a small emulator here, written
// from the bridge's own source or documentation (cited at the emulator): the test is
// that the file, not a hand-made InputDef, turns those packets into the right pointers.
// Also: the errors a broken [custom.<name>] table gives.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <oscpack/osc/OscOutboundPacketStream.h>

#include "curtain/config/load.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "tests/input/decode_recorder.hpp"

namespace curtain::input {
namespace {

using Bytes = std::vector<std::uint8_t>;

const std::string kConfigDir = std::string(CURTAIN_SOURCE_DIR) + "/config";
constexpr auto kCustom = static_cast<std::size_t>(Dialect::custom);
constexpr std::uint32_t kLocalhost = 0x7f000001;

// One shipped example, loaded with config::load as `curtain --config F` loads it, and an
// OscDecoder built from it the way the server builds its own (server/app/runtime/src/input_handoff.cpp).
class Example {
 public:
  explicit Example(const std::string& file) : Example(kConfigDir + "/" + file, nullptr) {}
  // A config file anywhere (a test's own).
  Example(const std::string& path, std::nullptr_t) : loaded_(config::load(path, {})) {
    ok_ = loaded_.ok();
    def_ = loaded_.config.input;
    // Raw mapping for exact positions: no filter, no dead zone. Everything else (address,
    // arguments, points, ranges, end message) is the file's.
    for (auto& c : def_.custom) {
      c.mapping.filter_min_cutoff_hz = 0.0f;
      c.mapping.dead_zone_px = 0.0f;
    }
    const auto& sim = loaded_.config.sim;
    input_ = std::make_unique<OscDecoder>(
        def_, TrackerContext{sim.world.width, sim.world.height, sim.pointer.force_scale, sim.pointer.timeout_ns}, rec,
        rec);
  }
  bool ok() const { return ok_; }
  std::string first_error() const { return loaded_.errors.empty() ? "" : loaded_.errors.front().str(); }
  const config::Config& config() const { return loaded_.config; }
  // A sender on the first port the file listens on, as the bridge would reach it.
  Sender sender(std::uint16_t port = 50000) const {
    return Sender{kLocalhost, port, static_cast<std::uint16_t>(def_.osc.ports.empty() ? 0 : def_.osc.ports.front())};
  }
  DatagramOutcome feed(const Bytes& b, std::int64_t t, const Sender& from) {
    return input_->decode(b.data(), b.size(), from, t);
  }
  OscDecoder& input() { return *input_; }
  float width() const { return loaded_.config.sim.world.width; }
  float height() const { return loaded_.config.sim.world.height; }
  std::int64_t timeout_ns() const { return loaded_.config.sim.pointer.timeout_ns; }

  DecodeRecorder rec;

 private:
  config::LoadResult loaded_;
  bool ok_ = false;
  InputDef def_;
  std::unique_ptr<OscDecoder> input_;
};

// ---------------------------------------------------------------------------------------
// MediaPipe2Osc (tommymitch/mediapipe2osc), config/custom-mediapipe-hands.toml.
// Emulates mediapipe/examples/desktop/demo_run_graph_main.cc: for each hand, one bare
// message addressed /left or /right (handedness index 0 or 1) carrying addFloat32(x),
// addFloat32(y), addFloat32(z) for each of the 21 landmarks in order, x and y in 0..1 of
// the camera image (its README, "OSC Dictionary"), sent to 127.0.0.1:8000.
using Landmarks = std::array<std::array<float, 3>, 21>;

Bytes mediapipe2osc_hand(const char* side, const Landmarks& landmarks, std::size_t count = 21) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage(side);
    for (std::size_t i = 0; i < count; ++i) p << landmarks[i][0] << landmarks[i][1] << landmarks[i][2];
    p << osc::EndMessage;
  });
}

// A plausible hand: the wrist at (wx, wy), the other landmarks spread above it, landmark
// 8 (INDEX_FINGER_TIP) at (tx, ty); z relative to the wrist, small and signed.
Landmarks hand_with_index_tip(float wx, float wy, float tx, float ty) {
  Landmarks l{};
  for (std::size_t i = 0; i < l.size(); ++i) {
    l[i] = {wx + 0.004f * static_cast<float>(i), wy - 0.006f * static_cast<float>(i), -0.002f * static_cast<float>(i)};
  }
  l[0] = {wx, wy, 0.0f};
  l[8] = {tx, ty, -0.05f};
  return l;
}

TEST(CustomExamples, MediaPipe2OscHandsPushWithTheirIndexFingertips) {
  Example ex("custom-mediapipe-hands.toml");
  ASSERT_TRUE(ex.ok()) << ex.first_error();
  ASSERT_EQ(ex.config().input.custom.size(), 1u);
  EXPECT_EQ(ex.config().input.osc.ports, (std::vector<int>{8000}));  // the port the bridge hard-codes
  const Sender from = ex.sender();

  EXPECT_EQ(ex.feed(mediapipe2osc_hand("/left", hand_with_index_tip(0.3f, 0.8f, 0.25f, 0.5f)), 0, from),
            DatagramOutcome::decoded);
  EXPECT_EQ(ex.feed(mediapipe2osc_hand("/right", hand_with_index_tip(0.7f, 0.7f, 0.75f, 0.2f)), 1000, from),
            DatagramOutcome::decoded);
  // One pointer per hand, from landmark 8 only: x and y are 0..1 of the image onto the box.
  ASSERT_EQ(ex.rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(ex.rec.samples[0].x, 0.25f * ex.width());
  EXPECT_FLOAT_EQ(ex.rec.samples[0].y, 0.5f * ex.height());
  EXPECT_FLOAT_EQ(ex.rec.samples[1].x, 0.75f * ex.width());
  EXPECT_FLOAT_EQ(ex.rec.samples[1].y, 0.2f * ex.height());
  ASSERT_EQ(ex.rec.events.size(), 2u);
  EXPECT_EQ(ex.rec.events[0].id, "custom.mediapipe2osc:127.0.0.1:50000:left:index_finger_tip");
  EXPECT_EQ(ex.rec.events[1].id, "custom.mediapipe2osc:127.0.0.1:50000:right:index_finger_tip");

  // A later frame moves the same two sources.
  ex.feed(mediapipe2osc_hand("/left", hand_with_index_tip(0.3f, 0.8f, 0.3f, 0.5f)), 33'000'000, from);
  ex.feed(mediapipe2osc_hand("/right", hand_with_index_tip(0.7f, 0.7f, 0.7f, 0.25f)), 33'001'000, from);
  ASSERT_EQ(ex.rec.samples.size(), 4u);
  EXPECT_FLOAT_EQ(ex.rec.samples[2].x, 0.3f * ex.width());
  const auto sources = ex.input().source_counters();
  EXPECT_EQ(sources.by_dialect[kCustom], 2u);
  EXPECT_EQ(sources.active_by_dialect[kCustom], 2u);
  EXPECT_EQ(ex.input().counters().unknown, 0u);
  EXPECT_EQ(ex.input().counters().malformed, 0u);

  // The bridge sends nothing for a lost hand: both end after pointer.timeout_ms (the
  // sim times its pointers out by itself; the tracker says they left).
  ex.input().expire(33'001'000 + ex.timeout_ns() + 1);
  EXPECT_EQ(ex.input().source_counters().active_by_dialect[kCustom], 0u);
  ASSERT_EQ(ex.rec.events.size(), 4u);
  EXPECT_FALSE(ex.rec.events[2].entered);
  EXPECT_FALSE(ex.rec.events[3].entered);

  // A message with fewer landmarks (20 × 3 floats) is not this bridge's form.
  ex.feed(mediapipe2osc_hand("/left", hand_with_index_tip(0.3f, 0.8f, 0.3f, 0.5f), 20), 2'000'000'000, from);
  EXPECT_EQ(ex.input().counters().unknown_by_dialect[kCustom], 1u);
  EXPECT_EQ(ex.input().counters().unknown, 1u);
  EXPECT_EQ(ex.rec.samples.size(), 4u);
}

// "/{id}" matches every one-part address, but a custom table only takes the messages in
// its own form: a Synapse joint reaching this config (one part, ,fff) passes on to
// Synapse, and two-part addresses (TUIO) are not matched at all.
TEST(CustomExamples, MediaPipe2OscAddressLeavesOtherBridgesOnePartAddressesAlone) {
  Example ex("custom-mediapipe-hands.toml");
  ASSERT_TRUE(ex.ok()) << ex.first_error();
  ex.feed(osc([](auto& p) {
            p << osc::BeginMessage("/righthand_pos_screen") << 320.0f << 240.0f << 1500.0f << osc::EndMessage;
          }),
          0, ex.sender());
  EXPECT_EQ(ex.input().counters().unknown_by_dialect[kCustom], 0u);
  EXPECT_EQ(ex.input().source_counters().by_dialect[static_cast<std::size_t>(Dialect::synapse)], 1u);
  ex.feed(osc([](auto& p) {
            p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio/2Dcur") << "alive" << osc::int32{1}
              << osc::EndMessage << osc::BeginMessage("/tuio/2Dcur") << "set" << osc::int32{1} << 0.5f << 0.5f << 0.0f
              << 0.0f << 0.0f << osc::EndMessage << osc::BeginMessage("/tuio/2Dcur") << "fseq" << osc::int32{1}
              << osc::EndMessage << osc::EndBundle;
          }),
          1000, ex.sender(40000));
  EXPECT_EQ(ex.input().source_counters().by_dialect[static_cast<std::size_t>(Dialect::tuio)], 1u);
  // A one-part address nobody else has, in another form, is this table's wrong form.
  ex.feed(osc([](auto& p) { p << osc::BeginMessage("/left") << 1.0f << osc::EndMessage; }), 2000, ex.sender());
  EXPECT_EQ(ex.input().counters().unknown_by_dialect[kCustom], 1u);
  EXPECT_EQ(ex.input().counters().unknown, 1u);
}

// ---------------------------------------------------------------------------------------
// TouchDesigner's OSC Out CHOP, config/custom-touchdesigner.toml. Emulates the Data Format
// menu of https://docs.derivative.ca/OSC_Out_CHOP with Numeric Format = Float (32 bit):
//   Sample: "Sends the current sample in each channel": one message per channel, the
//     channel's name as address, its value as the one argument;
//   Transpose: "Sends the first sample in each channel transposed together into a single
//     multi-sample channel": one message with every channel's value. The page does not
//     name its address; the file (and this emulator) take the first channel's name.
Bytes td_sample(const char* channel, float value) {
  return osc([&](osc::OutboundPacketStream& p) { p << osc::BeginMessage(channel) << value << osc::EndMessage; });
}
Bytes td_transpose(const char* first_channel, const std::vector<float>& values) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage(first_channel);
    for (float v : values) p << v;
    p << osc::EndMessage;
  });
}
// Numeric Format = Double (64 bit).
Bytes td_transpose_double(const char* first_channel, const std::vector<double>& values) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage(first_channel);
    for (double v : values) p << v;
    p << osc::EndMessage;
  });
}

TEST(CustomExamples, TouchDesignerTransposedChannelsAreOneHandEach) {
  Example ex("custom-touchdesigner.toml");
  ASSERT_TRUE(ex.ok()) << ex.first_error();
  EXPECT_EQ(ex.config().input.osc.ports, (std::vector<int>{10000}));
  const Sender from = ex.sender();

  // Two OSC Out CHOPs, one per hand, channels hand<N>/tx and hand<N>/ty; y up.
  EXPECT_EQ(ex.feed(td_transpose("/hand1/tx", {0.5f, 0.75f}), 0, from), DatagramOutcome::decoded);
  EXPECT_EQ(ex.feed(td_transpose("/hand2/tx", {0.1f, 0.1f}), 1000, from), DatagramOutcome::decoded);
  ASSERT_EQ(ex.rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(ex.rec.samples[0].x, 0.5f * ex.width());
  EXPECT_FLOAT_EQ(ex.rec.samples[0].y, (1.0f - 0.75f) * ex.height());  // y = 1 is the top edge
  EXPECT_FLOAT_EQ(ex.rec.samples[1].x, 0.1f * ex.width());
  EXPECT_FLOAT_EQ(ex.rec.samples[1].y, (1.0f - 0.1f) * ex.height());
  ASSERT_EQ(ex.rec.events.size(), 2u);
  EXPECT_EQ(ex.rec.events[0].id, "custom.touchdesigner:127.0.0.1:50000:hand1");
  // Send Events Every Cook: the same values every frame keep the hand alive.
  for (int frame = 1; frame <= 30; ++frame) {
    ex.feed(td_transpose("/hand1/tx", {0.5f, 0.75f}), frame * 16'666'667LL, from);
  }
  ex.input().expire(30 * 16'666'667LL + ex.timeout_ns() / 2);
  EXPECT_EQ(ex.input().source_counters().active_by_dialect[kCustom], 1u) << "hand1 streamed on; hand2 fell silent";
  const auto sources = ex.input().source_counters();
  EXPECT_EQ(sources.by_dialect[kCustom], 2u);
  EXPECT_EQ(ex.input().counters().unknown, 0u);
  EXPECT_EQ(ex.input().counters().malformed, 0u);

  // Data Format = Sample (x and y in separate one-float messages) cannot be read: the
  // tx message has the mapping's address but not its form; ty is nobody's address.
  ex.feed(td_sample("/hand1/tx", 0.5f), 1'000'000'000, from);
  ex.feed(td_sample("/hand1/ty", 0.75f), 1'000'001'000, from);
  EXPECT_EQ(ex.input().counters().unknown_by_dialect[kCustom], 1u);
  EXPECT_EQ(ex.input().counters().unknown, 2u);
  // Numeric Format = Double sends ,dd: numbers as sent, the "ff" the file asks for reads
  // any number, so the hand goes on.
  const std::size_t before = ex.rec.samples.size();
  ex.feed(td_transpose_double("/hand1/tx", {0.5, 0.75}), 1'000'002'000, from);
  EXPECT_EQ(ex.input().counters().unknown_by_dialect[kCustom], 1u);
  EXPECT_EQ(ex.rec.samples.size(), before + 1);
}

// ---------------------------------------------------------------------------------------
// Max's [udpsend], config/custom-max.toml. Emulates what the file assumes udpsend sends
// for a Max message (https://docs.cycling74.com/reference/udpsend): the first word as the
// address, the other atoms as arguments with the type Max holds them in, an int as 'i' and
// a float as 'f'. The patch sends [/hand <id> <x> <y>( per hand and [/hand/off <id>(.
Bytes max_hand(std::int32_t id, float x, float y) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage("/hand") << osc::int32{id} << x << y << osc::EndMessage;
  });
}
Bytes max_hand_ints(std::int32_t id, std::int32_t x, std::int32_t y) {
  return osc([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage("/hand") << osc::int32{id} << osc::int32{x} << osc::int32{y} << osc::EndMessage;
  });
}
Bytes max_off(std::int32_t id) {
  return osc(
      [&](osc::OutboundPacketStream& p) { p << osc::BeginMessage("/hand/off") << osc::int32{id} << osc::EndMessage; });
}

TEST(CustomExamples, MaxUdpsendHandsMoveAndHandOffEndsOne) {
  Example ex("custom-max.toml");
  ASSERT_TRUE(ex.ok()) << ex.first_error();
  EXPECT_EQ(ex.config().input.osc.ports, (std::vector<int>{9000}));
  const Sender from = ex.sender();

  EXPECT_EQ(ex.feed(max_hand(1, 0.5f, 0.25f), 0, from), DatagramOutcome::decoded);
  EXPECT_EQ(ex.feed(max_hand(2, 0.25f, 0.75f), 1000, from), DatagramOutcome::decoded);
  ASSERT_EQ(ex.rec.samples.size(), 2u);
  EXPECT_FLOAT_EQ(ex.rec.samples[0].x, 0.5f * ex.width());
  EXPECT_FLOAT_EQ(ex.rec.samples[0].y, 0.25f * ex.height());
  EXPECT_FLOAT_EQ(ex.rec.samples[1].x, 0.25f * ex.width());
  EXPECT_FLOAT_EQ(ex.rec.samples[1].y, 0.75f * ex.height());
  ASSERT_EQ(ex.rec.events.size(), 2u);
  EXPECT_EQ(ex.rec.events[0].id, "custom.max:127.0.0.1:50000:1");
  EXPECT_EQ(ex.rec.events[1].id, "custom.max:127.0.0.1:50000:2");
  // Integer coordinates (typed without a decimal point) are numbers too.
  ex.feed(max_hand_ints(3, 1, 0), 2000, from);
  ASSERT_EQ(ex.rec.samples.size(), 3u);
  EXPECT_FLOAT_EQ(ex.rec.samples[2].x, ex.width());
  EXPECT_FLOAT_EQ(ex.rec.samples[2].y, 0.0f);
  EXPECT_EQ(ex.input().source_counters().by_dialect[kCustom], 3u);
  EXPECT_EQ(ex.input().counters().unknown, 0u);

  // /hand/off 1 ends hand 1 at once, and only it.
  ex.feed(max_off(1), 3000, from);
  ASSERT_EQ(ex.rec.samples.size(), 4u);
  EXPECT_EQ(ex.rec.samples[3].kind, sim::SampleKind::end);
  EXPECT_EQ(ex.rec.samples[3].source, ex.rec.samples[0].source);
  EXPECT_EQ(ex.input().source_counters().active_by_dialect[kCustom], 2u);
  ASSERT_EQ(ex.rec.events.size(), 4u);
  EXPECT_FALSE(ex.rec.events[3].entered);
  EXPECT_EQ(ex.rec.events[3].id, "custom.max:127.0.0.1:50000:1");
  EXPECT_EQ(ex.input().counters().unknown, 0u);

  // A float id (a [pack f f f]) is the wrong form, counted, and moves nothing.
  ex.feed(osc([](auto& p) { p << osc::BeginMessage("/hand") << 1.5f << 0.5f << 0.5f << osc::EndMessage; }), 4000, from);
  EXPECT_EQ(ex.input().counters().unknown_by_dialect[kCustom], 1u);
  EXPECT_EQ(ex.rec.samples.size(), 4u);
  // So is a hand without its y.
  ex.feed(osc([](auto& p) { p << osc::BeginMessage("/hand") << osc::int32{3} << 0.5f << osc::EndMessage; }), 5000,
          from);
  EXPECT_EQ(ex.input().counters().unknown_by_dialect[kCustom], 2u);
  EXPECT_EQ(ex.input().source_counters().by_dialect[kCustom], 3u);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() / ("curtain-custom-" + std::to_string(getpid()) + "-" + name + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

// A bridge that sends its depth in millimetres: z_to_m = 0.001 puts the depth gate in
// metres, so a hand 1.999 m from the sensor acts and one at 2.001 m (or 0.499 m) is shown
// but does nothing; read as metres the same numbers would close the gate for every hand.
TEST(CustomTables, ADepthInMillimetresScaledByZToMReachesTheDepthGateInMetres) {
  auto table = [](const char* z_to_m) {
    return std::string("[osc]\nports = [9100]\n\n[custom.depth_mm]\naddress = \"/hand\"\nid_arg = 0\nx_arg = 1\n") +
           "y_arg = 2\nz_arg = 3\nz_to_m = " + z_to_m + "\ngate = \"depth\"\ngate_min_m = 0.5\ngate_max_m = 2.0\n";
  };
  auto hand = [](std::int32_t id, float z_mm) {
    return osc([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage("/hand") << id << 0.5f << 0.5f << z_mm << osc::EndMessage;
    });
  };
  const std::string mm = write_temp("depth-mm", table("0.001"));
  Example ex(mm, nullptr);
  std::filesystem::remove(mm);
  ASSERT_TRUE(ex.ok()) << ex.first_error();
  const float depths_mm[] = {1500.0f, 1999.0f, 2001.0f, 501.0f, 499.0f};
  const sim::PointerAction expected[] = {sim::PointerAction::influence, sim::PointerAction::influence,
                                         sim::PointerAction::none, sim::PointerAction::influence,
                                         sim::PointerAction::none};
  for (std::int32_t i = 0; i < 5; ++i) {
    ASSERT_EQ(ex.feed(hand(i, depths_mm[i]), i * 1000, ex.sender()), DatagramOutcome::decoded);
    ASSERT_EQ(ex.rec.samples.size(), static_cast<std::size_t>(i + 1));
    EXPECT_EQ(ex.rec.samples.back().action, expected[i]) << depths_mm[i] << " mm";
  }
  const std::string metres = write_temp("depth-m", table("1.0"));
  Example unscaled(metres, nullptr);
  std::filesystem::remove(metres);
  ASSERT_TRUE(unscaled.ok()) << unscaled.first_error();
  unscaled.feed(hand(1, 1500.0f), 0, unscaled.sender());
  ASSERT_EQ(unscaled.rec.samples.size(), 1u);
  EXPECT_EQ(unscaled.rec.samples[0].action, sim::PointerAction::none) << "1500 m is beyond the gate";
}

// ---------------------------------------------------------------------------------------
// A broken [custom.<name>] table: the errors say where and what.

TEST(CustomExamples, ATableWithoutAddressFailsAtItsLine) {
  const std::string path =
      write_temp("no-address", "[osc]\nports = [9000]\n\n[custom.max]\nid_arg = 0\nx_arg = 1\ny_arg = 2\n");
  const config::LoadResult r = config::load(path, {});
  std::filesystem::remove(path);
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u) << r.errors.back().str();
  const config::Diagnostic& d = r.errors.front();
  EXPECT_EQ(d.source, path);
  EXPECT_EQ(d.line, 5) << "at the table's first key, id_arg: " << d.str();
  EXPECT_GT(d.column, 0);
  EXPECT_NE(d.message.find("address"), std::string::npos) << d.message;
  EXPECT_NE(d.str().find(path + ":5:"), std::string::npos) << d.str();
}

// The error for each line, whatever order the table's keys are checked in.
const config::Diagnostic* error_at(const config::LoadResult& r, int line) {
  for (const auto& d : r.errors) {
    if (d.line == line) return &d;
  }
  return nullptr;
}

const char* const kTypos =
    "[custom.max]\n"
    "address = \"/hand\"\n"
    "types = \",iff\"\n"             // the ',' is not part of it
    "x_ar = 1\n"                     // x_arg
    "end_address = \"hand/off\"\n";  // no leading '/'

TEST(CustomExamples, BadTypesAddressesAndUnknownKeysAreErrorsAtTheirLines) {
  const std::string path = write_temp("typos", kTypos);
  const config::LoadResult r = config::load(path, {});
  std::filesystem::remove(path);
  ASSERT_EQ(r.errors.size(), 3u) << (r.errors.empty() ? "" : r.errors.front().str());
  const config::Diagnostic* types = error_at(r, 3);
  const config::Diagnostic* key = error_at(r, 4);
  const config::Diagnostic* end = error_at(r, 5);
  ASSERT_TRUE(types && key && end);
  EXPECT_NE(types->message.find("custom.max.types"), std::string::npos) << types->str();
  EXPECT_NE(types->message.find("type tag"), std::string::npos) << types->str();
  EXPECT_NE(key->message.find("unknown key 'custom.max.x_ar'"), std::string::npos) << key->str();
  EXPECT_NE(end->message.find("custom.max.end_address"), std::string::npos) << end->str();
  EXPECT_NE(end->message.find("'/'"), std::string::npos) << end->str();
}

// Expected, and not what happens (reported, not fixed here): the did-you-mean for a
// mistyped key of a [custom.<name>] table searches only the schema's keys, which has no
// custom ones, so `x_ar = 1` in [custom.max] gets "did you mean 'mapping.synapse.x_max'?"
// (config/src/load.cpp unknown_key_message → schema.cpp suggest_key). It should suggest
// 'custom.max.x_arg'. Enable when fixed.
TEST(CustomExamples, AMistypedCustomKeySuggestsTheCustomKey) {
  const std::string path = write_temp("typo-suggestion", kTypos);
  const config::LoadResult r = config::load(path, {});
  std::filesystem::remove(path);
  const config::Diagnostic* key = error_at(r, 4);
  ASSERT_NE(key, nullptr);
  EXPECT_NE(key->message.find("did you mean 'custom.max.x_arg'?"), std::string::npos) << key->str();
}

}  // namespace
}  // namespace curtain::input
