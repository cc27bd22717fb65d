// simd/kernels_avx512.cpp — the kernels for AVX-512 (16 joints per step), compiled with -mavx512f -mavx512cd
// -mavx512bw -mavx512dq -mavx512vl (simd/simd.cmake).
#define VELA_KERNEL_TU 1
#define VELA_ISA_SUFFIX avx512
#include "simd/xsimd_isolated.h"
// (xsimd first: the renaming above must precede every other inclusion of it)
#include "simd/kernels_impl.h"
#include "simd/ops_xsimd.h"

namespace vela::simd {

template <>
struct OpsFor<Avx512Tag> {
  using type = XsimdOps<xsimd::avx512bw>;
};

template struct Kernels<Avx512Tag>;

}  // namespace vela::simd
