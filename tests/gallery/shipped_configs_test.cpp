// Every config file shipped in config/ loads, and config/default.toml is exactly what
// `curtain config --print-defaults` prints (so the documented defaults cannot drift).
#include <gtest/gtest.h>

#include <filesystem>

#include "curtain/config/load.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/simulation.hpp"
#include "tests/support/process.hpp"

namespace curtain::config {
namespace {

const std::string kConfigDir = std::string(CURTAIN_SOURCE_DIR) + "/config";

TEST(ShippedConfigs, EveryFileLoadsAndPassesCheckConfig) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kConfigDir)) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    const LoadResult r = load(entry.path().string(), {});
    EXPECT_TRUE(r.ok()) << entry.path() << ": " << (r.errors.empty() ? "" : r.errors.front().str());
    const auto cli = testing::run_process({testing::curtain_bin(), "check-config", entry.path().string()});
    EXPECT_EQ(cli.exit_code, 0) << cli.err;
  }
  EXPECT_GE(files, 4);
}

TEST(ShippedConfigs, DefaultFileIsThePrintedDefaults) {
  EXPECT_EQ(testing::read_file(kConfigDir + "/default.toml"), print_defaults())
      << "regenerate it: build/bin/curtain config --print-defaults > config/default.toml";
}

TEST(ShippedConfigs, TheKeyTableInDocsIsTheGeneratedOne) {
  const std::string doc = testing::read_file(std::string(CURTAIN_SOURCE_DIR) + "/docs/config.md");
  const std::string table = print_markdown_table();
  ASSERT_GE(doc.size(), table.size());
  EXPECT_EQ(doc.substr(doc.size() - table.size()), table)
      << "regenerate docs/config.md from `build/bin/curtain config --markdown` (see its header)";
}

TEST(ShippedConfigs, SynapseWallPushesOnlyWithAnExtendedHandAndIsGentle) {
  const LoadResult r = load(kConfigDir + "/synapse-wall.toml", {});
  ASSERT_TRUE(r.ok());
  const auto& m = r.config.input.mappings[static_cast<std::size_t>(input::Dialect::synapse)];
  EXPECT_EQ(m.gate, input::GateMode::torso_distance);
  EXPECT_GT(m.gate_min_m, 0.2f);
  EXPECT_LT(r.config.sim.pointer.force_scale, 1.0f);
  EXPECT_EQ(r.config.input.osc.ports, std::vector<int>{12345});
  EXPECT_FALSE(r.config.input.mappings[static_cast<std::size_t>(input::Dialect::osceleton)].enabled);
}

// "Fixed at the rail and on the floor", literally: the bottom row's pins sit on the floor
// line (world.height - world.margin) at build and after a long run with gravity and a hand
// pushing along the bottom of the curtain.
TEST(ShippedConfigs, SynapseWallIsFixedAtTheRailAndOnTheFloor) {
  const LoadResult r = load(kConfigDir + "/synapse-wall.toml", {});
  ASSERT_TRUE(r.ok());
  const sim::SimDef& def = r.config.sim;
  EXPECT_EQ(def.cloth.pin, sim::PinMode::top_floor);
  const float floor_y = def.world.height - def.world.margin;
  sim::Simulation sim(def, 2);
  sim::InlineExecutor exec;
  for (std::int64_t t = 0; t <= 3'000'000'000; t += 33'333'333) {
    sim::PointerSample s;
    s.time_ns = t;
    s.x = 100.0f + 440.0f * static_cast<float>(t) / 3e9f;
    s.y = floor_y - 10.0f;
    s.strength = def.pointer.force_scale;
    sim.push(s);
  }
  auto expect_fixed = [&](const char* when) {
    const sim::Cloth& c = sim.cloth();
    EXPECT_GT(c.pinned_count(), 0u);
    for (int col = 0; col < c.columns(); ++col) {
      const std::size_t bottom = c.slot(c.rows() - 1, col), top = c.slot(0, col);
      if (c.inv_mass[bottom] == 0.0f) {
        EXPECT_EQ(c.y[bottom], floor_y) << when << " column " << col;
      }
      if (c.inv_mass[top] == 0.0f) {
        EXPECT_EQ(c.y[top], def.cloth.top) << when << " column " << col;
      }
    }
    EXPECT_EQ(c.inv_mass[c.slot(c.rows() - 1, 0)], 0.0f) << "both ends of the floor edge are pinned";
    EXPECT_EQ(c.inv_mass[c.slot(c.rows() - 1, c.columns() - 1)], 0.0f);
  };
  expect_fixed("at start");
  for (int i = 0; i < 400; ++i) sim.substep(exec);
  EXPECT_GT(sim::measure(sim.cloth()).mean_displacement, 0.1) << "the hand moved the curtain";
  expect_fixed("after 6 s");
}

TEST(ShippedConfigs, MultiBridgeListensToOsceletonAndKinectV2) {
  const LoadResult r = load(kConfigDir + "/multi-bridge.toml", {});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config.input.osc.ports, (std::vector<int>{12345, 7110}));
  EXPECT_TRUE(r.config.input.mappings[static_cast<std::size_t>(input::Dialect::osceleton)].enabled);
  EXPECT_TRUE(r.config.input.mappings[static_cast<std::size_t>(input::Dialect::kinectv2)].enabled);
  EXPECT_FALSE(r.config.input.mappings[static_cast<std::size_t>(input::Dialect::synapse)].enabled);
}

TEST(ShippedConfigs, TuioTableHasNoGravity) {
  const LoadResult r = load(kConfigDir + "/tuio-table.toml", {});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.config.sim.step.gravity_enabled);
  EXPECT_EQ(r.config.input.osc.ports, std::vector<int>{3333});
}

}  // namespace
}  // namespace curtain::config
