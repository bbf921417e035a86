// Every saved fuzz input (the seed corpora and every input that once broke something) through the same
// checks the fuzzers run, in the ordinary build: a reintroduced bug fails here even
// where no fuzzer runs. Layout: tests/fuzz/{corpus,regressions}/{decode,pcap,config,monitor,image}/.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/targets.hpp"

namespace curtain::fuzz {
namespace {

namespace fs = std::filesystem;

using Check = std::string (*)(const std::uint8_t*, std::size_t);

std::vector<fs::path> inputs(const std::string& kind, const std::string& target) {
  std::vector<fs::path> out;
  const fs::path dir = fs::path(CURTAIN_FUZZ_DIR) / kind / target;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != "README.md") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void run_all(const std::string& kind, const std::string& target, Check check, std::size_t at_least) {
  const auto files = inputs(kind, target);
  EXPECT_GE(files.size(), at_least) << kind << "/" << target << " is missing inputs";
  for (const auto& f : files) {
    const auto b = bytes_of(f);
    EXPECT_EQ(check(b.data(), b.size()), "") << f.filename().string();
  }
}

TEST(FuzzCorpus, DecodeSeeds) { run_all("corpus", "decode", check_decode, 100); }
TEST(FuzzCorpus, DecodeRegressions) { run_all("regressions", "decode", check_decode, 1); }
TEST(FuzzCorpus, CaptureSeeds) { run_all("corpus", "pcap", check_capture, 5); }
TEST(FuzzCorpus, CaptureRegressions) { run_all("regressions", "pcap", check_capture, 1); }
TEST(FuzzCorpus, ConfigSeeds) { run_all("corpus", "config", check_config, 5); }
TEST(FuzzCorpus, ConfigRegressions) { run_all("regressions", "config", check_config, 1); }
TEST(FuzzCorpus, MonitorSeeds) { run_all("corpus", "monitor", check_monitor, 60); }
// Monitor's printer runs after the decode entry, so the decode regressions are its too.
TEST(FuzzCorpus, MonitorOnTheDecodeRegressions) { run_all("regressions", "decode", check_monitor, 1); }
// None yet (the printer had no finding when the target came): 0 required, not 1.
TEST(FuzzCorpus, MonitorRegressions) { run_all("regressions", "monitor", check_monitor, 0); }
TEST(FuzzCorpus, ImageSeeds) { run_all("corpus", "image", check_image, 20); }
TEST(FuzzCorpus, ImageRegressions) { run_all("regressions", "image", check_image, 1); }

}  // namespace
}  // namespace curtain::fuzz
