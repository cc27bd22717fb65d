// Exponential map: the rotation vector log(q) = θu with θ in [0, π], each component
// in [-π, π] with the symmetric snorm mapping (the identity is exact). Layout, LSB
// first: x, y, z.
#include <numbers>

#include "quant/checks.h"
#include "vela/quantize.h"

namespace vela::quant {

uint64_t encode_expmap3(Quatd q, int bits) {
  detail::check_bits("encode_expmap3", bits, 2, 21);
  detail::check_quat("encode_expmap3", q);
  const Vec3d v = quat_log(normalize(q));
  detail::FieldPacker packer;
  for (int i = 0; i < 3; ++i) packer.put(encode_snorm(v[i] / std::numbers::pi, bits), bits);
  return packer.code();
}

Quatd decode_expmap3(uint64_t code, int bits) {
  detail::check_bits("decode_expmap3", bits, 2, 21);
  detail::FieldUnpacker unpacker(code);
  Vec3d v;
  for (int i = 0; i < 3; ++i) v[i] = decode_snorm(unpacker.take(bits), bits) * std::numbers::pi;
  return quat_exp(v);
}

}  // namespace vela::quant
