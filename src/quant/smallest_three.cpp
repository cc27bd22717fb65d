// Smallest three (Fiedler, "Snapshot compression"): drop the component of largest
// magnitude, made positive by choosing q or -q, and store the other three. They lie
// in [-1/√2, 1/√2] (two components above 1/√2 would make |q| > 1), stored with the
// symmetric snorm mapping so that 0 is exact: the identity and rotations about one
// axis keep their zeros. Layout, LSB first: 2-bit index, then the three kept
// components in index order.
#include <cmath>

#include "quant/checks.h"
#include "vela/quantize.h"

namespace vela::quant {
namespace {

constexpr double kComponentLimit = 0.70710678118654752440;  // 1/√2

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
    if (i != dropped) packer.put(encode_snorm(q[i] / kComponentLimit, bits), bits);
  return packer.code();
}

Quatd decode_smallest_three(uint64_t code, int bits) {
  detail::check_bits("decode_smallest_three", bits, 2, 20);
  detail::FieldUnpacker unpacker(code);
  const int dropped = int(unpacker.take(2));
  Quatd q;
  double sum_squares = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == dropped) continue;
    q[i] = decode_snorm(unpacker.take(bits), bits) * kComponentLimit;
    sum_squares += q[i] * q[i];
  }
  q[dropped] = std::sqrt(std::max(0.0, 1.0 - sum_squares));
  return normalize(q);
}

}  // namespace vela::quant
