// Names of codecs and run-time variants (as the command line spells them: '-'
// between words; '_' is accepted too), which variant plays which codec, and the
// payload size of a track.
#include <algorithm>
#include <string>

#include "codec/codecs.h"
#include "vela/compressed_clip.h"
#include "vela/error.h"

namespace vela {
namespace {

constexpr Codec kCodecs[] = {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe};
constexpr Variant kVariants[] = {
    Variant::straightforward, Variant::slerp180_sincos, Variant::slerp180_poly5, Variant::slerp180_poly7,
    Variant::onlerp,          Variant::expmap_poly,     Variant::expmap_sincos,  Variant::nlerp};

std::string dashed(std::string name) {
  std::replace(name.begin(), name.end(), '_', '-');
  return name;
}

}  // namespace

const char* codec_name(Codec codec) {
  switch (codec) {
    case Codec::velocity:
      return "velocity";
    case Codec::velocity_chained:
      return "velocity-chained";
    case Codec::expmap:
      return "expmap";
    case Codec::keyframe:
      return "keyframe";
  }
  return "unknown";
}

const char* variant_name(Variant variant) {
  switch (variant) {
    case Variant::straightforward:
      return "straightforward";
    case Variant::slerp180_sincos:
      return "slerp180-sincos";
    case Variant::slerp180_poly5:
      return "slerp180-poly5";
    case Variant::slerp180_poly7:
      return "slerp180-poly7";
    case Variant::onlerp:
      return "onlerp";
    case Variant::expmap_poly:
      return "expmap-poly";
    case Variant::expmap_sincos:
      return "expmap-sincos";
    case Variant::nlerp:
      return "nlerp";
  }
  return "unknown";
}

Codec parse_codec(const std::string& name) {
  std::string valid;
  for (const Codec c : kCodecs) {
    if (dashed(name) == codec_name(c)) return c;
    valid += std::string(valid.empty() ? "" : ", ") + codec_name(c);
  }
  throw Error("unknown codec '" + name + "' (valid: " + valid + ")");
}

Variant parse_variant(const std::string& name) {
  std::string valid;
  for (const Variant v : kVariants) {
    if (dashed(name) == variant_name(v)) return v;
    valid += std::string(valid.empty() ? "" : ", ") + variant_name(v);
  }
  throw Error("unknown decoder variant '" + name + "' (valid: " + valid + ")");
}

bool variant_supports(Codec codec, Variant variant) {
  switch (codec) {
    case Codec::velocity:
    case Codec::velocity_chained:
      return variant == Variant::straightforward || variant == Variant::slerp180_sincos ||
             variant == Variant::slerp180_poly5 || variant == Variant::slerp180_poly7 ||
             variant == Variant::onlerp;
    case Codec::expmap:
      return variant == Variant::expmap_poly || variant == Variant::expmap_sincos;
    case Codec::keyframe:
      return variant == Variant::nlerp;
  }
  return false;
}

Variant default_variant(Codec codec) {
  switch (codec) {
    case Codec::velocity:
    // The degree-7 sine: as accurate as sincos for the metric (6.5e-7 rad against
    // 3.3e-7 on random segments, the same bytes and error on the ACL clips; its length
    // is corrected by a Newton step: simd/kernels_impl.h) and 1.4–1.6× faster from a
    // SegmentTable (bench/README.md). Poly5 is not: 1.4e-5 rad.
    case Codec::velocity_chained:
      return Variant::slerp180_poly7;
    case Codec::expmap:
      return Variant::expmap_poly;
    case Codec::keyframe:
      return Variant::nlerp;
  }
  return Variant::slerp180_poly7;
}

uint64_t track_payload_bits(Codec codec, bool rotation, const TrackHeader& header,
                            std::span<const uint8_t> payload) {
  if (header.kind != TrackKind::animated || header.num_keys == 0) return 0;
  const uint64_t keys = header.num_keys;
  if (!rotation)
    return codec == Codec::velocity_chained ? codec::velocity_chained_track_bits(header, payload, false)
                                            : keys * header.key_bits;
  switch (codec) {
    case Codec::velocity:
      return (keys - 1) * header.key_bits;
    case Codec::velocity_chained:
      return codec::velocity_chained_track_bits(header, payload, true);
    case Codec::expmap:
    case Codec::keyframe:
      return keys * header.key_bits;
  }
  return 0;
}

}  // namespace vela
