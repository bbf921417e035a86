// Every config file shipped in config/ loads, and config/default.toml is exactly what
// `curtain config --print-defaults` prints (so the documented defaults cannot drift).
#include <gtest/gtest.h>

#include <filesystem>

#include "config/load.hpp"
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
  EXPECT_EQ(r.config.sim.cloth.pin, sim::PinMode::top_bottom);
  EXPECT_LT(r.config.sim.pointer.force_scale, 1.0f);
  EXPECT_EQ(r.config.input.osc.ports, std::vector<int>{12345});
  EXPECT_FALSE(r.config.input.mappings[static_cast<std::size_t>(input::Dialect::osceleton)].enabled);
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
