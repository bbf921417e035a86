// The one-lane kernels: kernels-inl.hpp on Highway's HWY_SCALAR target, built with the
// auto-vectoriser off (server/sim/CMakeLists.txt), so `sim.simd = "scalar"` runs the
// same code as every vector target without any vector instruction: the reference the
// others are compared with.
#define HWY_COMPILE_ONLY_SCALAR
#include "kernels-inl.hpp"

namespace curtain::sim {

const Kernels& scalar_kernels() { return N_SCALAR::kTable; }

}  // namespace curtain::sim
