// Axis-angle: the canonical rotation (w >= 0) as a unit axis, stored with the
// precise octahedral code, and an angle in [0, π] stored as unorm. Layout, LSB
// first: axis u, axis v (axis_bits each), angle (angle_bits).
//
// The axis error is scaled by the angle: for a rotation by θ, an axis off by δ
// gives a rotation error of about 2·asin(sin(θ/2)·sin δ), up to 2δ at θ = π.
#include <numbers>

#include "quant/checks.h"
#include "vela/quantize.h"

namespace vela::quant {
namespace {

void check_split(const char* function, int axis_bits, int angle_bits) {
  detail::check_bits(function, axis_bits, 4, 24);
  detail::check_bits(function, angle_bits, 1, 32);
  if (2 * axis_bits + angle_bits > 64)
    throw Error(std::string("vela::quant::") + function +
                ": 2·axis_bits + angle_bits = " + std::to_string(2 * axis_bits + angle_bits) + " exceeds 64");
}

}  // namespace

uint64_t encode_axis_angle(Quatd q, int axis_bits, int angle_bits) {
  check_split("encode_axis_angle", axis_bits, angle_bits);
  detail::check_quat("encode_axis_angle", q);
  Vec3d axis;
  double angle = 0;
  to_axis_angle(normalize(q), axis, angle);
  const OctCode axis_code = encode_octahedral_precise(axis, axis_bits);
  detail::FieldPacker packer;
  packer.put(axis_code.u, axis_bits);
  packer.put(axis_code.v, axis_bits);
  packer.put(encode_unorm(angle / std::numbers::pi, angle_bits), angle_bits);
  return packer.code();
}

Quatd decode_axis_angle(uint64_t code, int axis_bits, int angle_bits) {
  check_split("decode_axis_angle", axis_bits, angle_bits);
  detail::FieldUnpacker unpacker(code);
  OctCode axis_code;
  axis_code.u = unpacker.take(axis_bits);
  axis_code.v = unpacker.take(axis_bits);
  const double angle = decode_unorm(unpacker.take(angle_bits), angle_bits) * std::numbers::pi;
  return from_axis_angle(decode_octahedral(axis_code, axis_bits), angle);
}

}  // namespace vela::quant
