// Four components in [-1, 1] with the symmetric snorm mapping, renormalized on
// decode. The canonical representative (w >= 0) is stored so that equal rotations
// give equal codes. Layout, LSB first: x, y, z, w.
#include "quant/checks.h"
#include "vela/quantize.h"

namespace vela::quant {

uint64_t encode_quat_fixed4(Quatd q, int bits) {
  detail::check_bits("encode_quat_fixed4", bits, 2, 16);
  detail::check_quat("encode_quat_fixed4", q);
  q = canonical(normalize(q));
  detail::FieldPacker packer;
  for (int i = 0; i < 4; ++i) packer.put(encode_snorm(q[i], bits), bits);
  return packer.code();
}

Quatd decode_quat_fixed4(uint64_t code, int bits) {
  detail::check_bits("decode_quat_fixed4", bits, 2, 16);
  detail::FieldUnpacker unpacker(code);
  Quatd q;
  for (int i = 0; i < 4; ++i) q[i] = decode_snorm(unpacker.take(bits), bits);
  return normalize(q);
}

}  // namespace vela::quant
