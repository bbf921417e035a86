// Which vector instructions the step's kernels run on: the targets this binary holds,
// which of them this CPU runs, and the names sim.simd and `curtain bench --simd` use.
// The choice travels in the settings (StepDef::simd) and is resolved once per def
// (StepConstants::from); nothing here is global state.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "curtain/sim/sim_def.hpp"

namespace curtain::sim {

struct SimdTargetName {
  SimdTarget target;
  std::string_view name;
};
// Every value with its key name, best first within an architecture; "auto" first.
inline constexpr std::array<SimdTargetName, 9> kSimdTargetNames{{
    {SimdTarget::automatic, "auto"},
    {SimdTarget::avx512, "avx512"},
    {SimdTarget::avx2, "avx2"},
    {SimdTarget::sse4, "sse4"},
    {SimdTarget::sse2, "sse2"},
    {SimdTarget::sve2, "sve2"},
    {SimdTarget::sve, "sve"},
    {SimdTarget::neon, "neon"},
    {SimdTarget::scalar, "scalar"},
}};

std::string_view simd_target_name(SimdTarget target);
std::optional<SimdTarget> parse_simd_target(std::string_view name);

// The targets this binary was built with for its architecture, best first, scalar last.
std::vector<SimdTarget> built_simd_targets();
// Those of them this CPU runs (and its OS enables), best first; never empty (scalar).
std::vector<SimdTarget> available_simd_targets();
// True for automatic and for every target available_simd_targets() lists.
bool simd_target_available(SimdTarget target);
// automatic -> the best available target; an available target -> itself; anything else
// (a def that skipped validation) -> the best available target too.
SimdTarget resolve_simd_target(SimdTarget requested);

}  // namespace curtain::sim
