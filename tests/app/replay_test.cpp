// Replaying the recorded Kinect v2 sessions (tests/data/sessions) pins behaviour: each
// has a golden state_hash and sanity checks. Runs in process, through ReplaySession, the
// same code `curtain replay` uses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "curtain/app/replay_session.hpp"
#include "curtain/app/state_file.hpp"
#include "curtain/config/load.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/simd.hpp"

namespace curtain::app {
namespace {

std::string session(const std::string& name) {
  return std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/" + name + ".pcap";
}

struct Replayed {
  std::uint64_t hash = 0;
  sim::ClothMetrics metrics;
  input::SourceCounters sources;
  input::OscCounters osc;
  std::int64_t substeps = 0;
};

Replayed replay(const std::string& file, const std::vector<std::string>& sets = {}, double tail_s = 1.0) {
  util::Logger log(util::LogLevel::warn);
  const config::LoadResult cfg = config::load("", sets);
  EXPECT_TRUE(cfg.ok());
  std::string error;
  auto s = ReplaySession::open(file, cfg.config, log, error);
  EXPECT_TRUE(s) << error;
  if (!s) return {};
  const std::int64_t h = cfg.config.sim.step.timestep_ns;
  const std::int64_t end = s->last_packet_ns() + static_cast<std::int64_t>(tail_s * 1e9);
  while (s->controller().sim().time_ns() < end) s->substep();
  s->handoff().expire(s->controller().sim().time_ns());
  Replayed r;
  r.hash = sim::state_hash(s->controller().sim().cloth());
  r.metrics = sim::measure(s->controller().sim().cloth());
  r.sources = s->handoff().source_counters();
  r.osc = s->handoff().counters();
  r.substeps = s->controller().sim().counters().substeps;
  (void)h;
  return r;
}

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

struct Golden {
  const char* name;
  input::Dialect dialect;
  const char* hash;
  std::uint64_t seen;         // distinct sources
  std::uint64_t appearances;  // entries and re-entries
};
// Its name in ctest's (a parameter gtest cannot print shows as its bytes, pointers and all,
// and the test's name would change with every build).
void PrintTo(const Golden& g, std::ostream* os) { *os << g.name; }

// Pinned with the default config. Physics, decoding or filtering changes move them;
// that is what they are for.
const Golden kGolden[] = {
    {"armsup.synapse", input::Dialect::synapse, "57d3b4071394efc9", 2, 2},
    {"armsup.osceleton", input::Dialect::osceleton, "e49a4f301f0011a2", 2, 2},
    {"armsup.tuio", input::Dialect::tuio, "b447bc793e3acbe6", 2, 2},
    {"armsup.kinectv2osc", input::Dialect::kinectv2, "66bc88f1645afb2d", 2, 2},
    {"closeup.synapse", input::Dialect::synapse, "0992eb045d160476", 2, 2},
    {"closeup.osceleton", input::Dialect::osceleton, "36b8b3af4434de23", 2, 2},
    {"closeup.tuio", input::Dialect::tuio, "bf9431b9f1421399", 2, 2},
    {"closeup.kinectv2osc", input::Dialect::kinectv2, "6e656d427cc93e16", 2, 2},
    // One person, four appearances. Synapse has no user id: the same two hands come back.
    {"reenter.synapse", input::Dialect::synapse, "5a98c60ab39aeae1", 2, 8},
    {"reenter.osceleton", input::Dialect::osceleton, "656d8782801aa3e1", 8, 8},
    {"reenter.tuio", input::Dialect::tuio, "39ef7e4454af1d8f", 8, 8},
    {"reenter.kinectv2osc", input::Dialect::kinectv2, "356e34f443e20957", 8, 8},
};

class Sessions : public ::testing::TestWithParam<Golden> {};

TEST_P(Sessions, ReplayEndsInTheGoldenStateWithSaneCounters) {
  const Golden& g = GetParam();
  const Replayed r = replay(session(g.name));
  EXPECT_EQ(hex(r.hash), g.hash);
  EXPECT_TRUE(r.metrics.finite);
  EXPECT_EQ(r.metrics.links_alive, r.metrics.links_total)
      << "real hands at gallery speed do not tear the default curtain";
  EXPECT_GT(r.metrics.mean_displacement, 5.0) << "the hands moved the curtain";
  EXPECT_EQ(r.sources.seen, g.seen);
  EXPECT_EQ(r.sources.by_dialect[static_cast<std::size_t>(g.dialect)], g.seen);
  EXPECT_EQ(r.sources.appearances, g.appearances);
  EXPECT_EQ(r.sources.active, 0u) << "everyone has left by the end";
  EXPECT_EQ(r.osc.malformed, 0u);
  EXPECT_EQ(r.osc.unknown, 0u);
  EXPECT_GT(r.osc.messages, 100u);
}

TEST_P(Sessions, ReplayIsDeterministic) {
  const Golden& g = GetParam();
  EXPECT_EQ(replay(session(g.name)).hash, replay(session(g.name)).hash);
}

// A recording replays to its golden hash on every vector target this CPU runs (the
// default above takes the best), so on every machine.
TEST_P(Sessions, EveryVectorTargetReplaysToTheGoldenState) {
  const Golden& g = GetParam();
  for (const sim::SimdTarget t : sim::available_simd_targets()) {
    const std::string name(sim::simd_target_name(t));
    EXPECT_EQ(hex(replay(session(g.name), {"sim.simd=" + name}).hash), g.hash) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Recorded, Sessions, ::testing::ValuesIn(kGolden), [](const auto& test) {
  std::string n = test.param.name;
  for (char& c : n) {
    if (c == '.') c = '_';
  }
  return n;
});

// Re-entry never throws the cloth: a source that reappears far from where it left is
// placed there without motion, and the cloth never moves faster than the hands do.
TEST(Reentry, FourAppearancesAndNoThrowOnReentry) {
  for (const char* name : {"reenter.synapse", "reenter.osceleton", "reenter.tuio", "reenter.kinectv2osc"}) {
    util::Logger log(util::LogLevel::warn);
    const config::LoadResult cfg = config::load("", {});
    std::string error;
    auto s = ReplaySession::open(session(name), cfg.config, log, error);
    ASSERT_TRUE(s) << error;
    std::vector<bool> was_active(s->controller().sim().pointers().tracks().size(), false);
    std::map<std::uint32_t, int> entries;
    float fastest = 0.0f;
    const std::int64_t end = s->last_packet_ns() + 1'000'000'000;
    while (s->controller().sim().time_ns() < end) {
      s->substep();
      const auto& tracks = s->controller().sim().pointers().tracks();
      for (std::uint32_t i = 0; i < tracks.size(); ++i) {
        if (tracks[i].active && !was_active[i]) {
          ++entries[i];
          // The substep it (re)appeared in delivered no motion.
          EXPECT_EQ(tracks[i].x, tracks[i].target_x) << name;
          EXPECT_EQ(tracks[i].y, tracks[i].target_y) << name;
        }
        was_active[i] = tracks[i].active;
      }
      const sim::Cloth& c = s->controller().sim().cloth();
      for (std::size_t p = 0; p < c.particle_count(); ++p) {
        fastest = std::max({fastest, std::fabs(c.x[p] - c.prev_x[p]), std::fabs(c.y[p] - c.prev_y[p])});
      }
    }
    int total = 0;
    for (auto& [slot, n] : entries) total += n;
    EXPECT_EQ(total, 8) << name << ": two hands, four appearances each";
    // 2 m/s hands at most (the sessions' p95) map to about 10 px per 15 ms substep.
    EXPECT_LT(fastest, 25.0f) << name << ": the cloth was thrown";
  }
}

TEST(Filters, OneEuroAndDeadZoneRemoveAStillHandsJitter) {
  // closeup: HandLeft is still from 11.70 s to 12.67 s (2.5 mm sd); sessions README.
  // Returns the pointer's path length and how much of it went nowhere (path minus net
  // displacement): jitter is back-and-forth, a still hand's slow drift is not.
  struct Motion {
    double path = 0.0, zigzag = 0.0;
  };
  auto motion_in_still_window = [](const std::vector<std::string>& sets) {
    util::Logger log(util::LogLevel::warn);
    const config::LoadResult cfg = config::load("", sets);
    std::string error;
    auto s = ReplaySession::open(session("closeup.kinectv2osc"), cfg.config, log, error);
    EXPECT_TRUE(s) << error;
    double path = 0.0;
    std::vector<float> last_x(80, NAN), last_y(80, NAN), first_x(80, NAN), first_y(80, NAN);
    while (s->controller().sim().time_ns() < 12'670'000'000LL) {
      s->substep();
      if (s->controller().sim().time_ns() < 11'800'000'000LL) continue;
      const auto& tracks = s->controller().sim().pointers().tracks();
      for (std::uint32_t i = 0; i < tracks.size(); ++i) {
        if (!tracks[i].active || s->handoff().dialect_of_slot(i) != input::Dialect::kinectv2) continue;
        if (!std::isnan(last_x[i])) path += std::hypot(tracks[i].x - last_x[i], tracks[i].y - last_y[i]);
        if (std::isnan(first_x[i])) {
          first_x[i] = tracks[i].x;
          first_y[i] = tracks[i].y;
        }
        last_x[i] = tracks[i].x;
        last_y[i] = tracks[i].y;
      }
    }
    double net = 0.0;
    for (std::size_t i = 0; i < last_x.size(); ++i) {
      if (!std::isnan(first_x[i])) net += std::hypot(last_x[i] - first_x[i], last_y[i] - first_y[i]);
    }
    return Motion{path, path - net};
  };
  // Left hand only, so the moving right hand does not count.
  const std::vector<std::string> left = {"mapping.kinectv2.joints=[\"HandLeft\"]"};
  std::vector<std::string> raw = left;
  raw.push_back("mapping.kinectv2.filter_min_cutoff_hz=0");
  raw.push_back("mapping.kinectv2.dead_zone_px=0");
  const Motion unfiltered = motion_in_still_window(raw);
  const Motion filtered = motion_in_still_window(left);
  EXPECT_GT(unfiltered.zigzag, 4.0) << "the recorded jitter shakes an unfiltered pointer";
  EXPECT_LT(filtered.zigzag, 0.05 * unfiltered.zigzag)
      << "filtered: " << filtered.zigzag << " px, raw: " << unfiltered.zigzag << " px of back-and-forth";
  EXPECT_LT(filtered.path, 0.3 * unfiltered.path) << "what is left is the hand's slow drift";
}

TEST(ForceScale, TheSameInputWithAQuarterForceDisplacesLess) {
  const Replayed full = replay(session("armsup.kinectv2osc"));
  const Replayed quarter = replay(session("armsup.kinectv2osc"), {"pointer.force_scale=0.25"});
  const Replayed mapping = replay(session("armsup.kinectv2osc"), {"mapping.kinectv2.force_scale=0.25"});
  const Replayed at_rest = replay(session("armsup.kinectv2osc"), {"mapping.kinectv2.enabled=false"});
  const double moved_full = full.metrics.mean_displacement - at_rest.metrics.mean_displacement;
  const double moved_quarter = quarter.metrics.mean_displacement - at_rest.metrics.mean_displacement;
  EXPECT_GT(moved_full, 20.0);
  EXPECT_LT(moved_quarter, 0.6 * moved_full) << "full " << moved_full << " quarter " << moved_quarter;
  EXPECT_EQ(quarter.hash, mapping.hash) << "global and per-mapping scale multiply the same way";
}

TEST(Replay, PcapngGivesTheSameStateAsPcap) {
  const std::string ng = std::string(::testing::TempDir()) + "/armsup.osceleton.pcapng";
  const std::string cmd = "editcap -F pcapng '" + session("armsup.osceleton") + "' '" + ng + "' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "editcap is not installed";
  EXPECT_EQ(replay(ng).hash, replay(session("armsup.osceleton")).hash);
}

TEST(Replay, LoopedSessionKeepsGoingWithRewind) {
  util::Logger log(util::LogLevel::warn);
  const config::LoadResult cfg = config::load("", {});
  std::string error;
  auto s = ReplaySession::open(session("armsup.tuio"), cfg.config, log, error);
  ASSERT_TRUE(s);
  const std::int64_t pass = s->last_packet_ns() + 500'000'000;
  for (int k = 0; k < 3; ++k) {
    while (s->controller().sim().time_ns() < (k + 1) * pass) s->substep();
    ASSERT_TRUE(s->rewind((k + 1) * pass, error)) << error;
  }
  EXPECT_EQ(s->decoded(), 3 * s->replayable());
  EXPECT_EQ(s->handoff().source_counters().appearances, 6u);
}

}  // namespace
}  // namespace curtain::app
