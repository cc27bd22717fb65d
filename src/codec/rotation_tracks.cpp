// Rotation tracks of every kind: the codec dispatch, constants and bind values.
#include <string>

#include "codec/codecs.h"
#include "vela/error.h"

namespace vela::codec {

FieldBits min_rotation_bits(Codec codec) {
  switch (codec) {
    case Codec::velocity:
      return {{4, 4, 1}};
    case Codec::velocity_chained:
      return {{4, 4, 0}};  // [2] is the encoder's (anchor offsets), not searched
    case Codec::expmap:
      return {{1, 1, 1}};
    case Codec::keyframe:
      return {{4, 0, 0}};
  }
  return {};
}

FieldBits max_rotation_bits(Codec codec) {
  switch (codec) {
    case Codec::velocity:
      return {{20, 24, 28}};
    case Codec::velocity_chained:
      return {{20, 26, 0}};  // grid down to 2^−26 rad keeps |N| < 2^29
    case Codec::expmap:
      return {{28, 28, 28}};
    case Codec::keyframe:
      return {{20, 0, 0}};
  }
  return {};
}

// velocity_chained: only [1] (the grid) is searched; the encoder sets [0] and [2].
FieldBits min_vector_bits(Codec) { return {{0, 0, 0}}; }
FieldBits max_vector_bits(Codec codec) {
  return codec == Codec::velocity_chained ? FieldBits{{0, 32, 0}} : FieldBits{{30, 30, 30}};
}

EncodedTrack encode_rotation_track(Codec codec, const RotationTrackInput& input,
                                   std::vector<Quatd>* chain_poses) {
  if (input.frames.size() < 2) throw Error("encode: an animated rotation track needs at least 2 keys");
  switch (codec) {
    case Codec::velocity:
      return encode_velocity_track(input);
    case Codec::velocity_chained:
      return encode_velocity_chained_track(input, chain_poses);
    case Codec::expmap:
      return encode_expmap_track(input);
    case Codec::keyframe:
      return encode_keyframe_track(input);
  }
  throw Error("encode: unknown codec " + std::to_string(int(codec)));
}

EncodedTrack encode_constant_rotation(Quatd q) {
  q = normalize(q);
  EncodedTrack track;
  track.params = {float(q.x), float(q.y), float(q.z), float(q.w)};
  track.header.kind = TrackKind::constant;
  track.header.num_keys = 1;
  track.header.num_params = 4;
  return track;
}

EncodedTrack encode_bind_track() { return {}; }

Quatd constant_rotation_value(const TrackView& view) {
  return normalize(
      Quatd(double(view.params[0]), double(view.params[1]), double(view.params[2]), double(view.params[3])));
}

RotationSegment decode_rotation(const TrackView& view, uint32_t frame, Quatd bind,
                                const RotationSegment* previous) {
  switch (view.header.kind) {
    case TrackKind::bind:
      return constant_rotation_segment(normalize(bind), view.codec);
    case TrackKind::constant:
      return constant_rotation_segment(constant_rotation_value(view), view.codec);
    case TrackKind::animated:
      break;
  }
  const uint32_t key = segment_key(view.frames, frame);
  switch (view.codec) {
    case Codec::velocity:
      return decode_velocity_key(view, key);
    case Codec::velocity_chained:
      return decode_velocity_chained_key(view, key, previous);
    case Codec::expmap:
      return decode_expmap_key(view, key);
    case Codec::keyframe:
      return decode_keyframe_key(view, key);
  }
  throw Error("decode: unknown codec " + std::to_string(int(view.codec)));
}

}  // namespace vela::codec
