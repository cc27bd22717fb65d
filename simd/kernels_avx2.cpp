// simd/kernels_avx2.cpp — the kernels for AVX2 + FMA (8 joints per step), compiled with -mavx2 -mfma
// (simd/simd.cmake).
#define VELA_KERNEL_TU 1
#define VELA_ISA_SUFFIX avx2
#include "simd/xsimd_isolated.h"
// (xsimd first: the renaming above must precede every other inclusion of it)
#include "simd/kernels_impl.h"
#include "simd/ops_xsimd.h"

namespace vela::simd {

template <>
struct OpsFor<Avx2Tag> {
  using type = XsimdOps<xsimd::fma3<xsimd::avx2>>;
};

template struct Kernels<Avx2Tag>;

}  // namespace vela::simd
