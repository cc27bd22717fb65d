// Smallest three (Fiedler, "Snapshot compression"): drop the component of largest
// magnitude, made positive by choosing q or -q, and store the other three. They lie
// in [-1/√2, 1/√2] (two components above 1/√2 would make |q| > 1), stored with the
// symmetric snorm mapping so that 0 is exact: the identity and rotations about one
// axis keep their zeros. Layout, LSB first: 2-bit index, then the three kept
// components in index order.
#include <algorithm>
#include <cmath>

#include "quant/checks.h"
#include "quant/smallest_three_layout.h"
#include "vela/quantize.h"

namespace vela::quant {
namespace {

int largest_component(Quatd q) {
  int largest = 0;
  for (int i = 1; i < 4; ++i)
    if (std::fabs(q[i]) > std::fabs(q[largest])) largest = i;
  return largest;
}

}  // namespace

uint64_t encode_smallest_three(Quatd q, int bits) {
  detail::check_bits("encode_smallest_three", bits, 2, 20);
  detail::check_quat("encode_smallest_three", q);
  q = normalize(q);
  const int dropped = largest_component(q);
  if (q[dropped] < 0) q = -q;
  detail::FieldPacker packer;
  packer.put(uint64_t(dropped), 2);
  for (int i = 0; i < 4; ++i)
    if (i != dropped) packer.put(encode_snorm(q[i] / kSmallestThreeLimit, bits), bits);
  return packer.code();
}

// (On every key of the keyframe and velocity codecs: the bits are checked once, the
// three fields decoded with no call, in index order as the layout stores them.)
Quatd decode_smallest_three(uint64_t code, int bits) {
  detail::check_bits("decode_smallest_three", bits, 2, 20);
  const double half = detail::snorm_half_range(bits);
  const uint64_t mask = (uint64_t(1) << bits) - 1;
  const int dropped = int(code & 3);
  double kept[3];
  for (int k = 0; k < 3; ++k)
    kept[k] = detail::snorm_value(uint32_t((code >> (2 + k * bits)) & mask), half) * kSmallestThreeLimit;
  const double sum_squares = kept[0] * kept[0] + kept[1] * kept[1] + kept[2] * kept[2];
  const double largest = std::sqrt(std::max(0.0, 1.0 - sum_squares));
  // Component i is kept[i] before the dropped one and kept[i − 1] after it (selects,
  // not a store at a computed index, which a wider load after it would wait for).
  const Quatd q(dropped == 0 ? largest : kept[0], dropped == 1 ? largest : (dropped < 1 ? kept[0] : kept[1]),
                dropped == 2 ? largest : (dropped < 2 ? kept[1] : kept[2]), dropped == 3 ? largest : kept[2]);
  // q is unit (to rounding) unless the largest was clamped to 0 (sum_squares > 1),
  // which no code the encoders write from 3 bits up reaches (a unit quaternion's three
  // smallest squares sum to at most 3/4; its 3-bit codes' to at most 17/18): only some
  // 2-bit codes and codes no encoder wrote (a damaged file's) are normalized. (As ACL and ozz
  // decode it: a square root and a division fewer on every key, which the keyframe
  // codec's batched key decoder mostly waited on.)
  return sum_squares > 1.0 ? normalize(q) : q;
}

// The decoded quaternion depends on all three codes through the rebuilt largest
// component, so rounding each one alone is not the nearest code: search the 3x3x3
// block around the rounded codes (same index) for the smallest decoded angle. The
// kept components are decoded once per candidate value, not once per candidate.
uint64_t encode_smallest_three_precise(Quatd q, int bits) {
  const uint64_t rounded = encode_smallest_three(q, bits);
  q = normalize(q);
  const int dropped = int(rounded & 3);
  if (q[dropped] < 0) q = -q;
  const uint64_t mask = (uint64_t(1) << bits) - 1;
  int kept_index[3];
  for (int i = 0, k = 0; i < 4; ++i)
    if (i != dropped) kept_index[k++] = i;

  // values[c][d]: component c decoded from its rounded code + d - 1 (NAN if outside).
  double values[3][3];
  uint32_t codes[3][3];
  for (int c = 0; c < 3; ++c) {
    const int64_t code = int64_t((rounded >> (2 + c * bits)) & mask);
    for (int d = 0; d < 3; ++d) {
      const int64_t candidate = code + d - 1;
      const bool inside = candidate >= 0 && candidate <= int64_t(mask);
      codes[c][d] = uint32_t(inside ? candidate : 0);
      values[c][d] = inside ? decode_snorm(codes[c][d], bits) * kSmallestThreeLimit : NAN;
    }
  }
  int best[3] = {1, 1, 1};
  double best_error = INFINITY;
  for (int step = 0; step < 27; ++step) {
    const int d[3] = {step % 3, step / 3 % 3, step / 9};
    const double a = values[0][d[0]], b = values[1][d[1]], c = values[2][d[2]];
    if (std::isnan(a) || std::isnan(b) || std::isnan(c)) continue;
    const double sum_squares = a * a + b * b + c * c;
    const double w = std::sqrt(std::max(0.0, 1.0 - sum_squares));
    const double norm = sum_squares > 1.0 ? 1.0 / std::sqrt(sum_squares) : 1.0;
    // |q - d|², monotonic in the rotation angle and precise for tiny angles (both
    // have a positive dropped component, so -d is never nearer).
    const double e0 = q[kept_index[0]] - a * norm, e1 = q[kept_index[1]] - b * norm,
                 e2 = q[kept_index[2]] - c * norm, e3 = q[dropped] - w;
    const double error = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3;
    if (error < best_error) best[0] = d[0], best[1] = d[1], best[2] = d[2], best_error = error;
  }
  uint64_t code = uint64_t(dropped);
  for (int c = 0; c < 3; ++c) code |= uint64_t(codes[c][best[c]]) << (2 + c * bits);
  return code;
}

}  // namespace vela::quant
