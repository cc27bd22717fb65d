// simd/aos_store_x86.h — writes one full block of W joints as W packed Transformf
// (10 floats each: rotation x y z w, translation x y z, scale x y z) by transposing
// in registers, instead of going through a stack buffer and copying out float by
// float (which cost about a third of the AVX2 kernel's instructions).
//
// Each lane's first 4 (SSE) or 8 (AVX) components go out in one unaligned store,
// the scale's y and z in one 64-bit store, so nothing is written past the block's
// last joint. Included only by per-ISA translation units; every function is a member
// of a template on the xsimd architecture, so no ISA shares a symbol with another.
#pragma once

#ifndef VELA_KERNEL_TU
#error "simd/aos_store_x86.h is for the per-ISA kernel translation units only"
#endif

#include <immintrin.h>

namespace vela::simd {

template <class A>
struct AosStore {
  // v[k] holds component k of 4 joints; writes 40 floats at out.
  static void store4(float* out, __m128 v0, __m128 v1, __m128 v2, __m128 v3, __m128 v4, __m128 v5, __m128 v6,
                     __m128 v7, __m128 v8, __m128 v9);
#if defined(__AVX__)
  // v[k] holds component k of 8 joints; writes 80 floats at out.
  static void store8(float* out, const __m256 (&v)[10]);
#endif
};

template <class A>
[[gnu::always_inline]] inline void AosStore<A>::store4(float* out, __m128 v0, __m128 v1, __m128 v2, __m128 v3,
                                                       __m128 v4, __m128 v5, __m128 v6, __m128 v7, __m128 v8,
                                                       __m128 v9) {
  _MM_TRANSPOSE4_PS(v0, v1, v2, v3);               // now v_l = rotation of joint l
  _MM_TRANSPOSE4_PS(v4, v5, v6, v7);               // now v_(4+l) = translation and scale x of joint l
  const __m128 pairs01 = _mm_unpacklo_ps(v8, v9);  // sy0 sz0 sy1 sz1
  const __m128 pairs23 = _mm_unpackhi_ps(v8, v9);  // sy2 sz2 sy3 sz3
  const __m128 rotation[4] = {v0, v1, v2, v3};
  const __m128 middle[4] = {v4, v5, v6, v7};
  for (int l = 0; l < 4; ++l) {
    float* joint = out + 10 * l;
    _mm_storeu_ps(joint, rotation[l]);
    _mm_storeu_ps(joint + 4, middle[l]);
  }
  _mm_storel_pi(reinterpret_cast<__m64*>(out + 8), pairs01);
  _mm_storeh_pi(reinterpret_cast<__m64*>(out + 18), pairs01);
  _mm_storel_pi(reinterpret_cast<__m64*>(out + 28), pairs23);
  _mm_storeh_pi(reinterpret_cast<__m64*>(out + 38), pairs23);
}

#if defined(__AVX__)
template <class A>
[[gnu::always_inline]] inline void AosStore<A>::store8(float* out, const __m256 (&v)[10]) {
  // 8×8 transpose of components 0…7: unpack pairs, shuffle quads, swap 128-bit halves.
  __m256 t[8], s[8];
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = _mm256_unpacklo_ps(v[2 * k], v[2 * k + 1]);
    t[2 * k + 1] = _mm256_unpackhi_ps(v[2 * k], v[2 * k + 1]);
  }
  for (int h = 0; h < 2; ++h) {  // components 0…3, then 4…7
    const __m256 lo = t[4 * h], hi = t[4 * h + 1], lo2 = t[4 * h + 2], hi2 = t[4 * h + 3];
    s[4 * h + 0] = _mm256_shuffle_ps(lo, lo2, _MM_SHUFFLE(1, 0, 1, 0));  // joints 0 | 4
    s[4 * h + 1] = _mm256_shuffle_ps(lo, lo2, _MM_SHUFFLE(3, 2, 3, 2));  // joints 1 | 5
    s[4 * h + 2] = _mm256_shuffle_ps(hi, hi2, _MM_SHUFFLE(1, 0, 1, 0));  // joints 2 | 6
    s[4 * h + 3] = _mm256_shuffle_ps(hi, hi2, _MM_SHUFFLE(3, 2, 3, 2));  // joints 3 | 7
  }
  for (int l = 0; l < 4; ++l) {
    _mm256_storeu_ps(out + 10 * l, _mm256_permute2f128_ps(s[l], s[4 + l], 0x20));
    _mm256_storeu_ps(out + 10 * (l + 4), _mm256_permute2f128_ps(s[l], s[4 + l], 0x31));
  }
  // Components 8 and 9 (scale y, z) of joints 0 1 4 5 and 2 3 6 7.
  const __m256 pairs_lo = _mm256_unpacklo_ps(v[8], v[9]);
  const __m256 pairs_hi = _mm256_unpackhi_ps(v[8], v[9]);
  const __m128 p01 = _mm256_castps256_ps128(pairs_lo), p45 = _mm256_extractf128_ps(pairs_lo, 1);
  const __m128 p23 = _mm256_castps256_ps128(pairs_hi), p67 = _mm256_extractf128_ps(pairs_hi, 1);
  _mm_storel_pi(reinterpret_cast<__m64*>(out + 8), p01);
  _mm_storeh_pi(reinterpret_cast<__m64*>(out + 18), p01);
  _mm_storel_pi(reinterpret_cast<__m64*>(out + 28), p23);
  _mm_storeh_pi(reinterpret_cast<__m64*>(out + 38), p23);
  _mm_storel_pi(reinterpret_cast<__m64*>(out + 48), p45);
  _mm_storeh_pi(reinterpret_cast<__m64*>(out + 58), p45);
  _mm_storel_pi(reinterpret_cast<__m64*>(out + 68), p67);
  _mm_storeh_pi(reinterpret_cast<__m64*>(out + 78), p67);
}
#endif

}  // namespace vela::simd
