// libFuzzer target: the decode entry for one UDP payload (OscInput::decode), with the scan-versus-oscpack check. The checks are in targets.cpp.
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = curtain::fuzz::check_decode(data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "decode_fuzz: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
