// libFuzzer's entry point. Built once per target, with CURTAIN_FUZZ_CHECK naming that
// target's check in targets.cpp (check_decode, check_capture, check_config, check_monitor
// or check_image); a check that reports a problem aborts, which libFuzzer records as a
// finding.
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = curtain::fuzz::CURTAIN_FUZZ_CHECK(data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz finding: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
