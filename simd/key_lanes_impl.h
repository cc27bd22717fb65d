// simd/key_lanes_impl.h — key segments of the velocity, expmap and keyframe codecs
// (rotations; translations and scales), several tracks per step, in double lanes
// (Kernels<Tag>::decode_*_keys). Included only by kernels_impl.h.
//
// Each lane does what the scalar path does for one track's segment, operation for
// operation and in the same order: the codec's decoder (src/codec/velocity_codec.cpp,
// expmap_codec.cpp, keyframe_codec.cpp, vector_track_codec.cpp, with src/quant/smallest_three.cpp,
// octahedral.cpp, fixed_point.cpp) and the runtime's scalar write of the segment
// (runtime/lane_writers.h). IEEE + − × ÷ √ round the same in a lane as in a scalar
// register and nothing is fused implicitly (-ffp-contract=off); the one fused
// sequence, a field's quotient (XsimdOps::quotient), gives the correctly rounded
// quotient too. std::min(a, b) is b < a ? b : a and std::max(a, b) a < b ? b : a,
// written as such (their results for equal values and zeros of either sign), and
// −x is x·(−1) (xsimd 8.1 negates an AVX-512 batch as 0 − x, which is +0 for +0).
// So the results are bit for bit the scalar ones (tests/test_key_lanes.cpp checks
// every ISA). A change here must be made in the scalar decoders too, and the other
// way round: they are the file format's arithmetic.
#pragma once

#ifndef VELA_KERNEL_TU
#error "simd/key_lanes_impl.h is for the per-ISA kernel translation units only"
#endif

#include <cstddef>

#include "codec/expmap_layout.h"
#include "quant/smallest_three_layout.h"
#include "simd/chain_crossings_impl.h"  // QuatD, multiply
#include "simd/kernels.h"

