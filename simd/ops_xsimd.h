// simd/ops_xsimd.h — the handful of vector operations the kernels use, on xsimd
// batches of architecture A. Included only by per-ISA translation units (after
// xsimd_isolated.h), never by the dispatcher.
#pragma once

#ifndef VELA_KERNEL_TU
#error "simd/ops_xsimd.h is for the per-ISA kernel translation units only"
#endif

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace vela::simd {

template <class A>
struct XsimdOps {
  using F = xsimd::batch<float, A>;
  using I = xsimd::batch<int32_t, A>;
  static constexpr size_t width = F::size;

  static F load(const float* p) { return F::load_aligned(p); }
  static I load_int(const int32_t* p) { return I::load_aligned(p); }
  static void store(float* p, const F& v) { v.store_unaligned(p); }
  static void store_aligned(float* p, const F& v) { v.store_aligned(p); }
  static F splat(float v) { return F(v); }

  // a·b + c, fused where the ISA has it (xsimd 8.1's avx512 fma is not fused
  // under -ffp-contract=off, so the intrinsics are called directly).
  static F fma(const F& a, const F& b, const F& c) {
#if defined(__AVX512F__)
    if constexpr (width == 16) return F(_mm512_fmadd_ps(a, b, c));
#endif
#if defined(__FMA__)
    if constexpr (width == 8) return F(_mm256_fmadd_ps(a, b, c));
#endif
    return a * b + c;
  }
  static F sqrt(const F& x) { return xsimd::sqrt(x); }
  static F max(const F& a, const F& b) { return xsimd::max(a, b); }
  static F select_less(const F& x, float limit, const F& if_less, const F& otherwise) {
    return xsimd::select(x < F(limit), if_less, otherwise);
  }
  // Arguments are bounded ([0, π] in every kernel), so xsimd's large-argument
  // reduction is never taken; it is renamed per ISA anyway (xsimd_isolated.h).
  static void sincos(const F& x, F& s, F& c) {
    const auto sc = xsimd::sincos(x);
    s = sc.first;
    c = sc.second;
  }
  // float(frame − frame0) + frac: integer subtraction first keeps full precision.
  static F frame_u(const int32_t* frame0, int32_t frame, const F& frac) {
    return xsimd::batch_cast<float>(I(frame) - load_int(frame0)) + frac;
  }
  // Whether any lane has frame < frame0 or frame >= frame1.
  static bool any_stale(const int32_t* frame0, const int32_t* frame1, int32_t frame) {
    const I f(frame);
    return xsimd::any((f < load_int(frame0)) || (f >= load_int(frame1)));
  }
};

}  // namespace vela::simd
