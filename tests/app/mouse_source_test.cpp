// The mouse as a pointer source (mouse_source.hpp), in process: a press is a pointer in
// the slot after the tracked sources' table, with pointer.force_scale times
// pointer.mouse_force_scale; a release ends it; a new press is a new generation; and the
// state file's sources block counts it.
#include <gtest/gtest.h>

#include <vector>

#include "curtain/app/input_handoff.hpp"
#include "curtain/app/mouse_source.hpp"
#include "tests/support/config_with.hpp"

namespace curtain::app {
namespace {

std::vector<sim::PointerSample> drained(InputHandoff& hub) {
  std::vector<sim::PointerSample> samples;
  std::vector<input::ControlRequest> controls;
  hub.drain(samples, controls);
  return samples;
}

TEST(MouseSource, APressIsAPointerAfterTheTableAndAReleaseEndsIt) {
  const config::Config c =
      testing::config_with({"input.max_sources=4", "pointer.force_scale=2", "pointer.mouse_force_scale=1.5"});
  InputHandoff hub(c);
  MouseSource mouse;
  EXPECT_FALSE(mouse.active());
  mouse.press(10, 20, sim::PointerAction::tear, 5, c, hub);
  mouse.press(12, 22, sim::PointerAction::tear, 6, c, hub);
  EXPECT_TRUE(mouse.active());
  mouse.release(7, hub);
  mouse.release(8, hub);  // released already: nothing more
  EXPECT_FALSE(mouse.active());
  mouse.press(30, 40, sim::PointerAction::influence, 9, c, hub);
  const std::vector<sim::PointerSample> s = drained(hub);
  ASSERT_EQ(s.size(), 4u);
  for (const sim::PointerSample& p : s) EXPECT_EQ(p.source, 4u) << "the slot after the 4 tracked ones";
  EXPECT_EQ(s[0].kind, sim::SampleKind::move);
  EXPECT_EQ(s[0].x, 10.0f);
  EXPECT_EQ(s[0].y, 20.0f);
  EXPECT_EQ(s[0].time_ns, 5);
  EXPECT_EQ(s[0].action, sim::PointerAction::tear);
  EXPECT_FLOAT_EQ(s[0].strength, 3.0f);
  EXPECT_EQ(s[1].generation, s[0].generation) << "held: the same pointer";
  EXPECT_EQ(s[2].kind, sim::SampleKind::end);
  EXPECT_EQ(s[2].time_ns, 7);
  EXPECT_EQ(s[2].generation, s[0].generation);
  EXPECT_NE(s[3].generation, s[0].generation) << "a new press is a new pointer";
  EXPECT_EQ(s[3].action, sim::PointerAction::influence);

  input::SourceCounters counted;
  mouse.add_to(counted);
  const auto m = static_cast<std::size_t>(input::Dialect::mouse);
  EXPECT_EQ(counted.seen, 1u);
  EXPECT_EQ(counted.by_dialect[m], 1u);
  EXPECT_EQ(counted.appearances, 2u) << "two presses";
  EXPECT_EQ(counted.appearances_by_dialect[m], 2u);
  EXPECT_EQ(counted.active, 1u);
  EXPECT_EQ(counted.active_by_dialect[m], 1u);
  mouse.release(10, hub);
  input::SourceCounters after;
  mouse.add_to(after);
  EXPECT_EQ(after.active, 0u);
  EXPECT_EQ(after.seen, 1u);
}

// A held mouse whose slot moves (input.max_sources changed) becomes a new pointer in the
// new slot, without counting another appearance.
TEST(MouseSource, AHeldMouseWhoseSlotMovesIsANewPointerThere) {
  config::Config c = testing::config_with({"input.max_sources=4"});
  InputHandoff hub(c);
  MouseSource mouse;
  mouse.press(10, 20, sim::PointerAction::influence, 0, c, hub);
  c = testing::config_with({"input.max_sources=2"});
  hub.configure(c);
  mouse.press(11, 20, sim::PointerAction::influence, 1, c, hub);
  const std::vector<sim::PointerSample> s = drained(hub);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].source, 2u);
  EXPECT_NE(s[1].generation, s[0].generation);
  input::SourceCounters counted;
  mouse.add_to(counted);
  EXPECT_EQ(counted.appearances, 1u);
}

}  // namespace
}  // namespace curtain::app
