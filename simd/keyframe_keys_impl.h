// simd/keyframe_keys_impl.h — keyframe-codec keys, several tracks per step, in
// double lanes (Kernels<Tag>::decode_keyframe_keys). Included only by kernels_impl.h.
//
// Each lane does what the scalar path does for one track's segment, operation for
// operation and in the same order: quant::decode_smallest_three for both keys
// (src/quant/smallest_three.cpp), align_to (vela/math.h) for the second, and the
// runtime's scalar write of a keyframe segment (runtime/lane_writers.h: floats).
// IEEE + − × ÷ √ round the same in a lane as in a scalar register and nothing is
// fused implicitly (-ffp-contract=off); the one fused sequence, the fields' exact
// quotient, gives the correctly rounded quotient too. So the results are bit for bit
// the scalar ones (tests/test_keyframe_keys.cpp checks every ISA and every field).
// A change here must be made in decode_smallest_three too, and the other way round.
#pragma once

#ifndef VELA_KERNEL_TU
#error "simd/keyframe_keys_impl.h is for the per-ISA kernel translation units only"
#endif

#include <cstddef>

#include "simd/chain_crossings_impl.h"  // QuatD
#include "simd/kernels.h"
#include "vela/quantize.h"

namespace vela::simd::impl {

// decode_smallest_three of key `which` of lanes [i, i + double_width).
template <class O>
inline QuatD<O> smallest_three_lanes(const KeyframeKeys& keys, int which, size_t i) {
  using D = typename O::D;
  const D half = O::load_double(keys.half + i), inverse_half = O::load_double(keys.inverse_half + i);
  const D limit = O::splat_double(quant::kSmallestThreeLimit);
  D kept[3];
  for (int k = 0; k < 3; ++k) {  // snorm_value: std::min(code − half, half) / half, then × 1/√2
    const D centred = O::load_double(keys.kept[which][k] + i) - half;
    kept[k] = O::quotient(O::select_less_double(half, centred, half, centred), half, inverse_half) * limit;
  }
  const D zero = O::splat_double(0.0), one = O::splat_double(1.0);
  const D rest = one - (kept[0] * kept[0] + kept[1] * kept[1] + kept[2] * kept[2]);
  const D largest = O::sqrt_double(O::select_less_double(zero, rest, rest, zero));  // std::max(0.0, rest)
  // Component i is kept[i] before the dropped one, kept[i − 1] after it.
  const D dropped = O::load_double(keys.dropped[which] + i);
  const auto at = [&](double index, const D& is, const D& otherwise) {
    return O::select_equal_double(dropped, index, is, otherwise);
  };
  const QuatD<O> q = {at(0, largest, kept[0]), at(1, largest, at(0, kept[0], kept[1])),
                      at(2, largest, at(3, kept[2], kept[1])), at(3, largest, kept[2])};
  // normalize: len > 0 ? q · (1 / len) : identity.
  const D len = O::sqrt_double(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  const D inv = one / len;
  return {O::select_positive(len, q.x * inv, zero), O::select_positive(len, q.y * inv, zero),
          O::select_positive(len, q.z * inv, zero), O::select_positive(len, q.w * inv, one)};
}

template <class O>
inline void keyframe_lanes(KeyframeKeys& keys, size_t i) {
  using D = typename O::D;
  const QuatD<O> q0 = smallest_three_lanes<O>(keys, 0, i);
  const QuatD<O> q1 = smallest_three_lanes<O>(keys, 1, i);
  // align_to(q1, q0): dot(q1, q0) < 0 ? −q1 : q1.
  const D dot = q1.x * q0.x + q1.y * q0.y + q1.z * q0.z + q1.w * q0.w;
  const D zero = O::splat_double(0.0), minus_one = O::splat_double(-1.0);
  const D a[4] = {q0.x, q0.y, q0.z, q0.w};
  const D b[4] = {q1.x, q1.y, q1.z, q1.w};
  for (int c = 0; c < 4; ++c) {
    O::store_as_float(keys.a[c] + i, a[c]);
    // (−x as a product: xsimd 8.1 negates an AVX-512 batch as 0 − x, which is +0 for +0.)
    O::store_as_float(keys.b[c] + i, O::select_less_double(dot, zero, b[c] * minus_one, b[c]));
  }
}

}  // namespace vela::simd::impl
