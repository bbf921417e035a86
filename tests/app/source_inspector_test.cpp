// The raw-input overlay's data (SourceInspector) in process: each source's marker with its
// label, raw and mapped points, gate reading and reason; newest first, none silent for
// longer than kShownNs, and at most kMaxSources, the longest silent making room.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "curtain/app/source_inspector.hpp"
#include "tests/support/config_with.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;

input::Observation seen(input::Dialect dialect, std::string_view user, std::string_view joint, std::int64_t t_ns) {
  input::Observation o;
  o.dialect = dialect;
  o.sender = input::Sender{0x7f000001, 50000, 9000};
  o.user = user;
  o.joint = joint;
  o.x = 0.5f;
  o.y = 0.25f;
  o.time_ns = t_ns;
  return o;
}

TEST(SourceInspector, AMarkerCarriesItsLabelPointsAndReasonAndTheNewestComesFirst) {
  SourceInspector inspector(testing::config_with({}));
  const input::Observation pointer = seen(input::Dialect::pointer, "a", "", 0);
  inspector.observed({pointer, "pointer:a", input::WorldPoint{300.0f, 100.0f}, input::Verdict::accepted, {}});
  const input::Observation hand = seen(input::Dialect::kinectv2, "1", "HandRight", 10 * kMs);
  inspector.observed({hand, "", std::nullopt, input::Verdict::invalid, {}});
  const std::vector<render::InputMarker> m = inspector.markers(10 * kMs);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].label, "kinectv2 1 HandRight") << "the newest first";
  EXPECT_FALSE(m[0].has_world);
  EXPECT_EQ(m[0].reason, "invalid");
  EXPECT_EQ(m[1].label, "pointer a");
  EXPECT_TRUE(m[1].has_world);
  EXPECT_EQ(m[1].world[0], 300.0f);
  EXPECT_EQ(m[1].world[1], 100.0f);
  EXPECT_EQ(m[1].reason, "");
  EXPECT_FLOAT_EQ(m[1].raw[0], 320.0f) << "x = 0.5 of the 640 px world";
  EXPECT_FLOAT_EQ(m[1].raw[1], 120.0f) << "y = 0.25 of the 480 px world";
  EXPECT_EQ(m[1].gate, "") << "no gate";
  // The same source again updates its marker rather than adding one.
  input::Observation moved = pointer;
  moved.time_ns = 20 * kMs;
  inspector.observed({moved, "pointer:a", input::WorldPoint{310.0f, 100.0f}, input::Verdict::accepted, {}});
  const std::vector<render::InputMarker> again = inspector.markers(20 * kMs);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[0].label, "pointer a");
  EXPECT_EQ(again[0].world[0], 310.0f);
}

TEST(SourceInspector, ASourceSilentForLongerThanTheShownTimeLeavesTheOverlay) {
  SourceInspector inspector(testing::config_with({}));
  const input::Observation o = seen(input::Dialect::pointer, "a", "", 0);
  inspector.observed({o, "pointer:a", std::nullopt, input::Verdict::accepted, {}});
  EXPECT_EQ(inspector.markers(SourceInspector::kShownNs).size(), 1u) << "exactly the shown time: still shown";
  EXPECT_TRUE(inspector.markers(SourceInspector::kShownNs + 1).empty());
}

TEST(SourceInspector, AtMostMaxSourcesAndTheLongestSilentMakesRoom) {
  SourceInspector inspector(testing::config_with({}));
  std::vector<std::string> users;
  for (std::size_t i = 0; i <= SourceInspector::kMaxSources; ++i) users.push_back(std::to_string(i));
  // Source 0 is heard last of the first 64, so source 1 is the longest silent.
  for (std::size_t i = 1; i < SourceInspector::kMaxSources; ++i) {
    const input::Observation o = seen(input::Dialect::pointer, users[i], "", static_cast<std::int64_t>(i) * kMs);
    inspector.observed({o, "pointer:" + users[i], std::nullopt, input::Verdict::accepted, {}});
  }
  const input::Observation zero = seen(input::Dialect::pointer, users[0], "", 100 * kMs);
  inspector.observed({zero, "pointer:0", std::nullopt, input::Verdict::accepted, {}});
  ASSERT_EQ(inspector.markers(100 * kMs).size(), SourceInspector::kMaxSources);
  const input::Observation last = seen(input::Dialect::pointer, users.back(), "", 101 * kMs);
  inspector.observed({last, "pointer:64", std::nullopt, input::Verdict::accepted, {}});
  const std::vector<render::InputMarker> m = inspector.markers(101 * kMs);
  ASSERT_EQ(m.size(), SourceInspector::kMaxSources);
  EXPECT_EQ(m.front().label, "pointer 64");
  EXPECT_EQ(m[1].label, "pointer 0") << "kept: heard after source 1";
  for (const render::InputMarker& marker : m) EXPECT_NE(marker.label, "pointer 1") << "the longest silent went";
}

// The gate's reading as the overlay prints it: closed without a reading, and the reading
// against the limits when there is one.
TEST(SourceInspector, TheGateSaysItsReadingAgainstItsLimits) {
  SourceInspector inspector(
      testing::config_with({"mapping.synapse.gate=\"torso_distance\"", "mapping.synapse.gate_min_m=0.2",
                            "mapping.synapse.gate_max_m=0.8", "mapping.kinectv2.gate=\"depth\""}));
  const input::Observation synapse = seen(input::Dialect::synapse, "", "righthand", 0);
  input::GateReading reading;
  reading.measured = true;
  reading.value_m = 0.5f;
  reading.open = true;
  inspector.observed({synapse, "synapse:righthand", std::nullopt, input::Verdict::accepted, reading});
  EXPECT_EQ(inspector.markers(0).at(0).gate, "in front of the torso 0.50 m, gate 0.20 .. 0.80 m: open");
  inspector.observed({synapse, "synapse:righthand", std::nullopt, input::Verdict::no_torso, {}});
  EXPECT_EQ(inspector.markers(0).at(0).gate, "in front of the torso: no reading (no fresh torso), gate closed");
  EXPECT_EQ(inspector.markers(0).at(0).reason, "no_torso");
  const input::Observation kinect = seen(input::Dialect::kinectv2, "1", "HandRight", 1);
  inspector.observed({kinect, "kinectv2:1", std::nullopt, input::Verdict::no_depth, {}});
  EXPECT_EQ(inspector.markers(1).at(0).gate, "depth: no reading (the bridge sent no depth), gate closed");
}

}  // namespace
}  // namespace curtain::app
