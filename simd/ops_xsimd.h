// simd/ops_xsimd.h — the handful of vector operations the kernels use, on xsimd
// batches of architecture A. Included only by per-ISA translation units (after
// xsimd_isolated.h), never by the dispatcher.
#pragma once

#include <cassert>

#ifndef VELA_KERNEL_TU
#error "simd/ops_xsimd.h is for the per-ISA kernel translation units only"
#endif

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "simd/aos_store_x86.h"

namespace vela::simd {

template <class A>
struct XsimdOps {
  using F = xsimd::batch<float, A>;
  using I = xsimd::batch<int32_t, A>;
  static constexpr size_t width = F::size;

  static F load(const float* p) { return F::load_aligned(p); }
  static I load_int(const int32_t* p) { return I::load_aligned(p); }
  static I max_int(const I& a, const I& b) { return xsimd::select(a < b, b, a); }
  static I min_int(const I& a, const I& b) { return xsimd::select(b < a, b, a); }
  // The largest lane (kLargest) or the smallest: halving in registers on AVX2 and
  // AVX-512, through memory on the 4-lane ISAs (SSE2 has no signed 32-bit max/min).
  template <bool kLargest>
  static int32_t reduce(const I& v) {
#if defined(__AVX512F__)
    if constexpr (width == 16) return kLargest ? _mm512_reduce_max_epi32(v) : _mm512_reduce_min_epi32(v);
#endif
#if defined(__AVX2__)
    if constexpr (width == 8) {
      const auto pick = [](__m128i a, __m128i b) {
        return kLargest ? _mm_max_epi32(a, b) : _mm_min_epi32(a, b);
      };
      const __m128i m = pick(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
      const __m128i m2 = pick(m, _mm_shuffle_epi32(m, 0x4E));
      return _mm_cvtsi128_si32(pick(m2, _mm_shuffle_epi32(m2, 0xB1)));
    }
#endif
    alignas(64) int32_t lanes[width];
    v.store_aligned(lanes);
    int32_t r = lanes[0];
    for (size_t l = 1; l < width; ++l) r = (kLargest ? lanes[l] > r : lanes[l] < r) ? lanes[l] : r;
    return r;
  }
  static void store(float* p, const F& v) { v.store_unaligned(p); }
  static void store_aligned(float* p, const F& v) { v.store_aligned(p); }
  // Lanes [0, n) of v at p, n < width: one masked store on AVX-512; otherwise 4, 2 and
  // 1 lanes as n's bits say (AVX2's masked store is slow on AMD cores, and a loop
  // through memory became a memcpy call).
  [[gnu::always_inline]] static void store_first(float* p, const F& v, size_t n) {
    assert(n < width);  // (a full vector is store(): the bit split below would write none of it)
#if defined(__AVX512F__)
    if constexpr (width == 16) return _mm512_mask_storeu_ps(p, __mmask16((1u << n) - 1u), v);
#endif
#if defined(__AVX__)
    if constexpr (width == 8) {
      __m128 part = _mm256_castps256_ps128(v);
      if (n & 4) {
        _mm_storeu_ps(p, part);
        p += 4;
        part = _mm256_extractf128_ps(v, 1);
      }
      return store_first_of_four(p, part, n & 3);
    }
#endif
    if constexpr (width == 4) store_first_of_four(p, v, n);
  }
  [[gnu::always_inline]] static void store_first_of_four(float* p, __m128 part, size_t n) {
    if (n & 2) {
      _mm_storel_pi(reinterpret_cast<__m64*>(p), part);
      p += 2;
      part = _mm_movehl_ps(part, part);
    }
    if (n & 1) _mm_store_ss(p, part);
  }
  static F splat(float v) { return F(v); }

  // Doubles, for the batched key decoders (chain_crossings_impl.h, key_lanes_impl.h): only the IEEE
  // operations + − × ÷ √, never fused (-ffp-contract=off), so each lane rounds as
  // scalar double code does.
  using D = xsimd::batch<double, A>;
  static constexpr size_t double_width = D::size;
  static D load_double(const double* p) { return D::load_aligned(p); }
  static void store_double(double* p, const D& v) { v.store_aligned(p); }
  static D splat_double(double v) { return D(v); }
  static D sqrt_double(const D& x) { return xsimd::sqrt(x); }
  static D abs_double(const D& x) { return xsimd::abs(x); }
  static D select_positive(const D& x, const D& if_positive, const D& otherwise) {
    return xsimd::select(x > D(0.0), if_positive, otherwise);
  }
  // x / y correctly rounded, `inverse` = 1 / y rounded to nearest. With FMA, by
  // Markstein's step: q = x·inverse is within an ulp, the residual x − q·y is exact,
  // and q + residual·inverse rounds to the quotient (two FMAs and a product have more
  // throughput than a division; tests/test_key_lanes.cpp checks every quotient it
  // is used for). Without FMA, the division.
  static D quotient(const D& x, const D& y, [[maybe_unused]] const D& inverse) {
#if defined(__AVX512F__)
    if constexpr (double_width == 8) {
      const __m512d q = _mm512_mul_pd(x, inverse);
      return _mm512_fmadd_pd(_mm512_fnmadd_pd(q, y, x), inverse, q);
    }
#endif
#if defined(__FMA__)
    if constexpr (double_width == 4) {
      const __m256d q = _mm256_mul_pd(x, inverse);
      return _mm256_fmadd_pd(_mm256_fnmadd_pd(q, y, x), inverse, q);
    }
#endif
    return x / y;
  }
  static D select_less_double(const D& x, const D& y, const D& if_less, const D& otherwise) {
    return xsimd::select(x < y, if_less, otherwise);
  }
  static bool any_less_double(const D& x, const D& y) { return xsimd::any(x < y); }
  static D select_equal_double(const D& x, double value, const D& if_equal, const D& otherwise) {
    return xsimd::select(x == D(value), if_equal, otherwise);
  }
  // double_width floats at p (64-byte aligned + a multiple of double_width), each
  // rounded to nearest as float(double) does.
  static void store_as_float(float* p, const D& v) {
#if defined(__AVX512F__)
    if constexpr (double_width == 8) return _mm256_store_ps(p, _mm512_cvtpd_ps(v));
#endif
#if defined(__AVX__)
    if constexpr (double_width == 4) return _mm_store_ps(p, _mm256_cvtpd_ps(v));
#endif
    if constexpr (double_width == 2) _mm_storel_pi(reinterpret_cast<__m64*>(p), _mm_cvtpd_ps(v));
  }

#if defined(__AVX2__)
  // Integers u < 2^52 as doubles (AVX2 has no 64-bit conversion): u's bits under
  // 2^52's exponent are the double 2^52 + u, exactly; less 2^52.
  static __m256d small_to_double(__m256i u) {
    const __m256i exponent = _mm256_set1_epi64x(0x4330000000000000);
    return _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(u, exponent)), _mm256_castsi256_pd(exponent));
  }
#endif
  // Bit fields of packed codes, lanes [i, i + double_width) (arrays aligned as a
  // double vector at i): N consecutive fields of each lane's code from bit `first` on, field k
  // width[k] bits wide in that lane: out[k] = double(field k), exactly (widths up to
  // 24, every field inside the code's 64 bits). Integer shifts by each lane's own
  // count on AVX2 and AVX-512; lane by lane otherwise (SSE has no such shift).
  template <size_t N>
  static void unpack_fields(const uint64_t* code, uint64_t first, const uint64_t* const (&width)[N],
                            D (&out)[N]) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)  // (_mm512_cvtepu64_pd is DQ)
    if constexpr (double_width == 8) {
      const __m512i c = _mm512_load_si512(code), one = _mm512_set1_epi64(1);
      __m512i shift = _mm512_set1_epi64(int64_t(first));
      for (size_t k = 0; k < N; ++k) {
        const __m512i w = _mm512_load_si512(width[k]);
        const __m512i mask = _mm512_sub_epi64(_mm512_sllv_epi64(one, w), one);
        out[k] = _mm512_cvtepu64_pd(_mm512_and_si512(_mm512_srlv_epi64(c, shift), mask));
        shift = _mm512_add_epi64(shift, w);
      }
      return;
    }
