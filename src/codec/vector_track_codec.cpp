// Translations and scales: a key stores the value (three range-reduced fixed
// point components; mins and extents are the track's 6 params); the runtime
// lerps between keys. Any value works, including zero and negative scale.
#include <algorithm>

#include "codec/codecs.h"
#include "vela/quantize.h"

namespace vela::codec {

EncodedTrack encode_vector_track(const VectorTrackInput& in) {
  EncodedTrack track;
  FloatRange ranges[3];
  for (int c = 0; c < 3; ++c) {
    double lo = in.samples[in.frames[0]][c], hi = lo;
    for (const uint32_t f : in.frames)
      lo = std::min(lo, in.samples[f][c]), hi = std::max(hi, in.samples[f][c]);
    ranges[c] = float_range(lo, hi);
  }
  track.params = {ranges[0].min,    ranges[1].min,    ranges[2].min,
                  ranges[0].extent, ranges[1].extent, ranges[2].extent};
  for (const uint32_t f : in.frames)
    for (int c = 0; c < 3; ++c)
      track.bits.write(encode_field(in.samples[f][c], ranges[c].range(), in.bits.b[c]), in.bits.b[c]);
  track.frames.assign(in.frames.begin(), in.frames.end());
  TrackHeader& h = track.header;
  h.kind = TrackKind::animated;
  for (int i = 0; i < 3; ++i) h.bits[i] = in.bits.b[i];
  h.key_bits = uint16_t(in.bits.b[0] + in.bits.b[1] + in.bits.b[2]);
  h.num_keys = uint32_t(in.frames.size());
  h.num_params = 6;
  return track;
}

EncodedTrack encode_constant_vector(Vec3d v) {
  EncodedTrack track;
  track.params = {float(v.x), float(v.y), float(v.z)};
  track.header.kind = TrackKind::constant;
  track.header.num_keys = 1;
  track.header.num_params = 3;
  return track;
}

namespace {

Vec3d read_value(const TrackView& view, uint32_t key) {
  const quant::BitReader in = view.reader();
  uint64_t offset = view.header.bit_offset + uint64_t(key) * view.header.key_bits;
  Vec3d v;
  for (int c = 0; c < 3; ++c) {
    const int bits = view.header.bits[c];
    const quant::Range range{double(view.params[c]), double(view.params[3 + c])};
    v[c] = decode_field(uint32_t(in.read(offset, bits)), range, bits);
    offset += uint64_t(bits);
  }
  return v;
}

}  // namespace

VectorSegment decode_vector(const TrackView& view, uint32_t frame, Vec3d bind,
                            const VectorSegment* previous) {
  switch (view.header.kind) {
    case TrackKind::bind:
      return constant_vector_segment(bind);
    case TrackKind::constant:
      return constant_vector_segment(
          {double(view.params[0]), double(view.params[1]), double(view.params[2])});
    case TrackKind::animated:
      break;
  }
  const uint32_t key = segment_key(view.frames, frame);
  if (view.codec == Codec::velocity_chained) return decode_chained_vector_key(view, key, previous);
  VectorSegment s;
  s.key = key;
  s.frame0 = view.frames[key];
  s.frame1 = view.frames[key + 1];
  s.value = read_value(view, key);
  s.velocity = (read_value(view, key + 1) - s.value) * (1.0 / double(s.frame1 - s.frame0));
  return s;
}

}  // namespace vela::codec
