// The state file (state_file.hpp) in process: every counter of a RunState comes out under
// its own key, each given a value no other has, so a field written twice, under another
// name or not at all shows; the optional objects appear only with what they describe.
#include <gtest/gtest.h>

#include <string>

#include "curtain/app/state_file.hpp"
#include "curtain/config/config.hpp"
#include "tests/support/json.hpp"

namespace curtain::app {
namespace {

using testing::Json;

TEST(StateFile, EveryCounterComesOutUnderItsOwnKey) {
  const sim::Simulation sim(config::Config{}.sim, 1);
  RunState s;
  s.sim = &sim;
  s.dropped_ns = 1'500'000'000;
  input::OscCounters& o = s.osc;
  o.datagrams = 101, o.messages = 102, o.malformed = 103, o.unknown = 104, o.rejected = 105, o.oversized = 106;
  o.bundles = 107, o.invalid_coordinates = 108, o.late_frames = 109, o.orphaned = 110, o.frame_overflow = 111;
  o.queue_dropped = 112, o.control = 113, o.out_of_range = 114, o.kernel_dropped = 115, o.unknown_control = 116;
  for (std::size_t d = 0; d < input::kDialectCount; ++d) {
    o.unknown_by_dialect[d] = 200 + d;
    s.sources.by_dialect[d] = 300 + d;
    s.sources.appearances_by_dialect[d] = 400 + d;
    s.sources.active_by_dialect[d] = 500 + d;
  }
  s.sources.seen = 11, s.sources.active = 12, s.sources.appearances = 13, s.sources.evicted = 14;
  s.resets = 21;
  s.mode = "replay";
  s.wall_time_s = 2.25;
  s.frames = 22;
  s.outbound = OutboundCounters{31, 32, 33, 34};
  s.frame_interval = LatencySummary{41, 1.5, 2.5, 3.5};
  s.frame_draw = LatencySummary{42, 4.5, 5.5, 6.5};
  s.dropped_why = "a 140 ms frame";
  const Json j = Json::parse(state_json(s));
  EXPECT_EQ(j["version"].number(), 1);
  EXPECT_EQ(j["dropped_time_s"].number(), 1.5);
  const char* osc_keys[] = {"datagrams",   "messages",     "malformed",      "unknown",
                            "rejected",    "oversized",    "bundles",        "invalid_coordinates",
                            "late_frames", "orphaned",     "frame_overflow", "queue_dropped",
                            "control",     "out_of_range", "kernel_dropped"};
  for (std::size_t k = 0; k < std::size(osc_keys); ++k) {
    EXPECT_EQ(j["osc"][osc_keys[k]].number(), 101.0 + static_cast<double>(k)) << osc_keys[k];
  }
  EXPECT_EQ(j["osc"]["unknown_by_dialect"]["control"].number(), 116);
  for (std::size_t d = 0; d < input::kDialectCount; ++d) {
    const std::string name = input::dialect_name(static_cast<input::Dialect>(d));
    EXPECT_EQ(j["osc"]["unknown_by_dialect"][name].number(), 200.0 + static_cast<double>(d)) << name;
    EXPECT_EQ(j["sources"]["by_dialect"][name].number(), 300.0 + static_cast<double>(d)) << name;
    EXPECT_EQ(j["sources"]["appearances_by_dialect"][name].number(), 400.0 + static_cast<double>(d)) << name;
    EXPECT_EQ(j["sources"]["active_by_dialect"][name].number(), 500.0 + static_cast<double>(d)) << name;
  }
  EXPECT_FALSE(j["sources"]["by_dialect"].has("control")) << "only the unknown messages count curtain's own";
  EXPECT_EQ(j["sources"]["seen"].number(), 11);
  EXPECT_EQ(j["sources"]["active"].number(), 12);
  EXPECT_EQ(j["sources"]["appearances"].number(), 13);
  EXPECT_EQ(j["sources"]["evicted"].number(), 14);
  EXPECT_EQ(j["resets"].number(), 21);
  EXPECT_EQ(j["mode"].string(), "replay");
  EXPECT_EQ(j["wall_time_s"].number(), 2.25);
  EXPECT_EQ(j["frames"].number(), 22);
  EXPECT_EQ(j["control"]["replies"].number(), 31);
  EXPECT_EQ(j["control"]["replies_dropped"].number(), 32);
  EXPECT_EQ(j["events"]["sent"].number(), 33);
  EXPECT_EQ(j["events"]["dropped"].number(), 34);
  EXPECT_EQ(j["frame_ms"]["count"].number(), 41);
  EXPECT_EQ(j["frame_ms"]["p50"].number(), 1.5);
  EXPECT_EQ(j["frame_ms"]["p99"].number(), 2.5);
  EXPECT_EQ(j["frame_ms"]["max"].number(), 3.5);
  EXPECT_EQ(j["frame_draw_ms"]["count"].number(), 42);
  EXPECT_EQ(j["frame_draw_ms"]["max"].number(), 6.5);
  EXPECT_EQ(j["dropped_why"].string(), "a 140 ms frame");
  EXPECT_EQ(j["gravity_enabled"].boolean(), true);
  EXPECT_EQ(j["asleep"].boolean(), false);
  EXPECT_EQ(j["particles"].number(), 81 * 57);
  EXPECT_EQ(j["pinned"].number(), 81);
  EXPECT_EQ(j["links_torn"].number(), 0);
  EXPECT_EQ(j["bbox"].array().size(), 4u);
  EXPECT_FALSE(j.has("latency")) << "not measured";
  EXPECT_FALSE(j.has("replay")) << "not a replay";
  EXPECT_FALSE(j.has("quality")) << "fixed quality";
}

TEST(StateFile, TheOptionalObjectsCarryWhatTheyDescribe) {
  const sim::Simulation sim(config::Config{}.sim, 1);
  RunState s;
  s.sim = &sim;
  s.latency_to_substep = LatencySummary{3, 0.5, 0.75, 1.25};
  s.latency_to_frame = LatencySummary{4, 8.5, 9.5, 10.5};
  s.timeline = pcap::TimelineCounters{2, 3'500'000'000, 5};
  s.skips = pcap::CaptureSkips{6, 7, true};
  s.quality = QualityState{1, 8, {0.5, 1.5}};
  const Json j = Json::parse(state_json(s));
  EXPECT_EQ(j["latency"]["arrival_to_substep_ms"]["count"].number(), 3);
  EXPECT_EQ(j["latency"]["arrival_to_substep_ms"]["p99"].number(), 0.75);
  EXPECT_EQ(j["latency"]["arrival_to_frame_ms"]["count"].number(), 4);
  EXPECT_EQ(j["latency"]["arrival_to_frame_ms"]["p50"].number(), 8.5);
  EXPECT_EQ(j["replay"]["gaps_shortened"].number(), 2);
  EXPECT_EQ(j["replay"]["shortened_s"].number(), 3.5);
  EXPECT_EQ(j["replay"]["backward_held"].number(), 5);
  EXPECT_EQ(j["replay"]["skipped_other_ports"].number(), 6);
  EXPECT_EQ(j["replay"]["skipped_packets"].number(), 7);
  EXPECT_TRUE(j["replay"]["truncated"].boolean());
  EXPECT_EQ(j["quality"]["level"].number(), 1);
  EXPECT_EQ(j["quality"]["changes"].number(), 8);
  ASSERT_EQ(j["quality"]["seconds_at_level"].array().size(), 2u);
  EXPECT_EQ(j["quality"]["seconds_at_level"][1].number(), 1.5);
  RunState half = s;
  half.latency_to_frame.reset();
  EXPECT_FALSE(Json::parse(state_json(half)).has("latency")) << "both latencies or none";
}

}  // namespace
}  // namespace curtain::app
