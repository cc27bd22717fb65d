// The keyframe codec (ozz-animation's way): quaternion keys in smallest three,
// nlerp between consecutive keys.
#include "codec/codecs.h"
#include "vela/quantize.h"

namespace vela::codec {

EncodedTrack encode_keyframe_track(const RotationTrackInput& in) {
  const int bits = in.bits.b[0];
  EncodedTrack track;
  for (const uint32_t frame : in.frames)
    track.bits.write(quant::encode_smallest_three(in.samples[frame], bits), 2 + 3 * bits);
  track.frames.assign(in.frames.begin(), in.frames.end());
  TrackHeader& h = track.header;
  h.kind = TrackKind::animated;
  h.bits[0] = uint8_t(bits);
  h.key_bits = uint16_t(2 + 3 * bits);
  h.num_keys = uint32_t(in.frames.size());
  return track;
}

RotationSegment decode_keyframe_key(const TrackView& view, uint32_t key) {
  const int bits = view.header.bits[0];
  const quant::BitReader in = view.reader();
  const uint64_t offset = view.header.bit_offset + uint64_t(key) * view.header.key_bits;
  RotationSegment s;
  s.key = key;
  s.frame0 = view.frames[key];
  s.frame1 = view.frames[key + 1];
  s.q = quant::decode_smallest_three(in.read(offset, 2 + 3 * bits), bits);
  s.q1 =
      align_to(quant::decode_smallest_three(in.read(offset + view.header.key_bits, 2 + 3 * bits), bits), s.q);
  s.axis = {1, 0, 0};
  s.speed = 0;
  return s;
}

}  // namespace vela::codec
