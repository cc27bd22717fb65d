#include "codec/chain_math.h"

namespace vela::codec {
namespace {

// Taylor coefficients (−1)^k/(2k+1)! and (−1)^k/(2k)!, k = 1…10, each the double
// nearest the exact fraction. For |x| <= π/2 the first omitted terms are
// x^23/23! < 1.3e-18 and x^22/22! < 1.9e-17; with rounding the results are within
// 2.3e-16 of sin and cos (tests/test_codec_tracks.cpp checks 4e-16).
constexpr double kSin[10] = {-1.6666666666666666e-01, 8.3333333333333332e-03,  -1.9841269841269841e-04,
                             2.7557319223985893e-06,  -2.5052108385441720e-08, 1.6059043836821613e-10,
                             -7.6471637318198164e-13, 2.8114572543455206e-15,  -8.2206352466243300e-18,
                             1.9572941063391263e-20};
constexpr double kCos[10] = {-5.0000000000000000e-01, 4.1666666666666664e-02,  -1.3888888888888889e-03,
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

SeriesPair series(double x2) {
  const Pair x = {x2, x2};
  Pair p = {kSin[9], kCos[9]};
  for (int k = 8; k >= 0; --k) p = p * x + Pair{kSin[k], kCos[k]};
  return {p[0], p[1]};
}

}  // namespace

void chain_sincos(double x, double& s, double& c) {
  const double x2 = x * x;
  const SeriesPair p = series(x2);
  s = x + x * x2 * p.sin;
  c = 1.0 + x2 * p.cos;
}

Quatd chain_step(Quatd q, Vec3d v) {
  // With x = θ/2: sin(x)/θ = ½·(1 + x²·S(x²)) and cos(x) = 1 + x²·C(x²), θ² = |v|²;
  // no square root and no division but the one of normalize.
  const double x2 = (v.x * v.x + v.y * v.y + v.z * v.z) * 0.25;
  const SeriesPair p = series(x2);
  const double k = 0.5 * (1.0 + x2 * p.sin);
  const double c = 1.0 + x2 * p.cos;
  return normalize(q * Quatd{v.x * k, v.y * k, v.z * k, c});
}

Quatd chain_end(const RotationSegment& segment) {
  const double span = segment.frame1 > segment.frame0 ? double(segment.frame1 - segment.frame0) : 0.0;
  double s = 0, c = 1;
  chain_sincos(segment.speed * span * 0.5, s, c);
  const Quatd step{segment.axis.x * s, segment.axis.y * s, segment.axis.z * s, c};
  return normalize(segment.q * step);
}

}  // namespace vela::codec
