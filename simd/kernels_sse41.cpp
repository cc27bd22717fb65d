// simd/kernels_sse41.cpp — the kernels for SSE4.1 (4 joints per step), compiled with -msse4.1
// (simd/simd.cmake).
#define VELA_KERNEL_TU 1
#define VELA_ISA_SUFFIX sse41
#include "simd/xsimd_isolated.h"
// (xsimd first: the renaming above must precede every other inclusion of it)
#include "simd/kernels_impl.h"
#include "simd/ops_xsimd.h"

namespace vela::simd {

template <>
struct OpsFor<Sse41Tag> {
  using type = XsimdOps<xsimd::sse4_1>;
};

template struct Kernels<Sse41Tag>;

}  // namespace vela::simd
