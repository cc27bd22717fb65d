// simd/kernels_scalar.cpp — the kernels in plain C++, one joint per step (Isa::scalar),
// compiled with the baseline flags. No xsimd here.
#define VELA_KERNEL_TU 1
#include "simd/kernels_impl.h"
#include "simd/ops_scalar.h"

namespace vela::simd {

template <>
struct OpsFor<ScalarTag> {
  using type = ScalarOps;
};

template struct Kernels<ScalarTag>;

}  // namespace vela::simd
