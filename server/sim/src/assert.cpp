#include "curtain/sim/assert.hpp"

#include <cstdio>
#include <cstdlib>

namespace curtain::sim {

bool asserts_compiled_in() { return kAssertsEnabled; }

namespace detail {

void invariant_failed(const char* file, int line, const char* check, std::string_view message) noexcept {
  std::fprintf(stderr, "%s:%d: sim invariant failed: %s: %.*s\n", file, line, check, static_cast<int>(message.size()),
               message.data());
  std::fflush(stderr);
  std::abort();
}

}  // namespace detail
}  // namespace curtain::sim
