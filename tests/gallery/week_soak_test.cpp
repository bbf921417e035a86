// The season soak, short: a morning of visitors through the live path (week_soak.hpp)
// with the recording rotating, the config rewritten (once with an error) and auto-reset
// on. bench/week_soak.sh runs the same driver for a week.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/process.hpp"
#include "week_soak.hpp"

namespace curtain::soak {
namespace {

TEST(Soak, AMorningOfVisitorsOnTheLivePathStaysFlatBoundedAndCountsAddUp) {
#ifndef NDEBUG
  GTEST_SKIP() << "the soak runs in Release builds (tools/test builds Release)";
#endif
  const std::string dir = testing::temp_dir("week-soak");  // empty: the recordings counted are this run's
  SoakOptions options;
  constexpr std::int64_t kMinute = 60 * kSecondNs;
  options.start_ns = 8 * kHourNs + 59 * kMinute;  // 08:59: the 09:00 edition, its fix at 09:30
  options.duration_ns = 4 * kHourNs + kMinute;    // to 13:00; the doors open at 10:00
  options.sample_every_ns = 15 * kMinute;
  options.sessions_dir = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions";
  options.work_dir = dir;
  options.record_keep = 2;
  SoakReport r;
  std::string error;
  ASSERT_TRUE(run_soak(options, r, error)) << error;
  std::printf("%s", describe(r).c_str());

  // Each promise the week makes, with the same memory bounds over the first sample once
  // every session has played (the buffers are then all grown): RSS 1 MiB, as the other
  // soaks, and the heap in use 64 KiB (a leak of 8 bytes a datagram breaks it).
  for (const std::string& broken : broken_promises(r, 1024, 64)) ADD_FAILURE() << broken;
  // And that the run really exercised what they are about.
  EXPECT_EQ(r.sessions, 12u);
  EXPECT_GT(r.visits, r.sessions) << "every session came";
  EXPECT_EQ(r.editions, 1u);
  EXPECT_EQ(r.broken_editions, 1u);
  EXPECT_EQ(r.reloads, 1u) << "the 09:30 fix reloaded";
  EXPECT_EQ(r.reloads_refused, 1u) << "the 09:00 edition's error kept the running config";
  EXPECT_EQ(r.log_warnings, 1) << "the refused reload is the one warning";
  EXPECT_GT(r.tears, 0u);
  EXPECT_GT(r.auto_resets, 5) << "auto-reset mended the torn cloth between visitors";
  EXPECT_GT(r.sleeping_substeps, r.substeps / 2) << "the cloth slept through the empty hours";
  EXPECT_GT(r.files_started, options.record_keep) << "the recording rotated and dropped its oldest";
  EXPECT_EQ(r.files_on_disk, 2u);
  EXPECT_EQ(r.samples_ended + r.samples_applied, r.samples_queued) << "nothing refused, nothing pending at the end";
  EXPECT_GE(r.samples.size() - memory_baseline(r), 4u) << "memory was sampled after every session had played";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace curtain::soak
