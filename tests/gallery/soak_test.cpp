// Soak: ten minutes of a gallery compressed into a fast replay loop (a recorded session
// replayed back to back for 600 s of sim time), with auto-reset on, hands that tear, and a
// flood of control messages from an allowed client and from a rejected one, all through
// the one decode entry. Memory must stay flat and every counter must add up.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <oscpack/osc/OscOutboundPacketStream.h>

#include "curtain/app/replay_session.hpp"
#include "curtain/config/load.hpp"
#include "curtain/sim/metrics.hpp"

namespace curtain::app {
namespace {

long rss_kib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

std::vector<std::uint8_t> message(const char* address, int value, bool with_value) {
  char buffer[128];
  osc::OutboundPacketStream p(buffer, sizeof buffer);
  p << osc::BeginMessage(address);
  if (with_value) p << osc::int32{value};
  p << osc::EndMessage;
  return {reinterpret_cast<const std::uint8_t*>(p.Data()), reinterpret_cast<const std::uint8_t*>(p.Data()) + p.Size()};
}

TEST(Soak, TenMinutesOfReplayWithControlFloodsStaysFlatAndCountsAddUp) {
#ifndef NDEBUG
  GTEST_SKIP() << "the soak runs in Release builds (tools/test builds Release)";
#endif
  util::Logger log(util::LogLevel::error);
  const config::LoadResult cfg = config::load(
      "", {"reset.idle_s=3", "reset.torn_fraction=0.05", "mapping.tuio.action=tear", "input.max_sources=16"});
  ASSERT_TRUE(cfg.ok());
  std::string error;
  const std::string file = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/reenter.tuio.pcap";
  auto s = ReplaySession::open(file, cfg.config, log, error);
  ASSERT_TRUE(s) << error;
  const std::int64_t pass = s->last_packet_ns() + 2'000'000'000;
  const std::int64_t total = 600'000'000'000;  // 10 minutes
  const input::Sender allowed{0x7f000001, 50001, 12345};
  const input::Sender stranger{0x0a000007, 50002, 12345};  // 10.0.0.7, outside control.allow
  const auto status = message("/curtain/status", 0, false);
  const auto gravity_on = message("/curtain/gravity", 1, true);
  const auto reset = message("/curtain/reset", 0, false);

  std::uint64_t sent_allowed = 0, sent_rejected = 0, requested_resets = 0, flood_datagrams = 0;
  long rss_after_warmup = -1;
  std::int64_t next_pass = pass;
  std::uint64_t alive_before = s->controller().sim().cloth().links_alive();
  std::int64_t resets_before = 0;
  while (s->controller().sim().time_ns() < total) {
    const std::int64_t t = s->controller().sim().time_ns();
    if (t >= next_pass) {
      ASSERT_TRUE(s->rewind(next_pass, error)) << error;
      next_pass += pass;
    }
    // The flood: every substep, two status requests and a gravity message from the
    // allowed client and three from the stranger; a reset every 10 s.
    for (int k = 0; k < 2; ++k) {
      s->handoff().decode(status.data(), status.size(), allowed, t);
      ++sent_allowed;
    }
    s->handoff().decode(gravity_on.data(), gravity_on.size(), allowed, t);
    ++sent_allowed;
    for (int k = 0; k < 3; ++k) s->handoff().decode(reset.data(), reset.size(), stranger, t);
    sent_rejected += 3;
    flood_datagrams += 6;
    if (t % 10'000'000'000 < cfg.config.sim.step.timestep_ns) {
      s->handoff().decode(reset.data(), reset.size(), allowed, t);
      ++sent_allowed;
      ++requested_resets;
      ++flood_datagrams;
    }
    s->substep();
    // Tears only accumulate between restarts.
    const std::uint64_t alive = s->controller().sim().cloth().links_alive();
    if (s->controller().counters().resets == resets_before) {
      EXPECT_LE(alive, alive_before);
    }
    alive_before = alive;
    resets_before = s->controller().counters().resets;
    if (rss_after_warmup < 0 && s->controller().sim().time_ns() >= 60'000'000'000) rss_after_warmup = rss_kib();
  }
  const long rss_end = rss_kib();
  const input::OscCounters c = s->handoff().counters();
  const sim::ClothMetrics m = sim::measure(s->controller().sim().cloth());

  EXPECT_TRUE(m.finite);
  EXPECT_LT(rss_end - rss_after_warmup, 1024)
      << "RSS after warm-up " << rss_after_warmup << " KiB, at the end " << rss_end;
  EXPECT_EQ(c.datagrams, s->decoded() + flood_datagrams);
  EXPECT_EQ(c.control, sent_allowed);
  EXPECT_EQ(c.rejected, sent_rejected);
  EXPECT_EQ(c.malformed, 0u);
  EXPECT_EQ(c.queue_dropped, 0u);
  EXPECT_EQ(s->controller().counters().resets,
            s->controller().counters().auto_resets + static_cast<std::int64_t>(requested_resets));
  EXPECT_GT(s->controller().counters().auto_resets, 10) << "tearing hands and idle gaps trigger the rules";
  EXPECT_GE(s->decoded(), 18 * s->replayable()) << "the session looped";
  std::printf("soak: %lld s sim, %llu datagrams, %lld resets (%lld automatic), RSS %ld -> %ld KiB\n",
              static_cast<long long>(s->controller().sim().time_ns() / 1'000'000'000),
              static_cast<unsigned long long>(c.datagrams), static_cast<long long>(s->controller().counters().resets),
              static_cast<long long>(s->controller().counters().auto_resets), rss_after_warmup, rss_end);
}

// The stability suite's hour: the default scene with a
// recorded Kinect session replayed back to back for one hour of sim time, every knob at
// its default, hands tearing. It must stay finite, in the box and bounded, with exactly
// the substeps an hour has and flat memory.
TEST(Soak, AnHourOfARecordedSessionInALoopStaysFiniteAndBounded) {
#ifndef NDEBUG
  GTEST_SKIP() << "the soak runs in Release builds (tools/test builds Release)";
#endif
  util::Logger log(util::LogLevel::error);
  // The defaults, except that hands tear, and the torn-fraction reset is stricter than its
  // 0.5 so the cloth is mended every few passes instead of ending the hour as rags.
  const config::LoadResult cfg = config::load("", {"mapping.kinectv2.action=tear", "reset.torn_fraction=0.1"});
  ASSERT_TRUE(cfg.ok());
  const config::Config& c = cfg.config;
  std::string error;
  const std::string file = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/reenter.kinectv2osc.pcap";
  auto s = ReplaySession::open(file, c, log, error);
  ASSERT_TRUE(s) << error;
  const std::int64_t pass = s->last_packet_ns() + 1'000'000'000;
  const std::int64_t hour = 3'600'000'000'000;
  const double lo = c.sim.world.margin;
  const double hi_x = c.sim.world.width - c.sim.world.margin, hi_y = c.sim.world.height - c.sim.world.margin;
  std::int64_t next_pass = pass;
  long rss_after_warmup = -1;
  double worst_mean_displacement = 0.0;
  std::int64_t passes = 1;
  while (s->controller().sim().time_ns() < hour) {
    if (s->controller().sim().time_ns() >= next_pass) {
      ASSERT_TRUE(s->rewind(next_pass, error)) << error;
      next_pass += pass;
      ++passes;
    }
    s->substep();
    if (s->controller().sim().counters().substeps % 200 == 0) {
      const sim::ClothMetrics m = sim::measure(s->controller().sim().cloth());
      const double t = static_cast<double>(s->controller().sim().time_ns()) * 1e-9;
      ASSERT_TRUE(m.finite) << "at " << t << " s";
      ASSERT_GE(m.bbox[0], lo) << "at " << t << " s";
      ASSERT_GE(m.bbox[1], lo) << "at " << t << " s";
      ASSERT_LE(m.bbox[2], hi_x) << "at " << t << " s";
      ASSERT_LE(m.bbox[3], hi_y) << "at " << t << " s";
      worst_mean_displacement = std::max(worst_mean_displacement, m.mean_displacement);
    }
    if (rss_after_warmup < 0 && s->controller().sim().time_ns() >= 120'000'000'000) rss_after_warmup = rss_kib();
  }
  const long rss_end = rss_kib();
  const auto& sim = s->controller().sim();
  EXPECT_EQ(sim.time_ns(), hour);
  EXPECT_EQ(sim.counters().substeps, hour / c.sim.step.timestep_ns);
  EXPECT_TRUE(sim::measure(sim.cloth()).finite);
  EXPECT_GT(passes, 60) << "the session looped";
  EXPECT_GT(sim.counters().tears_total, 0u) << "the hands tore the cloth";
  EXPECT_GT(s->controller().counters().auto_resets, 0) << "and the auto-reset mended it";
  EXPECT_EQ(s->handoff().counters().malformed, 0u);
  EXPECT_EQ(s->handoff().counters().queue_dropped, 0u);
  // Bounded: the cloth as a whole never wanders off (the box is 800 px across).
  EXPECT_LT(worst_mean_displacement, 400.0);
  EXPECT_LT(rss_end - rss_after_warmup, 1024)
      << "RSS after warm-up " << rss_after_warmup << " KiB, at the end " << rss_end;
  std::printf(
      "hour soak: %lld passes of %s, %llu tears, %lld auto-resets, worst mean displacement %.1f px, RSS %ld -> %ld "
      "KiB\n",
      static_cast<long long>(passes), file.c_str(), static_cast<unsigned long long>(sim.counters().tears_total),
      static_cast<long long>(s->controller().counters().auto_resets), worst_mean_displacement, rss_after_warmup,
      rss_end);
}

}  // namespace
}  // namespace curtain::app
