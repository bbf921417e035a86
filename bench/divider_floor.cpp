// The floor under the relaxation pass: a link costs one exact square root and one exact
// division (the same bits on every vector target rule out approximate reciprocals), and
// both run on the core's divider. This measures that work alone, per lane, for 256-bit
// and 512-bit vectors, with eight independent chains so that only throughput counts
// (docs/performance.md, What bounds the relaxation). x86-64 only.
#include <benchmark/benchmark.h>

#if defined(__x86_64__)
// GCC 12's _mm512_sqrt_ps starts from _mm512_undefined_ps, which -Wmaybe-uninitialized
// takes for a read of an uninitialised value.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

namespace {

constexpr int kChains = 8;

__attribute__((target("avx2"))) void sqrt_and_divide_256(benchmark::State& state) {
  if (!__builtin_cpu_supports("avx2")) {
    state.SkipWithError("no AVX2 on this CPU");
    return;
  }
  __m256 chain[kChains];
  const __m256 divisor = _mm256_set1_ps(1.0000001f);
  for (int i = 0; i < kChains; ++i) chain[i] = _mm256_set1_ps(2.0f + static_cast<float>(i));
  for (auto _ : state) {
    for (int i = 0; i < kChains; ++i) chain[i] = _mm256_div_ps(_mm256_sqrt_ps(chain[i]), divisor);
    benchmark::DoNotOptimize(chain);
  }
  state.SetItemsProcessed(state.iterations() * kChains * 8);
}

__attribute__((target("avx512f"))) void sqrt_and_divide_512(benchmark::State& state) {
  if (!__builtin_cpu_supports("avx512f")) {
    state.SkipWithError("no AVX-512 on this CPU");
    return;
  }
  __m512 chain[kChains];
  const __m512 divisor = _mm512_set1_ps(1.0000001f);
  for (int i = 0; i < kChains; ++i) chain[i] = _mm512_set1_ps(2.0f + static_cast<float>(i));
  for (auto _ : state) {
    for (int i = 0; i < kChains; ++i) chain[i] = _mm512_div_ps(_mm512_sqrt_ps(chain[i]), divisor);
    benchmark::DoNotOptimize(chain);
  }
  state.SetItemsProcessed(state.iterations() * kChains * 16);
}

}  // namespace

// items_per_second is lanes per second: 1e9 / it is the floor in ns per link.
BENCHMARK(sqrt_and_divide_256);
BENCHMARK(sqrt_and_divide_512);
#endif

BENCHMARK_MAIN();
