// The kernels for every vector target of this architecture (Highway's foreach_target
// compiles kernels-inl.hpp once per target, each with its own instruction set), and the
// lookup from a SimdTarget to its table. Which targets are compiled is set in
// server/sim/CMakeLists.txt (HWY_DISABLED_TARGETS); this file must be built without
// -march flags, or the targets below the flag's would be left out.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels-inl.hpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels-inl.hpp"  // IWYU pragma: keep

#if HWY_ONCE
#include <span>

namespace curtain::sim {

namespace {

// The tables of the targets built, best first (HWY_TARGETS' order: lower bits are better);
// Highway's own fallback target (SCALAR or EMU128) is compiled here but not listed: the
// scalar reference has a translation unit of its own (kernels_scalar.cpp).
//
// The x86-64 baseline, sim.simd = "sse2", is Highway's SSSE3 target: Highway 1.0.3 has
// no SSE2 target, its 128-bit emulation compiles these kernels to scalar code, and the
// SSSE3 target's code for them holds only SSE and SSE2 instructions, so every x86-64
// CPU runs it. tests/sim/check_instructions.sh fails the build's tests if a compiler
// ever puts an SSSE3 or later instruction into it.
std::span<const Kernels* const> built_tables() {
  static const Kernels* const tables[] = {
#if HWY_TARGETS & HWY_AVX3
    &N_AVX3::kTable,
#endif
#if HWY_TARGETS & HWY_AVX2
    &N_AVX2::kTable,
#endif
#if HWY_TARGETS & HWY_SSE4
    &N_SSE4::kTable,
#endif
#if HWY_TARGETS & HWY_SVE2
    &N_SVE2::kTable,
#endif
#if HWY_TARGETS & HWY_SVE
    &N_SVE::kTable,
#endif
#if HWY_TARGETS & HWY_NEON
    &N_NEON::kTable,
#endif
#if HWY_TARGETS & HWY_SSSE3
    &N_SSSE3::kTable,
#endif
  };
  return tables;
}

}  // namespace

bool kernels_built(SimdTarget target) {
  if (target == SimdTarget::scalar) return true;
  for (const Kernels* k : built_tables()) {
    if (k->target == target) return true;
  }
  return false;
}

const Kernels& kernels_for(SimdTarget target) {
  for (const Kernels* k : built_tables()) {
    if (k->target == target) return *k;
  }
  return scalar_kernels();
}

}  // namespace curtain::sim
#endif  // HWY_ONCE
