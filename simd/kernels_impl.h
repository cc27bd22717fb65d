// simd/kernels_impl.h — the kernel bodies, written once over an "ops" type O (plain
// floats or xsimd batches). Included only by the per-ISA translation units, each of
// which defines OpsFor<its tag> and explicitly instantiates Kernels<its tag>.
//
// Every helper here is a template whose arguments name the ISA (through O), so its
// instantiations are distinct symbols per ISA; nothing here calls into the standard
// library (whose inline functions would be emitted, under one name, by every ISA).
#pragma once

#ifndef VELA_KERNEL_TU
#error "simd/kernels_impl.h is for the per-ISA kernel translation units only"
#endif

#include <cassert>
#include <cstddef>
#include <cstdint>

#include "simd/chain_crossings_impl.h"
#include "simd/kernels.h"
#include "simd/key_lanes_impl.h"
#include "simd/polynomials.h"

namespace vela::simd {

// Specialized by each per-ISA translation unit: using type = <its ops>.
template <class Tag>
struct OpsFor;

namespace impl {

template <class O>
struct Quat4 {
  typename O::F x, y, z, w;
};
template <class O>
struct Vec3b {
  typename O::F x, y, z;
};

// Σ c[k]·x^k by Horner's rule.
template <class O, size_t N>
[[gnu::always_inline]] inline typename O::F horner(const typename O::F& x, const float (&c)[N]) {
  using F = typename O::F;
  F r = O::splat(c[N - 1]);
  for (size_t k = N - 1; k-- > 0;) r = O::fma(r, x, O::splat(c[k]));
  return r;
}

// Odd sine polynomial x·P(x²).
template <class O, size_t N>
[[gnu::always_inline]] inline typename O::F sine_poly(const typename O::F& x, const float (&c)[N]) {
  return x * horner<O>(x * x, c);
}

// Weights (wq, we) of pose = wq·q + we·e, e = q ⊗ (axis, 0): cos(h) and sin(h) or
// an approximation with the same ratio.
template <class O, Variant V>
[[gnu::always_inline]] inline void slerp180_weights(const typename O::F& h, typename O::F& wq,
                                                    typename O::F& we) {
  using F = typename O::F;
  if constexpr (V == Variant::slerp180_sincos) {
    O::sincos(h, we, wq);
  } else if constexpr (V == Variant::slerp180_poly5 || V == Variant::slerp180_poly7) {
    if constexpr (V == Variant::slerp180_poly5) {
      we = sine_poly<O>(h, poly::kSin5);
      wq = sine_poly<O>(O::splat(poly::kHalfPi) - h, poly::kSin5);
    } else {
      we = sine_poly<O>(h, poly::kSin7);
      wq = sine_poly<O>(O::splat(poly::kHalfPi) - h, poly::kSin7);
    }
    // The polynomials get the angle right but not the length (±1.3e-4, ±4.8e-6), and a
    // non-unit quaternion scales what it rotates by |q|², which adds up along a chain of
    // joints. |wq·q + we·e|² = wq² + we² (q ⊥ e, both unit), so one Newton step of
    // 1/sqrt brings the length to within ~1e-8: two fma and two multiplies.
    const F n2 = O::fma(wq, wq, we * we);
    const F k = O::fma(n2, O::splat(-0.5f), O::splat(1.5f));
    wq = wq * k;
    we = we * k;
  } else {  // onlerp: t' = t + t(t − ½)(t − 1)·k((t − ½)²), then normalise (1 − t', t')
    const F one = O::splat(1.0f);
    const F t = h * O::splat(poly::kTwoOverPi);
    const F d = t - O::splat(0.5f);
    const F k = horner<O>(d * d, poly::kOnlerp);
    const F blend = O::fma(t * d * (t - one), k, t);
    const F keep = one - blend;
    const F inv = one / O::sqrt(O::fma(keep, keep, blend * blend));
    wq = keep * inv;
    we = blend * inv;
  }
}

// Velocity codecs: the key pose q advanced by the half-angle h = rate·u about axis.
template <class O, Variant V>
[[gnu::always_inline]] inline Quat4<O> velocity_rotation(const RotationStreams& s, size_t i,
                                                         const typename O::F& u) {
  using F = typename O::F;
  const F qx = O::load(s.a[0] + i), qy = O::load(s.a[1] + i), qz = O::load(s.a[2] + i),
          qw = O::load(s.a[3] + i);
  const F h = u * O::load(s.rate + i);
  if constexpr (V == Variant::straightforward) {  // q ⊗ (axis·sin h, cos h)
    F sn, cs;
    O::sincos(h, sn, cs);
    const F rx = O::load(s.c[0] + i) * sn, ry = O::load(s.c[1] + i) * sn, rz = O::load(s.c[2] + i) * sn;
    return {qw * rx + qx * cs + qy * rz - qz * ry, qw * ry - qx * rz + qy * cs + qz * rx,
            qw * rz + qx * ry - qy * rx + qz * cs, qw * cs - qx * rx - qy * ry - qz * rz};
  } else {
    F wq, we;
    slerp180_weights<O, V>(h, wq, we);
    return {O::fma(we, O::load(s.b[0] + i), qx * wq), O::fma(we, O::load(s.b[1] + i), qy * wq),
            O::fma(we, O::load(s.b[2] + i), qz * wq), O::fma(we, O::load(s.b[3] + i), qw * wq)};
  }
}

// Exp-map codec: exp(v0 + u·delta).
template <class O, Variant V>
[[gnu::always_inline]] inline Quat4<O> expmap_rotation(const RotationStreams& s, size_t i,
                                                       const typename O::F& u) {
  using F = typename O::F;
  const F vx = O::fma(u, O::load(s.d[0] + i), O::load(s.c[0] + i));
  const F vy = O::fma(u, O::load(s.d[1] + i), O::load(s.c[1] + i));
  const F vz = O::fma(u, O::load(s.d[2] + i), O::load(s.c[2] + i));
  const F theta2 = O::fma(vz, vz, O::fma(vy, vy, vx * vx));
  F k, w;
  if constexpr (V == Variant::expmap_poly) {
    // a = |v|/4: sin(|v|/2)/|v| = sinc(a)·cos(a)/2 and cos(|v|/2) = cos²a − a²sinc²a,
    // with the polynomials in |v|² = 16a² and the sinc halved (poly::kHalfSinc8InTheta2),
    // so a²sinc²a = (|v|²/4)·(sinc/2)².
    const F half_sinc = horner<O>(theta2, poly::kHalfSinc8InTheta2.c);
    const F cosa = horner<O>(theta2, poly::kCos8InTheta2.c);
    k = half_sinc * cosa;
    w = O::fma(cosa, cosa, -(theta2 * O::splat(0.25f) * half_sinc * half_sinc));
  } else {
    const F theta = O::sqrt(theta2);
    F sn, cs;
    O::sincos(theta * O::splat(0.5f), sn, cs);
    const F series = O::splat(0.5f) - theta2 * O::splat(1.0f / 48.0f);  // safe as |v| → 0
    k = O::select_less(theta, 1e-4f, series, sn / O::max(theta, O::splat(1e-4f)));
    w = cs;
  }
  return {vx * k, vy * k, vz * k, w};
}

// Keyframe codec: nlerp(q0, q1, u/len).
template <class O>
[[gnu::always_inline]] inline Quat4<O> keyframe_rotation(const RotationStreams& s, size_t i,
                                                         const typename O::F& u) {
  using F = typename O::F;
  const F t = u * O::load(s.rate + i);
  F r[4];
  for (int c = 0; c < 4; ++c) {
    const F a = O::load(s.a[c] + i);
    r[c] = O::fma(t, O::load(s.b[c] + i) - a, a);
  }
  const F inv =
      O::splat(1.0f) / O::sqrt(O::fma(r[3], r[3], O::fma(r[2], r[2], O::fma(r[1], r[1], r[0] * r[0]))));
  return {r[0] * inv, r[1] * inv, r[2] * inv, r[3] * inv};
}

template <class O, Variant V>
[[gnu::always_inline]] inline Quat4<O> evaluate_rotation(const RotationStreams& s, size_t i,
                                                         const typename O::F& u) {
  if constexpr (V == Variant::expmap_poly || V == Variant::expmap_sincos) {
    return expmap_rotation<O, V>(s, i, u);
  } else if constexpr (V == Variant::nlerp) {
    return keyframe_rotation<O>(s, i, u);
  } else {
    return velocity_rotation<O, V>(s, i, u);
  }
}

// Translations and scales: value + u·velocity (constant channels: value only, known
// before the loop: no branch in it).
template <class O, bool kAnimated>
[[gnu::always_inline]] inline Vec3b<O> evaluate_vector(const VectorStreams& s, size_t i, int32_t frame,
                                                       const typename O::F& frac) {
  using F = typename O::F;
  const F x = O::load(s.value[0] + i), y = O::load(s.value[1] + i), z = O::load(s.value[2] + i);
  if constexpr (!kAnimated) {
    return {x, y, z};
  } else {
    const F u = O::frame_u(s.frame0 + i, frame, frac);
    return {O::fma(u, O::load(s.velocity[0] + i), x), O::fma(u, O::load(s.velocity[1] + i), y),
            O::fma(u, O::load(s.velocity[2] + i), z)};
  }
}

// Writes the W joints of a full block starting at joint i: whole vectors, or for AoS a
// transpose in registers.
template <class O, bool kAos>
[[gnu::always_inline]] inline void store_block(const SampleArgs& a, size_t i, const typename O::F (&v)[10]) {
  if constexpr (kAos) {
    O::store_transforms(a.aos + i * 10, v, O::width);
  } else {
    for (int k = 0; k < 10; ++k) O::store(a.soa[k] + i, v[k]);
  }
}

// Writes the first `lanes` (< W) joints of the last, partial block, never past `count`:
// the transpose's stores of those joints only, or the streams' first lanes.
template <class O, bool kAos>
[[gnu::always_inline]] inline void store_partial_block(const SampleArgs& a, size_t i, size_t lanes,
                                                       const typename O::F (&v)[10]) {
  if constexpr (kAos) {
    O::store_transforms(a.aos + i * 10, v, lanes);
  } else {
    for (int k = 0; k < 10; ++k) O::store_first(a.soa[k] + i, v[k], lanes);
  }
}

// The 10 output components of the W joints starting at joint i.
template <class O, Variant V, bool kTranslations, bool kScales>
[[gnu::always_inline]] inline void evaluate_block(const SampleArgs& a, size_t i, const typename O::F& frac,
                                                  typename O::F (&values)[10]) {
  const typename O::F u = O::frame_u(a.rotation.frame0 + i, a.frame, frac);
  const Quat4<O> r = evaluate_rotation<O, V>(a.rotation, i, u);
  const Vec3b<O> t = evaluate_vector<O, kTranslations>(a.translation, i, a.frame, frac);
  const Vec3b<O> s = evaluate_vector<O, kScales>(a.scale, i, a.frame, frac);
  values[0] = r.x, values[1] = r.y, values[2] = r.z, values[3] = r.w;
  values[4] = t.x, values[5] = t.y, values[6] = t.z;
  values[7] = s.x, values[8] = s.y, values[9] = s.z;
}

// Every joint of `a`, W at a time: the full blocks in a loop whose stores need no
// buffer (so the compiler keeps the values in registers), then the partial block.
template <class O, Variant V, bool kAos, bool kTranslations, bool kScales>
void sample_blocks(const SampleArgs& a) {
  using F = typename O::F;
  constexpr size_t W = O::width;
  const F frac = O::splat(a.frac);
  size_t i = 0;
  for (; i + W <= a.count; i += W) {
    F values[10];
    evaluate_block<O, V, kTranslations, kScales>(a, i, frac, values);
    store_block<O, kAos>(a, i, values);
  }
  if (i < a.count) {
    F values[10];
    evaluate_block<O, V, kTranslations, kScales>(a, i, frac, values);
    store_partial_block<O, kAos>(a, i, a.count - i, values);
  }
}

}  // namespace impl

template <class Tag>
template <Variant V, bool kAos>
void Kernels<Tag>::sample(const SampleArgs& a) {
  using O = typename OpsFor<Tag>::type;
  // Whether translations and scales move is the clip's, fixed for the whole loop.
  if (a.translation.animated)
    return a.scale.animated ? impl::sample_blocks<O, V, kAos, true, true>(a)
                            : impl::sample_blocks<O, V, kAos, true, false>(a);
  return a.scale.animated ? impl::sample_blocks<O, V, kAos, false, true>(a)
                          : impl::sample_blocks<O, V, kAos, false, false>(a);
}

template <class Tag>
size_t Kernels<Tag>::find_stale(const int32_t* frame0, const int32_t* frame1, size_t padded_count,
                                int32_t frame, uint32_t* stale_lanes) {
  using O = typename OpsFor<Tag>::type;
  size_t found = 0;
  for (size_t i = 0; i < padded_count; i += O::width) {
    for (uint32_t mask = O::stale_mask(frame0 + i, frame1 + i, frame); mask != 0; mask &= mask - 1)
      stale_lanes[found++] = uint32_t(i) + uint32_t(__builtin_ctz(mask));
  }
  return found;
}

template <class Tag>
void Kernels<Tag>::cross_chained_keys(ChainCrossings& crossings) {
  using O = typename OpsFor<Tag>::type;
  assert(crossings.count <= ChainCrossings::kLanes);
  if (crossings.constants) {
    for (size_t i = 0; i < crossings.count; i += O::double_width) impl::cross_lanes<O, true>(crossings, i);
  } else {
    for (size_t i = 0; i < crossings.count; i += O::double_width) impl::cross_lanes<O, false>(crossings, i);
  }
}

// Lanes [0, keys.count) of a batch of keys, double_width at a time, by `lanes(keys, i)`.
template <class O, class Keys, class Lanes>
inline void decode_key_lanes(Keys& keys, Lanes lanes) {
  assert(keys.count <= kKeyLanes);
  for (size_t i = 0; i < keys.count; i += O::double_width) lanes(keys, i);
}

template <class Tag>
void Kernels<Tag>::decode_keyframe_keys(KeyframeKeys& keys) {
  using O = typename OpsFor<Tag>::type;
  decode_key_lanes<O>(keys, impl::keyframe_lanes<O>);
}

template <class Tag>
void Kernels<Tag>::decode_velocity_keys(VelocityKeys& keys) {
  using O = typename OpsFor<Tag>::type;
  decode_key_lanes<O>(keys, impl::velocity_lanes<O>);
}

template <class Tag>
void Kernels<Tag>::decode_expmap_keys(VectorKeys& keys) {
  using O = typename OpsFor<Tag>::type;
  decode_key_lanes<O>(keys, impl::vector_lanes<O, true>);
}

template <class Tag>
void Kernels<Tag>::decode_vector_keys(VectorKeys& keys) {
  using O = typename OpsFor<Tag>::type;
  decode_key_lanes<O>(keys, impl::vector_lanes<O, false>);
}

template <class Tag>
FrameWindow Kernels<Tag>::frame_window(const int32_t* frame0, const int32_t* frame1, size_t padded_count) {
  using O = typename OpsFor<Tag>::type;
  typename O::I from = O::load_int(frame0), until = O::load_int(frame1);
  for (size_t i = O::width; i < padded_count; i += O::width) {
    from = O::max_int(from, O::load_int(frame0 + i));
    until = O::min_int(until, O::load_int(frame1 + i));
  }
  return {O::template reduce<true>(from), O::template reduce<false>(until)};
}

template <class Tag>
const KernelTable& Kernels<Tag>::table() {
  using O = typename OpsFor<Tag>::type;
#define VELA_KERNELS_ROW(aos)                                                         \
  {                                                                                   \
    &sample<Variant::straightforward, aos>, &sample<Variant::slerp180_sincos, aos>,   \
        &sample<Variant::slerp180_poly5, aos>, &sample<Variant::slerp180_poly7, aos>, \
        &sample<Variant::onlerp, aos>, &sample<Variant::expmap_poly, aos>,            \
        &sample<Variant::expmap_sincos, aos>, &sample<Variant::nlerp, aos>            \
  }
  static constexpr KernelTable kTable{O::width,
                                      VELA_KERNELS_ROW(false),
                                      VELA_KERNELS_ROW(true),
                                      &find_stale,
                                      &cross_chained_keys,
                                      &frame_window,
                                      &decode_keyframe_keys,
                                      &decode_velocity_keys,
                                      &decode_expmap_keys,
                                      &decode_vector_keys};
#undef VELA_KERNELS_ROW
  return kTable;
}

}  // namespace vela::simd