#endif
#if defined(__AVX2__)
    if constexpr (double_width == 4) {
      const __m256i c = _mm256_load_si256(reinterpret_cast<const __m256i*>(code)),
                    one = _mm256_set1_epi64x(1);
      __m256i shift = _mm256_set1_epi64x(int64_t(first));
      for (size_t k = 0; k < N; ++k) {
        const __m256i w = _mm256_load_si256(reinterpret_cast<const __m256i*>(width[k]));
        const __m256i mask = _mm256_sub_epi64(_mm256_sllv_epi64(one, w), one);
        out[k] = small_to_double(_mm256_and_si256(_mm256_srlv_epi64(c, shift), mask));
        shift = _mm256_add_epi64(shift, w);
      }
      return;
    }
#endif
    alignas(64) double lanes[N][double_width];
    for (size_t l = 0; l < double_width; ++l) {
      uint64_t shift = first;
      for (size_t k = 0; k < N; ++k) {
        lanes[k][l] = double((code[l] >> shift) & ((uint64_t(1) << width[k][l]) - 1));
        shift += width[k][l];
      }
    }
    for (size_t k = 0; k < N; ++k) out[k] = D::load_aligned(lanes[k]);
  }
  // double(code & (2^bits − 1)) of lanes [i, i + double_width), one width for all.
  static D low_field(const uint64_t* code, int bits) {
    const uint64_t mask = (uint64_t(1) << bits) - 1;
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    if constexpr (double_width == 8)
      return _mm512_cvtepu64_pd(_mm512_and_si512(_mm512_load_si512(code), _mm512_set1_epi64(int64_t(mask))));
#endif
#if defined(__AVX2__)
    if constexpr (double_width == 4)
      return small_to_double(_mm256_and_si256(_mm256_load_si256(reinterpret_cast<const __m256i*>(code)),
                                              _mm256_set1_epi64x(int64_t(mask))));
#endif
    alignas(64) double lanes[double_width];
    for (size_t l = 0; l < double_width; ++l) lanes[l] = double(code[l] & mask);
    return D::load_aligned(lanes);
  }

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
  // Bit l set where lane l has frame < frame0 or frame >= frame1.
  static uint32_t stale_mask(const int32_t* frame0, const int32_t* frame1, int32_t frame) {
    const I f(frame);
    const auto stale = (f < load_int(frame0)) || (f >= load_int(frame1));
    using Register = typename decltype(stale)::register_type;
    const Register bits = stale;
#if defined(__AVX512F__)
    if constexpr (width == 16) return uint32_t(bits);
#endif
#if defined(__AVX__)
    if constexpr (width == 8) return uint32_t(_mm256_movemask_ps(_mm256_castsi256_ps(bits)));
#endif
    if constexpr (width == 4) return uint32_t(_mm_movemask_ps(_mm_castsi128_ps(bits)));
  }
  // The first `lanes` joints of a block as packed Transformf, transposed in registers
  // (a full block: lanes = width, a constant).
  [[gnu::always_inline]] static void store_transforms(float* out, const F (&v)[10], size_t lanes) {
#if defined(__AVX512F__)
    if constexpr (width == 16) return AosStore<A>::store16(out, v, lanes);
#endif
#if defined(__AVX__)
    if constexpr (width == 8) return AosStore<A>::store8(out, v, lanes);
#endif
    if constexpr (width == 4)
      AosStore<A>::store4(out, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], lanes);
  }
};

}  // namespace vela::simd
