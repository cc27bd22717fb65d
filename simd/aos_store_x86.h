// simd/aos_store_x86.h — writes one full block of W joints as W packed Transformf
// (10 floats each: rotation x y z w, translation x y z, scale x y z) by transposing
// in registers, instead of going through a stack buffer and copying out float by
// float (which cost about a third of the AVX2 kernel's instructions).
//
// Each lane's first 4 (SSE) or 8 (AVX) components go out in one unaligned store,
// the scale's y and z in one 64-bit store, so nothing is written past the block's
// last joint, and the last, partial block writes its first `lanes` joints only (the
// same transpose, each joint's stores skipped from `lanes` on: a full block passes
// the constant W, and the checks fold away). Storing a partial block into a buffer
// and copying it out instead stalls: the copy's wide loads cannot be forwarded from
// the transpose's narrower, differently aligned stores. Included only by per-ISA translation units; every
// function is a member of a template on the xsimd architecture, so no ISA shares a symbol with another.
#pragma once

#ifndef VELA_KERNEL_TU
#error "simd/aos_store_x86.h is for the per-ISA kernel translation units only"
#endif

#include <immintrin.h>

#include <cstddef>

namespace vela::simd {

template <class A>
struct AosStore {
  // The scale y, z pairs of joints `joint` and joint + 1 (pairs: y z y z) to their
  // transforms, those of joints from `lanes` on skipped.
  [[gnu::always_inline]] static void store_pairs(float* out, __m128 pairs, size_t joint, size_t lanes) {
    if (joint < lanes) _mm_storel_pi(reinterpret_cast<__m64*>(out + 10 * joint + 8), pairs);
    if (joint + 1 < lanes) _mm_storeh_pi(reinterpret_cast<__m64*>(out + 10 * joint + 18), pairs);
  }
  // v[k] holds component k of 4 joints; writes 10·lanes floats at out.
  static void store4(float* out, __m128 v0, __m128 v1, __m128 v2, __m128 v3, __m128 v4, __m128 v5, __m128 v6,
                     __m128 v7, __m128 v8, __m128 v9, size_t lanes);
#if defined(__AVX__)
  // v[k] holds component k of 8 joints; writes 10·lanes floats at out. (V: __m256 or
  // what converts to it, as xsimd's batches do: the values are not copied to memory.)
  template <class V>
  static void store8(float* out, const V (&v)[10], size_t lanes);
#endif
#if defined(__AVX512F__)
  // v[k] holds component k of 16 joints; writes 10·lanes floats at out (V: as store8's).
  template <class V>
  static void store16(float* out, const V (&v)[10], size_t lanes);
#endif
};

template <class A>
[[gnu::always_inline]] inline void AosStore<A>::store4(float* out, __m128 v0, __m128 v1, __m128 v2, __m128 v3,
                                                       __m128 v4, __m128 v5, __m128 v6, __m128 v7, __m128 v8,
                                                       __m128 v9, size_t lanes) {
  _MM_TRANSPOSE4_PS(v0, v1, v2, v3);               // now v_l = rotation of joint l
  _MM_TRANSPOSE4_PS(v4, v5, v6, v7);               // now v_(4+l) = translation and scale x of joint l
  const __m128 pairs01 = _mm_unpacklo_ps(v8, v9);  // sy0 sz0 sy1 sz1
  const __m128 pairs23 = _mm_unpackhi_ps(v8, v9);  // sy2 sz2 sy3 sz3
  const __m128 rotation[4] = {v0, v1, v2, v3};
  const __m128 middle[4] = {v4, v5, v6, v7};
  for (size_t l = 0; l < 4 && l < lanes; ++l) {
    float* joint = out + 10 * l;
    _mm_storeu_ps(joint, rotation[l]);
    _mm_storeu_ps(joint + 4, middle[l]);
  }
  store_pairs(out, pairs01, 0, lanes);
  store_pairs(out, pairs23, 2, lanes);
}

#if defined(__AVX__)
template <class A>
template <class V>
[[gnu::always_inline]] inline void AosStore<A>::store8(float* out, const V (&v)[10], size_t lanes) {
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
  for (size_t l = 0; l < 4; ++l) {
    if (l < lanes) _mm256_storeu_ps(out + 10 * l, _mm256_permute2f128_ps(s[l], s[4 + l], 0x20));
    if (l + 4 < lanes) _mm256_storeu_ps(out + 10 * (l + 4), _mm256_permute2f128_ps(s[l], s[4 + l], 0x31));
  }
  // Components 8 and 9 (scale y, z) of joints 0 1 4 5 and 2 3 6 7.
  const __m256 pairs_lo = _mm256_unpacklo_ps(v[8], v[9]);
  const __m256 pairs_hi = _mm256_unpackhi_ps(v[8], v[9]);
  const __m128 p01 = _mm256_castps256_ps128(pairs_lo), p45 = _mm256_extractf128_ps(pairs_lo, 1);
  const __m128 p23 = _mm256_castps256_ps128(pairs_hi), p67 = _mm256_extractf128_ps(pairs_hi, 1);
  store_pairs(out, p01, 0, lanes);
  store_pairs(out, p23, 2, lanes);
  store_pairs(out, p45, 4, lanes);
  store_pairs(out, p67, 6, lanes);
}
#endif

#if defined(__AVX512F__)
template <class A>
template <class V>
[[gnu::always_inline]] inline void AosStore<A>::store16(float* out, const V (&v)[10], size_t lanes) {
  // store8's first two steps, which stay inside 128-bit lanes, on all 16 joints at once:
  // lane L of s[l] then holds components 0…3 of joint 4L + l, lane L of s[4 + l]
  // components 4…7.
  __m512 t[8], s[8];
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = _mm512_unpacklo_ps(v[2 * k], v[2 * k + 1]);
    t[2 * k + 1] = _mm512_unpackhi_ps(v[2 * k], v[2 * k + 1]);
  }
  for (int h = 0; h < 2; ++h) {
    const __m512 lo = t[4 * h], hi = t[4 * h + 1], lo2 = t[4 * h + 2], hi2 = t[4 * h + 3];
    s[4 * h + 0] = _mm512_shuffle_ps(lo, lo2, _MM_SHUFFLE(1, 0, 1, 0));
    s[4 * h + 1] = _mm512_shuffle_ps(lo, lo2, _MM_SHUFFLE(3, 2, 3, 2));
    s[4 * h + 2] = _mm512_shuffle_ps(hi, hi2, _MM_SHUFFLE(1, 0, 1, 0));
    s[4 * h + 3] = _mm512_shuffle_ps(hi, hi2, _MM_SHUFFLE(3, 2, 3, 2));
  }
  // One two-source permute pairs lanes L of s[l] and s[4 + l] (a joint's first 8
  // components) for two joints: 4L + l in the low half, 4(L + 1) + l in the high one.
  const __m512i lanes01 = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 4, 5, 6, 7, 20, 21, 22, 23);
  const __m512i lanes23 = _mm512_setr_epi32(8, 9, 10, 11, 24, 25, 26, 27, 12, 13, 14, 15, 28, 29, 30, 31);
  for (size_t l = 0; l < 4; ++l) {
    const __m512 joints01 = _mm512_permutex2var_ps(s[l], lanes01, s[4 + l]);
    const __m512 joints23 = _mm512_permutex2var_ps(s[l], lanes23, s[4 + l]);
    if (l < lanes) _mm256_storeu_ps(out + 10 * l, _mm512_castps512_ps256(joints01));
    if (4 + l < lanes) _mm256_storeu_ps(out + 10 * (4 + l), _mm512_extractf32x8_ps(joints01, 1));
    if (8 + l < lanes) _mm256_storeu_ps(out + 10 * (8 + l), _mm512_castps512_ps256(joints23));
    if (12 + l < lanes) _mm256_storeu_ps(out + 10 * (12 + l), _mm512_extractf32x8_ps(joints23, 1));
  }
  // Components 8 and 9 (scale y, z): lane L of pairs_lo holds joints 4L and 4L + 1,
  // of pairs_hi joints 4L + 2 and 4L + 3.
  const __m512 pairs_lo = _mm512_unpacklo_ps(v[8], v[9]);
  const __m512 pairs_hi = _mm512_unpackhi_ps(v[8], v[9]);
  const __m128 lo[4] = {_mm512_castps512_ps128(pairs_lo), _mm512_extractf32x4_ps(pairs_lo, 1),
                        _mm512_extractf32x4_ps(pairs_lo, 2), _mm512_extractf32x4_ps(pairs_lo, 3)};
  const __m128 hi[4] = {_mm512_castps512_ps128(pairs_hi), _mm512_extractf32x4_ps(pairs_hi, 1),
                        _mm512_extractf32x4_ps(pairs_hi, 2), _mm512_extractf32x4_ps(pairs_hi, 3)};
  for (size_t lane = 0; lane < 4; ++lane) {
    store_pairs(out, lo[lane], 4 * lane, lanes);
    store_pairs(out, hi[lane], 4 * lane + 2, lanes);
  }
}
#endif

}  // namespace vela::simd
