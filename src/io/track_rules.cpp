// The track layouts of src/codec/* (their encoders are the reference): keep in
// step with them. Widths come from the codecs' own limits (codec/codecs.h).
#include "io/track_rules.h"

#include "codec/codecs.h"

namespace vela::io {
namespace {

std::string widths_problem(const TrackHeader& h, const codec::FieldBits& lo, const codec::FieldBits& hi) {
  for (int i = 0; i < 3; ++i)
    if (h.bits[i] < lo.b[i] || h.bits[i] > hi.b[i])
      return "field " + std::to_string(i) + " has " + std::to_string(h.bits[i]) + " bits, outside [" +
             std::to_string(lo.b[i]) + ", " + std::to_string(hi.b[i]) + "]";
  if (h.bits[3] != 0) return "field 3 is unused and must have 0 bits";
  return "";
}

// Bits of one key, as each encoder computes TrackHeader::key_bits.
uint32_t expected_key_bits(Codec codec, bool rotation, const TrackHeader& h) {
  const uint32_t b0 = h.bits[0], b1 = h.bits[1], b2 = h.bits[2];
  if (!rotation) return codec == Codec::velocity_chained ? 0 : b0 + b1 + b2;
  switch (codec) {
    case Codec::velocity:
      return (2 + 3 * b0) + (2 * b1 + b2);  // pose + axis + angle
    case Codec::velocity_chained:
      return 0;  // blocks of velocities say their own widths
    case Codec::expmap:
      return b0 + b1 + b2;
    case Codec::keyframe:
      return 2 + 3 * b0;  // smallest three
  }
  return 0;
}

uint32_t expected_params(Codec codec, bool rotation) {
  if (!rotation) return codec == Codec::velocity_chained ? 0 : 6;  // per component: range min, extent
  switch (codec) {
    case Codec::velocity:
      return 1;  // angle range
    case Codec::velocity_chained:
      return 0;
    case Codec::expmap:
      return 6;
    case Codec::keyframe:
      return 0;
  }
  return 0;
}

}  // namespace

std::string track_rule_problem(Codec codec, uint32_t type, const TrackHeader& h) {
  const bool rotation = type == 0;
  if (h.kind == TrackKind::bind) return "";
  if (h.kind == TrackKind::constant) {
    const uint32_t params = rotation ? 4 : 3;  // the value, as floats
    if (h.num_params != params)
      return "a constant track has " + std::to_string(params) + " params, not " +
             std::to_string(h.num_params);
    if (h.key_bits != 0 || h.bits[0] || h.bits[1] || h.bits[2] || h.bits[3])
      return "a constant track has no key bits";
    return "";
  }
  codec::FieldBits lo = rotation ? codec::min_rotation_bits(codec) : codec::min_vector_bits(codec);
  codec::FieldBits hi = rotation ? codec::max_rotation_bits(codec) : codec::max_vector_bits(codec);
  if (codec == Codec::velocity_chained) {  // fields set by the encoder: anchor values, block offsets
    hi.b[2] = 32;
    if (!rotation) hi.b[0] = 32;
  }
  const std::string widths = widths_problem(h, lo, hi);
  if (!widths.empty()) return widths;
  if (h.key_bits != expected_key_bits(codec, rotation, h))
    return "keys of " + std::to_string(h.key_bits) + " bits, but its field widths make " +
           std::to_string(expected_key_bits(codec, rotation, h));
  if (h.num_params != expected_params(codec, rotation))
    return "an animated track of this codec has " + std::to_string(expected_params(codec, rotation)) +
           " params, not " + std::to_string(h.num_params);
  return "";
}

}  // namespace vela::io
