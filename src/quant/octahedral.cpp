// Octahedral unit vectors (Narkowicz 2014, "Octahedron normal vector encoding").
//
// The unit vector is projected onto the octahedron |x|+|y|+|z| = 1, the lower
// half folded over the upper one, giving a point of [-1, 1]². Each coordinate is
// stored with the symmetric snorm mapping (code = round(x·h) + h, h = 2^(bits-1) - 1),
// so that 0 and ±1 are exact: the poles, the four equator axes and the fold edges
// land on codes and decode exactly. It costs one unused code of 2^bits.
//
// Bound for the plain (rounded) code: the decode map stretches square distance into
// angle by at most 3 (at the face centres, along the diagonal; see
// docs/quantization.md), and rounding moves a point by at most half a cell diagonal
// √2/(2h), so the angular error is at most 3/(√2·h).
#include <algorithm>
#include <cmath>

#include "quant/checks.h"
#include "vela/quantize.h"

namespace vela::quant {
namespace {

constexpr int kMinBits = 4, kMaxBits = 24;

struct Square {
  double x, y;
};

double sign_not_zero(double v) { return v >= 0 ? 1.0 : -1.0; }

Square to_square(Vec3d n) {
  const double l1 = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
  const double x = n.x / l1, y = n.y / l1;
  if (n.z >= 0) return {x, y};
  return {(1.0 - std::fabs(y)) * sign_not_zero(x), (1.0 - std::fabs(x)) * sign_not_zero(y)};
}

Vec3d from_square(Square s) {
  Vec3d n{s.x, s.y, 1.0 - std::fabs(s.x) - std::fabs(s.y)};
  const double t = std::max(-n.z, 0.0);
  n.x += n.x >= 0 ? -t : t;
  n.y += n.y >= 0 ? -t : t;
  return normalize(n);
}

void check_unit_input(const char* function, Vec3d unit, int bits) {
  detail::check_bits(function, bits, kMinBits, kMaxBits);
  if (!is_finite(unit) || !(dot(unit, unit) > 0))
    throw Error(std::string("vela::quant::") + function + ": the vector is not finite and non-zero");
}

// A code one step outside [0, 2h] is the mirror image across the square's edge
// (the edge x = 1 folds (1 + e, y) onto (1 - e, -y)), so neighbours wrap, not clamp.
OctCode wrap_code(int64_t u, int64_t v, int64_t top) {
  if (u < 0) u = -u, v = top - v;
  if (u > top) u = 2 * top - u, v = top - v;
  if (v < 0) v = -v, u = top - u;
  if (v > top) v = 2 * top - v, u = top - u;
  return {uint32_t(std::clamp<int64_t>(u, 0, top)), uint32_t(std::clamp<int64_t>(v, 0, top))};
}

// Monotonic in the angle between unit vectors, and precise for tiny angles
// (unlike 1 - dot).
double chord_squared(Vec3d a, Vec3d b) {
  const Vec3d d = a - b;
  return dot(d, d);
}

}  // namespace

OctCode encode_octahedral(Vec3d unit, int bits) {
  check_unit_input("encode_octahedral", unit, bits);
  const Square s = to_square(unit);
  const double half = detail::snorm_half_range(bits);
  return {uint32_t(std::round(std::clamp(s.x, -1.0, 1.0) * half) + half),
          uint32_t(std::round(std::clamp(s.y, -1.0, 1.0) * half) + half)};
}

OctCode encode_octahedral_precise(Vec3d unit, int bits) {
  const OctCode rounded = encode_octahedral(unit, bits);
  const Vec3d target = normalize(unit);
  const int64_t top = int64_t(2 * detail::snorm_half_range(bits));
  OctCode best = rounded;
  double best_error = chord_squared(decode_octahedral(rounded, bits), target);
  // The 3x3 block around the rounded code holds the whole floor/ceil cell.
  for (int du = -1; du <= 1; ++du) {
    for (int dv = -1; dv <= 1; ++dv) {
      if (du == 0 && dv == 0) continue;
      const OctCode candidate = wrap_code(int64_t(rounded.u) + du, int64_t(rounded.v) + dv, top);
      const double error = chord_squared(decode_octahedral(candidate, bits), target);
      if (error < best_error) best = candidate, best_error = error;
    }
  }
  return best;
}

Vec3d decode_octahedral(OctCode code, int bits) {
  detail::check_bits("decode_octahedral", bits, kMinBits, kMaxBits);
  const double half = detail::snorm_half_range(bits);
  return from_square({detail::snorm_value(code.u, half), detail::snorm_value(code.v, half)});
}

}  // namespace vela::quant
