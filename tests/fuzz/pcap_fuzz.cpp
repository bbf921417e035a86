// libFuzzer target: a whole capture file as `curtain replay` reads it. The checks are in targets.cpp.
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = curtain::fuzz::check_capture(data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "pcap_fuzz: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