namespace vela::simd::impl {

template <class O>
struct Vec3D {
  typename O::D x, y, z;
};

// normalize(v) as vela/math.h writes it: len > 0 ? v · (1 / len) : x.
template <class O>
inline Vec3D<O> normalized(const Vec3D<O>& v) {
  using D = typename O::D;
  const D len = O::sqrt_double(v.x * v.x + v.y * v.y + v.z * v.z);
  const D one = O::splat_double(1.0), zero = O::splat_double(0.0);
  const D inv = one / len;
  return {O::select_positive(len, v.x * inv, one), O::select_positive(len, v.y * inv, zero),
          O::select_positive(len, v.z * inv, zero)};
}

// std::min(a, b), std::max(a, b) and −x, as the scalar code rounds them.
template <class O>
inline typename O::D min_of(const typename O::D& a, const typename O::D& b) {
  return O::select_less_double(b, a, b, a);
}
template <class O>
inline typename O::D max_of(const typename O::D& a, const typename O::D& b) {
  return O::select_less_double(a, b, b, a);
}
template <class O>
inline typename O::D negated(const typename O::D& x) {
  return x * O::splat_double(-1.0);
}

// quant::detail::snorm_value: std::min(code − half, half) / half.
template <class O>
inline typename O::D snorm_lanes(const typename O::D& code, const typename O::D& half,
                                 const typename O::D& inverse_half) {
  return O::quotient(min_of<O>(code - half, half), half, inverse_half);
}

// codec::decode_field in [min, min + extent] (extent > 0, else min: also a 0-bit
// field's): min + extent · unorm_value(code, scale), unorm_value = std::min(code,
// scale) / scale.
template <class O>
inline typename O::D field_lanes(const typename O::D& code, const typename O::D& scale,
                                 const typename O::D& inverse_scale, const typename O::D& min,
                                 const typename O::D& extent) {
  const typename O::D unorm = O::quotient(min_of<O>(code, scale), scale, inverse_scale);
  return O::select_positive(extent, min + extent * unorm, min);
}

// quant::decode_smallest_three of lanes [i, i + double_width).
template <class O>
inline QuatD<O> smallest_three_lanes(const SmallestThreeLanes& in, size_t i) {
  using D = typename O::D;
  const D half = O::load_double(in.half + i), inverse_half = O::load_double(in.inverse_half + i);
  const D limit = O::splat_double(quant::kSmallestThreeLimit);
  const D dropped = O::low_field(in.code + i, 2);
  D kept[3];
  O::unpack_fields(in.code + i, 2, {in.bits + i, in.bits + i, in.bits + i}, kept);
  for (int k = 0; k < 3; ++k) kept[k] = snorm_lanes<O>(kept[k], half, inverse_half) * limit;
  const D zero = O::splat_double(0.0), one = O::splat_double(1.0);
  const D sum_squares = kept[0] * kept[0] + kept[1] * kept[1] + kept[2] * kept[2];
  const D largest = O::sqrt_double(max_of<O>(zero, one - sum_squares));
  // Component i is kept[i] before the dropped one, kept[i − 1] after it.
  const auto at = [&](double index, const D& is, const D& otherwise) {
    return O::select_equal_double(dropped, index, is, otherwise);
  };
  const QuatD<O> q = {at(0, largest, kept[0]), at(1, largest, at(0, kept[0], kept[1])),
                      at(2, largest, at(3, kept[2], kept[1])), at(3, largest, kept[2])};
  // Normalized only where sum_squares > 1 (some 2-bit codes, codes no encoder wrote:
  // quant::decode_smallest_three), and computed only if a lane needs it.
  if (!O::any_less_double(one, sum_squares)) return q;
  const QuatD<O> n = normalized<O>(q);
  const auto pick = [&](const D& normalized_c, const D& c) {
    return O::select_less_double(one, sum_squares, normalized_c, c);
  };
  return {pick(n.x, q.x), pick(n.y, q.y), pick(n.z, q.z), pick(n.w, q.w)};
}

// quant::decode_octahedral (from_square, then normalize) of codes u, v.
template <class O>
inline Vec3D<O> octahedral_lanes(const VelocityKeys& keys, size_t i, const typename O::D& u,
                                 const typename O::D& v) {
  using D = typename O::D;
  const D half = O::load_double(keys.axis_half + i),
          inverse_half = O::load_double(keys.axis_inverse_half + i);
  const D sx = snorm_lanes<O>(u, half, inverse_half);
  const D sy = snorm_lanes<O>(v, half, inverse_half);
  const D zero = O::splat_double(0.0), one = O::splat_double(1.0);
  const D z = one - O::abs_double(sx) - O::abs_double(sy);
  const D t = max_of<O>(negated<O>(z), zero);
  const D minus_t = negated<O>(t);
  const D x = sx + O::select_less_double(sx, zero, t, minus_t);  // n.x += n.x >= 0 ? −t : t
  const D y = sy + O::select_less_double(sy, zero, t, minus_t);
  return normalized<O>(Vec3D<O>{x, y, z});
}

template <class O>
inline void keyframe_lanes(KeyframeKeys& keys, size_t i) {
  using D = typename O::D;
  const QuatD<O> q0 = smallest_three_lanes<O>(keys.pose[0], i);
  const QuatD<O> q1 = smallest_three_lanes<O>(keys.pose[1], i);
  // align_to(q1, q0): dot(q1, q0) < 0 ? −q1 : q1.
  const D dot = q1.x * q0.x + q1.y * q0.y + q1.z * q0.z + q1.w * q0.w;
  const D zero = O::splat_double(0.0);
  const D a[4] = {q0.x, q0.y, q0.z, q0.w};
  const D b[4] = {q1.x, q1.y, q1.z, q1.w};
  for (int c = 0; c < 4; ++c) {
    O::store_as_float(keys.a[c] + i, a[c]);
    O::store_as_float(keys.b[c] + i, O::select_less_double(dot, zero, negated<O>(b[c]), b[c]));
  }
}

// codec::decode_velocity_key, then write_velocity: e = q ⊗ (axis, 0), rate = speed/2.
template <class O>
inline void velocity_lanes(VelocityKeys& keys, size_t i) {
  using D = typename O::D;
  const QuatD<O> q = smallest_three_lanes<O>(keys.pose, i);
  D codes[3];  // u, v, angle
  O::unpack_fields(keys.axis_angle + i, 0, {keys.axis_bits + i, keys.axis_bits + i, keys.angle_bits + i},
                   codes);
  const Vec3D<O> axis = octahedral_lanes<O>(keys, i, codes[0], codes[1]);
  const D zero = O::splat_double(0.0);
  const D angle = field_lanes<O>(codes[2], O::load_double(keys.angle_scale + i),
                                 O::load_double(keys.angle_inverse_scale + i), zero,
                                 O::load_double(keys.angle_extent + i));
  const D speed = angle / O::load_double(keys.frames + i);
  const QuatD<O> e = multiply<O>(q, {axis.x, axis.y, axis.z, zero});
  const D a[4] = {q.x, q.y, q.z, q.w}, b[4] = {e.x, e.y, e.z, e.w}, c[3] = {axis.x, axis.y, axis.z};
  for (int k = 0; k < 4; ++k) {
    O::store_as_float(keys.a[k] + i, a[k]);
    O::store_as_float(keys.b[k] + i, b[k]);
  }
  for (int k = 0; k < 3; ++k) O::store_as_float(keys.c[k] + i, c[k]);
  O::store_as_float(keys.rate + i, speed * O::splat_double(0.5));
}

// The expmap codec's other_representative: |v| > shortest ? v · ((|v| − 2π) / |v|) : v.
template <class O>
inline Vec3D<O> other_representative_lanes(const Vec3D<O>& v) {
  using D = typename O::D;
  const D len = O::sqrt_double(v.x * v.x + v.y * v.y + v.z * v.z);
  const D factor = (len - O::splat_double(codec::kExpmapTwoPi)) / len;
  const D shortest = O::splat_double(codec::kExpmapShortest);
  return {O::select_less_double(shortest, len, v.x * factor, v.x),
          O::select_less_double(shortest, len, v.y * factor, v.y),
          O::select_less_double(shortest, len, v.z * factor, v.z)};
}

template <class O>
inline typename O::D distance_squared_lanes(const Vec3D<O>& a, const Vec3D<O>& b) {
  const typename O::D dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

template <class O>
inline Vec3D<O> select_less_vec(const typename O::D& x, const typename O::D& y, const Vec3D<O>& if_less,
                                const Vec3D<O>& otherwise) {
  return {O::select_less_double(x, y, if_less.x, otherwise.x),
          O::select_less_double(x, y, if_less.y, otherwise.y),
          O::select_less_double(x, y, if_less.z, otherwise.z)};
}

// A track's two key vectors (codec::decode_vector's read_value, codec::expmap_key's
// read_log: the same fields); for the expmap codec (kRepresentatives) the pair of
// their representatives nearest each other, the first in the order (a, b), (a, b'),
// (a', b), (a', b') of those equally near (codec::expmap_key). Then v0 = a and
// delta = (b − a) · (1 / span), and the runtime's write (floats).
template <class O, bool kRepresentatives>
inline void vector_lanes(VectorKeys& keys, size_t i) {
  using D = typename O::D;
  Vec3D<O> ends[2];
  for (int which = 0; which < 2; ++which) {
    D v[3];
    O::unpack_fields(keys.code[which] + i, 0, {keys.bits[0] + i, keys.bits[1] + i, keys.bits[2] + i}, v);
    for (int c = 0; c < 3; ++c)
      v[c] =
          field_lanes<O>(v[c], O::load_double(keys.scale[c] + i), O::load_double(keys.inverse_scale[c] + i),
                         O::load_double(keys.min[c] + i), O::load_double(keys.extent[c] + i));
    ends[which] = {v[0], v[1], v[2]};
  }
  Vec3D<O> a = ends[0], b = ends[1];
  if constexpr (kRepresentatives) {
    const Vec3D<O> as[2] = {ends[0], other_representative_lanes<O>(ends[0])};
    const Vec3D<O> bs[2] = {ends[1], other_representative_lanes<O>(ends[1])};
    D best = distance_squared_lanes<O>(as[0], bs[0]);
    for (int k = 1; k < 4; ++k) {
      const Vec3D<O>& ak = as[k / 2];
      const Vec3D<O>& bk = bs[k % 2];
      const D d = distance_squared_lanes<O>(ak, bk);
      a = select_less_vec<O>(d, best, ak, a);
      b = select_less_vec<O>(d, best, bk, b);
      best = O::select_less_double(d, best, d, best);
    }
  }
  const D inverse_frames = O::load_double(keys.inverse_frames + i);
  const D v0[3] = {a.x, a.y, a.z};
  const D delta[3] = {(b.x - a.x) * inverse_frames, (b.y - a.y) * inverse_frames,
                      (b.z - a.z) * inverse_frames};
  for (int c = 0; c < 3; ++c) {
    O::store_as_float(keys.v0[c] + i, v0[c]);
    O::store_as_float(keys.delta[c] + i, delta[c]);
  }
}

}  // namespace vela::simd::impl
