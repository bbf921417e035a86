#include "curtain/sim/simd.hpp"

#include "kernels.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#elif defined(__aarch64__)
#include <sys/auxv.h>
#endif

namespace curtain::sim {

namespace {

#if defined(__x86_64__) || defined(__i386__)

// What the CPU has and the OS saves, for the features Highway's target attributes enable
// (set_macros-inl.h: HWY_TARGET_STR_*; AES and CLMUL are not among them, as the build
// defines HWY_DISABLE_PCLMUL_AES). A target runs only when all of its features are there.
struct X86Features {
  bool sse4 = false, avx2 = false, avx512 = false;
};

bool bit(unsigned reg, int n) { return (reg >> n) & 1u; }

X86Features x86_features() {
  X86Features f;
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return f;
  const unsigned ecx1 = c;
  f.sse4 = bit(d, 25) && bit(d, 26) && bit(ecx1, 0) && bit(ecx1, 9) && bit(ecx1, 19) && bit(ecx1, 20);
  // The OS must save the YMM (and for AVX-512 the opmask and ZMM) registers: XCR0.
  unsigned xcr0 = 0;
  if (bit(ecx1, 27)) {  // OSXSAVE
    unsigned hi = 0;
    __asm__("xgetbv" : "=a"(xcr0), "=d"(hi) : "c"(0));
  }
  const bool os_avx = (xcr0 & 0x6u) == 0x6u;
  const bool os_avx512 = (xcr0 & 0xe6u) == 0xe6u;
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return f;
  const unsigned ebx7 = b;
  // AVX (ecx1 28), FMA (12), F16C (29); BMI1 (ebx7 3), AVX2 (5), BMI2 (8).
  f.avx2 = f.sse4 && os_avx && bit(ecx1, 28) && bit(ecx1, 12) && bit(ecx1, 29) && bit(ebx7, 3) && bit(ebx7, 5) &&
           bit(ebx7, 8);
  // AVX-512 F (16), DQ (17), BW (30), VL (31).
  f.avx512 = f.avx2 && os_avx512 && bit(ebx7, 16) && bit(ebx7, 17) && bit(ebx7, 30) && bit(ebx7, 31);
  return f;
}

bool cpu_runs(SimdTarget t) {
  const X86Features f = x86_features();
  switch (t) {
    case SimdTarget::scalar:
    case SimdTarget::sse2:  // every x86-64 CPU
      return true;
    case SimdTarget::sse4:
      return f.sse4;
    case SimdTarget::avx2:
      return f.avx2;
    case SimdTarget::avx512:
      return f.avx512;
    default:
      return false;
  }
}

#elif defined(__aarch64__)

// Linux's hardware capability bits (asm/hwcap.h), spelled out so older headers build.
constexpr unsigned long kHwcapSve = 1ul << 22;
constexpr unsigned long kHwcap2Sve2 = 1ul << 1;
constexpr unsigned long kHwcap2SveAes = 1ul << 2;

bool cpu_runs(SimdTarget t) {
  switch (t) {
    case SimdTarget::scalar:
    case SimdTarget::neon:
      // Advanced SIMD is part of every aarch64 CPU. Highway compiles its NEON target with
      // +crypto, for AES and polynomial-multiply intrinsics these kernels never call (the
      // disassembly check holds none), so a CPU without them (a Raspberry Pi 4) runs it.
      return true;
    case SimdTarget::sve:
      return (getauxval(AT_HWCAP) & kHwcapSve) != 0;
    case SimdTarget::sve2:
      // Highway's SVE2 target is compiled with +sve2-aes, so it needs that too.
      return (getauxval(AT_HWCAP) & kHwcapSve) != 0 && (getauxval(AT_HWCAP2) & kHwcap2Sve2) != 0 &&
             (getauxval(AT_HWCAP2) & kHwcap2SveAes) != 0;
    default:
      return false;
  }
}

#else

bool cpu_runs(SimdTarget t) { return t == SimdTarget::scalar; }

#endif

}  // namespace

std::string_view simd_target_name(SimdTarget target) {
  for (const SimdTargetName& n : kSimdTargetNames) {
    if (n.target == target) return n.name;
  }
  return "?";
}

std::optional<SimdTarget> parse_simd_target(std::string_view name) {
  for (const SimdTargetName& n : kSimdTargetNames) {
    if (n.name == name) return n.target;
  }
  return std::nullopt;
}

std::vector<SimdTarget> built_simd_targets() {
  std::vector<SimdTarget> out;
  for (const SimdTargetName& n : kSimdTargetNames) {
    if (n.target != SimdTarget::automatic && kernels_built(n.target)) out.push_back(n.target);
  }
  return out;
}

std::vector<SimdTarget> available_simd_targets() {
  std::vector<SimdTarget> out;
  for (SimdTarget t : built_simd_targets()) {
    if (cpu_runs(t)) out.push_back(t);
  }
  return out;
}

bool simd_target_available(SimdTarget target) {
  if (target == SimdTarget::automatic) return true;
  return kernels_built(target) && cpu_runs(target);
}

SimdTarget resolve_simd_target(SimdTarget requested) {
  if (requested != SimdTarget::automatic && simd_target_available(requested)) return requested;
  return available_simd_targets().front();
}

}  // namespace curtain::sim
