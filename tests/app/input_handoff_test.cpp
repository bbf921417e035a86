// InputHandoff's queues, in process: what a full queue drops is counted where the log and
// /curtain/status read it (counters().queue_dropped), whichever side pushed it.
#include <gtest/gtest.h>

#include <vector>

#include "curtain/app/input_handoff.hpp"
#include "tests/support/config_with.hpp"

namespace curtain::app {
namespace {

// The sample queue at its smallest (64) and the control queue (1,024) filled past their
// ends by the window's mouse and by control requests: every one that did not fit is in
// queue_dropped, and once the sim has drained them both queues take new ones again.
TEST(InputHandoff, MouseSamplesAndControlRequestsAFullQueueDropsAreCountedInQueueDropped) {
  InputHandoff handoff(testing::config_with({"input.queue_capacity=64"}));
  for (int i = 0; i < 70; ++i) handoff.push_mouse(sim::PointerSample{});
  EXPECT_EQ(handoff.counters().queue_dropped, 6u);
  for (int i = 0; i < 1024 + 3; ++i) handoff.control(input::ControlRequest{});
  EXPECT_EQ(handoff.counters().queue_dropped, 9u);

  std::vector<sim::PointerSample> samples;
  std::vector<input::ControlRequest> controls;
  handoff.drain(samples, controls);
  EXPECT_EQ(samples.size(), 64u);
  EXPECT_EQ(controls.size(), 1024u);
  handoff.push_mouse(sim::PointerSample{});
  handoff.control(input::ControlRequest{});
  EXPECT_EQ(handoff.counters().queue_dropped, 9u);
}

}  // namespace
}  // namespace curtain::app
