// FrameTimes: where a window's frames spend their time, and the reason it gives when a
// frame ran past what sim.max_substeps catches up (the drawing, the substeps, a late wake,
// or the loop not running at all), fed by hand-made frames.
#include "curtain/app/frame_times.hpp"

#include <gtest/gtest.h>

#include <string>

namespace curtain::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kH = 15 * kMs;
constexpr int kMaxSubsteps = 8;  // 120 ms of catch-up

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(FrameTimes, FramesWithinTheBudgetDropNothingAndGiveNoReason) {
  FrameTimes t;
  for (int i = 0; i < 10; ++i) {
    t.stepped(2 * kMs);
    t.drew(3 * kMs);
    t.waited(11 * kMs, 11 * kMs);
    t.next_frame(16 * kMs, 0, kH, kMaxSubsteps);
  }
  EXPECT_EQ(t.drops(), 0u);
  EXPECT_EQ(t.why_dropped(), "");
  EXPECT_EQ(t.why_dropped_short(), "");
  EXPECT_EQ(t.intervals().summary().count, 10u);
  EXPECT_NEAR(t.intervals().summary().p50_ms, 16.0, 0.2);
  EXPECT_EQ(t.draws().summary().count, 10u);
  EXPECT_NEAR(t.draws().summary().max_ms, 3.0, 1e-9);
}

TEST(FrameTimes, ASlowDrawOnASoftwareRendererSaysTheMachineNeedsAGpu) {
  FrameTimes t;
  t.set_renderer("llvmpipe (LLVM 15.0.6, 256 bits)");
  t.stepped(4 * kMs);
  t.drew(128 * kMs);
  t.waited(0, 0);
  t.next_frame(140 * kMs, 15 * kMs, kH, kMaxSubsteps);
  EXPECT_EQ(t.drops(), 1u);
  const std::string why = t.why_dropped();
  EXPECT_TRUE(has(why, "a 140 ms frame, more than the 120 ms sim.max_substeps catches up")) << why;
  EXPECT_TRUE(has(why, "drawing took 128 ms on llvmpipe")) << why;
  EXPECT_TRUE(has(why, "software renderer")) << why;
  EXPECT_TRUE(has(why, "needs a GPU")) << why;
  EXPECT_TRUE(has(why, "sim.max_substeps = 11 would catch a stall this long up")) << why;
  EXPECT_EQ(t.why_dropped_short(), "140 ms frame, drawing (software GL)");
}

TEST(FrameTimes, ASlowDrawOnAGpuBlamesTheGpuNotTheCpu) {
  FrameTimes t;
  t.set_renderer("Mesa Intel(R) UHD Graphics 620");
  t.drew(130 * kMs);
  t.next_frame(135 * kMs, 15 * kMs, kH, kMaxSubsteps);
  EXPECT_TRUE(has(t.why_dropped(), "the GPU or its driver held the frame")) << t.why_dropped();
  EXPECT_FALSE(has(t.why_dropped(), "software")) << t.why_dropped();
  EXPECT_EQ(t.why_dropped_short(), "135 ms frame, drawing");
}

TEST(FrameTimes, SlowSubstepsPointAtTheClothsCost) {
  FrameTimes t;
  t.stepped(150 * kMs);
  t.drew(5 * kMs);
  t.next_frame(160 * kMs, 30 * kMs, kH, kMaxSubsteps);
  EXPECT_TRUE(has(t.why_dropped(), "the substeps took 150 ms")) << t.why_dropped();
  EXPECT_TRUE(has(t.why_dropped(), "curtain sweep")) << t.why_dropped();
  EXPECT_FALSE(has(t.why_dropped(), "sim.max_substeps =")) << "more substeps would make a slow sim slower";
  EXPECT_EQ(t.why_dropped_short(), "160 ms frame, the sim");
}

TEST(FrameTimes, AWakeFarPastWhatWasAskedSaysTheMachineWasBusy) {
  FrameTimes t;
  t.stepped(2 * kMs);
  t.drew(3 * kMs);
  t.waited(10 * kMs, 140 * kMs);
  t.next_frame(145 * kMs, 15 * kMs, kH, kMaxSubsteps);
  const std::string why = t.why_dropped();
  EXPECT_TRUE(has(why, "asked to sleep 10.0 ms and woke after 140 ms")) << why;
  EXPECT_TRUE(has(why, "busy with other work")) << why;
  EXPECT_EQ(t.why_dropped_short(), "145 ms frame, woke 130 ms late");
}

TEST(FrameTimes, TimeOutsideTheWorkAndTheWaitsSaysTheLoopDidNotRun) {
  FrameTimes t;
  t.stepped(2 * kMs);
  t.drew(3 * kMs);
  t.waited(5 * kMs, 5 * kMs);
  t.next_frame(150 * kMs, 15 * kMs, kH, kMaxSubsteps);
  EXPECT_TRUE(has(t.why_dropped(), "did not run for 140 ms")) << t.why_dropped();
  EXPECT_EQ(t.why_dropped_short(), "150 ms frame, machine busy");
}

// The reason is the last dropping frame's; the parts start afresh every frame.
TEST(FrameTimes, TheReasonIsTheLastDroppingFramesAndPartsDoNotCarryOver) {
  FrameTimes t;
  t.stepped(150 * kMs);
  t.next_frame(155 * kMs, 30 * kMs, kH, kMaxSubsteps);
  t.drew(1 * kMs);
  t.next_frame(16 * kMs, 0, kH, kMaxSubsteps);  // a good frame keeps the reason
  EXPECT_EQ(t.why_dropped_short(), "155 ms frame, the sim");
  t.waited(1 * kMs, 150 * kMs);
  t.next_frame(152 * kMs, 30 * kMs, kH, kMaxSubsteps);
  EXPECT_EQ(t.drops(), 2u);
  EXPECT_EQ(t.why_dropped_short(), "152 ms frame, woke 149 ms late") << "the substeps of an earlier frame counted";
  EXPECT_EQ(t.draws().summary().count, 1u) << "frames without a draw are not draws";
}

TEST(FrameTimes, SoftwareRenderersAreKnownByName) {
  EXPECT_TRUE(FrameTimes::software("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(FrameTimes::software("softpipe"));
  EXPECT_TRUE(FrameTimes::software("GDI Generic"));
  EXPECT_FALSE(FrameTimes::software("NVIDIA GeForce GTX 1060/PCIe/SSE2"));
  EXPECT_FALSE(FrameTimes::software(""));
}

}  // namespace
}  // namespace curtain::app
