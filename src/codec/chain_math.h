// Internal: the one place that computes velocity segments and chained poses.
//
// The chained codec's key poses are not stored: each is the end pose of the
// previous segment. Encoder and decoder both call these functions, which use only
// IEEE-exact operations (+ − × ÷ √, no libm sin/cos whose last bit may depend on
// the CPU's code path), and the library is built with -ffp-contract=off, so the
// chain is bit-identical wherever it is computed.
#pragma once

#include <cstdint>

#include "vela/math.h"
#include "vela/segment.h"

namespace vela::codec {

// sin and cos of x for |x| <= π/2: Taylor series to x^21 and x^20 with precomputed
// coefficients (no division), within 2.3e-16 of the exact values.
void chain_sincos(double x, double& s, double& c);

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
  const double span = frame1 > frame0 ? double(frame1 - frame0) : 1.0;
  seg.speed = angle / span;
  return seg;
}

// The pose a velocity segment reaches at frame1: normalize(q ⊗ quat(axis, speed·span))
// (for tests and tools; the chained codec itself chains with chain_step).
Quatd chain_end(const RotationSegment& segment);

// The chained codec's step from one key's pose to the next: normalize(q ⊗ exp(v))
// for the rotation vector v of the segment (|v| <= π), by the same series. Encoder
// and decoder both chain with this.
Quatd chain_step(Quatd q, Vec3d v);

}  // namespace vela::codec
