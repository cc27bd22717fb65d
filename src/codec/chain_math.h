// Internal: the arithmetic of velocity segments and chained poses.
//
// The chained codec's key poses are not stored: each is the end pose of the
// previous segment. The encoder and the scalar decoder call these functions, and
// the runtime's batched crossings (simd/chain_crossings_impl.h) repeat them lane by
// lane, operation for operation; all use only IEEE-exact operations (+ − × ÷ √, no
// libm sin/cos whose last bit may depend on the CPU's code path), and the library
// is built with -ffp-contract=off, so the chain is bit-identical wherever it is
// computed. A change here must be made there too (tests/test_chain_crossings.cpp
// compares them bit for bit).
#pragma once

// Every translation unit that includes this header must be built with vela_flags
// (-ffp-contract=off): these inline functions are the file format's arithmetic.
#if defined(__FAST_MATH__)
#error "codec/chain_math.h: -ffast-math would change the chained codec's arithmetic"
#endif
#if defined(__FLT_EVAL_METHOD__) && __FLT_EVAL_METHOD__ != 0
#error "codec/chain_math.h: needs double arithmetic in double registers (SSE2), not x87"
#endif

#include <cstdint>

#include "vela/math.h"
#include "vela/segment.h"

namespace vela::codec {

namespace chain_detail {

// Taylor coefficients (−1)^k/(2k+1)! and (−1)^k/(2k)!, k = 1…10, each the double
// nearest the exact fraction. For |x| <= π/2 the first omitted terms are
// x^23/23! < 1.3e-18 and x^22/22! < 1.9e-17; with rounding the results are within
// 2.3e-16 of sin and cos (tests/test_codec_tracks.cpp checks 4e-16).
inline constexpr double kSin[10] = {-1.6666666666666666e-01, 8.3333333333333332e-03,  -1.9841269841269841e-04,
                                    2.7557319223985893e-06,  -2.5052108385441720e-08, 1.6059043836821613e-10,
                                    -7.6471637318198164e-13, 2.8114572543455206e-15,  -8.2206352466243300e-18,
                                    1.9572941063391263e-20};
inline constexpr double kCos[10] = {-5.0000000000000000e-01, 4.1666666666666664e-02,  -1.3888888888888889e-03,
                                    2.4801587301587302e-05,  -2.7557319223985888e-07, 2.0876756987868100e-09,
                                    -1.1470745597729725e-11, 4.7794773323873853e-14,  -1.5619206968586225e-16,
                                    4.1103176233121648e-19};

// The two series side by side, one in each lane: Σ kSin[k]·x2^k and Σ kCos[k]·x2^k,
// k = 0…9, by Horner's rule. Each lane does the same plain × then + as a scalar
// loop would (-ffp-contract=off keeps them unfused), so every build rounds the same
// way; a pair only halves the instructions.
using Pair = double __attribute__((vector_size(16)));

struct SeriesPair {
  double sin, cos;
};

inline SeriesPair series(double x2) {
  const Pair x = {x2, x2};
  Pair p = {kSin[9], kCos[9]};
  for (int k = 8; k >= 0; --k) p = p * x + Pair{kSin[k], kCos[k]};
  return {p[0], p[1]};
}

}  // namespace chain_detail

// sin and cos of x for |x| <= π/2: Taylor series to x^21 and x^20 with precomputed
// coefficients (no division), within 2.3e-16 of the exact values.
inline void chain_sincos(double x, double& s, double& c) {
  const double x2 = x * x;
  const chain_detail::SeriesPair p = chain_detail::series(x2);
  s = x + x * x2 * p.sin;
  c = 1.0 + x2 * p.cos;
}

// The length in frames a segment's speed is measured over (1 if it is empty).
inline double segment_frames(uint32_t frame0, uint32_t frame1) {
  return frame1 > frame0 ? double(frame1 - frame0) : 1.0;
}

// Radians per frame of a segment turning by `angle` over [frame0, frame1).
inline double segment_speed(double angle, uint32_t frame0, uint32_t frame1) {
  return angle / segment_frames(frame0, frame1);
}

// The segment [frame0, frame1) starting at pose q and turning by `angle` (radians,
// in [0, π]) about the unit `axis` (in q's local frame) by frame1. Its end pose
// (q1) is left unset: only the chained codec needs one, to start the next segment,
// and it steps there with chain_step.
// (Inline: it is on the path of every key crossing.)
inline RotationSegment velocity_segment(uint32_t key, uint32_t frame0, uint32_t frame1, Quatd q, Vec3d axis,
                                        double angle) {
  RotationSegment seg;
  seg.key = key;
  seg.frame0 = frame0;
  seg.frame1 = frame1;
  seg.q = q;
  seg.axis = axis;
  seg.speed = segment_speed(angle, frame0, frame1);
  return seg;
}

// The pose a velocity segment reaches at frame1: normalize(q ⊗ quat(axis, speed·span))
// (for tests and tools; the chained codec itself chains with chain_step).
Quatd chain_end(const RotationSegment& segment);

// The chained codec's step from one key's pose to the next: normalize(q ⊗ exp(v))
// for the rotation vector v of the segment (|v| <= π), by the same series. The
// encoder and the scalar decoder chain with this (the runtime's batched crossings
// with its lane-by-lane copy).
// (Inline, so that a chain of steps stays in registers: its result is the next
// step's input.)
inline Quatd chain_step(Quatd q, Vec3d v) {
  // With x = θ/2: sin(x)/θ = ½·(1 + x²·S(x²)) and cos(x) = 1 + x²·C(x²), θ² = |v|²;
  // no square root and no division but the one of normalize.
  const double x2 = (v.x * v.x + v.y * v.y + v.z * v.z) * 0.25;
  const chain_detail::SeriesPair p = chain_detail::series(x2);
  const double k = 0.5 * (1.0 + x2 * p.sin);
  const double c = 1.0 + x2 * p.cos;
  return normalize(q * Quatd{v.x * k, v.y * k, v.z * k, c});
}

}  // namespace vela::codec
