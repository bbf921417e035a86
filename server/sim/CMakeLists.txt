# The cloth core: standard library and Highway's headers only. No clock, no sockets, no
# SDL, no threads. Public headers in include/curtain/sim/, sources and the kernels'
# private headers in src/.
add_library(curtain_sim STATIC
  src/assert.cpp
  src/cloth.cpp
  src/cloth_view.cpp
  src/kernels.cpp
  src/kernels_scalar.cpp
  src/metrics.cpp
  src/pointer.cpp
  src/sim_def.cpp
  src/simd.cpp
  src/simulation.cpp
  src/step.cpp
  src/step_checks.cpp
)
target_include_directories(curtain_sim PUBLIC include PRIVATE src)
target_compile_features(curtain_sim PUBLIC cxx_std_20)
# The invariant checks (include/curtain/sim/assert.hpp). PUBLIC: the header-only parts
# (fixed_step.hpp, executor.hpp) check in their users too, and every translation unit of a
# build sees the same definition of them.
if(CURTAIN_SIM_ASSERTS)
  target_compile_definitions(curtain_sim PUBLIC CURTAIN_SIM_ASSERTS=1)
endif()
target_link_libraries(curtain_sim PRIVATE curtain::highway_headers)
curtain_warnings(curtain_sim)
curtain_sim_numerics(curtain_sim)
# The vector targets compiled: x86 AVX-512 (AVX3), AVX2, SSE4 and the SSE2 baseline
# (Highway's SSSE3 target, see kernels.cpp); aarch64 SVE2, SVE and NEON; and the scalar
# reference (kernels_scalar.cpp). Left out: AVX3_DL (nothing for floats), SVE_256 and
# SVE2_128 (fixed-width SVE: the plain SVE targets run there). The kernels use neither
# AES nor CLMUL, so the SSE4 and AVX targets do not require them (simd.cpp checks the
# same features).
target_compile_definitions(curtain_sim PRIVATE
  "HWY_DISABLED_TARGETS=(HWY_AVX3_DL|HWY_SVE_256|HWY_SVE2_128)"
  HWY_DISABLE_PCLMUL_AES)
# The scalar reference must stay one lane: no auto-vectorised loops in it.
set_source_files_properties(src/kernels_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize")

# The sim's own tests reach the kernels (src/kernels.hpp) through this target.
add_library(curtain_sim_internals INTERFACE)
target_include_directories(curtain_sim_internals INTERFACE src)
