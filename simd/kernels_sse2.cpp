// simd/kernels_sse2.cpp — the kernels for SSE2 (4 joints per step), compiled with -msse2 (simd/simd.cmake).
#define VELA_KERNEL_TU 1
#define VELA_ISA_SUFFIX sse2
#include "simd/xsimd_isolated.h"
// (xsimd first: the renaming above must precede every other inclusion of it)
#include "simd/kernels_impl.h"
#include "simd/ops_xsimd.h"

namespace vela::simd {

template <>
struct OpsFor<Sse2Tag> {
  using type = XsimdOps<xsimd::sse2>;
};

template struct Kernels<Sse2Tag>;

}  // namespace vela::simd
