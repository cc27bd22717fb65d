#include "codec/track_view.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vela/error.h"

namespace vela::codec {
namespace {

const TrackHeader& header_of(const CompressedClip& clip, TrackType type, uint32_t joint) {
  const std::vector<TrackHeader>& list =
      type == TrackType::rotation ? clip.rotations
                                  : (type == TrackType::translation ? clip.translations : clip.scales);
  if (joint >= list.size())
    throw Error(clip.name + ": decode: joint " + std::to_string(joint) + " has no track (the clip has " +
                std::to_string(list.size()) + ")");
  return list[joint];
}

template <class T>
std::span<const T> checked_span(const std::vector<T>& all, uint64_t first, uint64_t count, const char* what,
                                const CompressedClip& clip, uint32_t joint) {
  if (first > all.size() || count > all.size() - first)
    throw Error(clip.name + ": decode: joint " + std::to_string(joint) + ": " + what + " [" +
                std::to_string(first) + ", +" + std::to_string(count) + ") is outside the clip's " +
                std::to_string(all.size()));
  return std::span<const T>(all).subspan(first, count);
}

}  // namespace

TrackView track_view(const CompressedClip& clip, TrackType type, uint32_t joint) {
  const TrackHeader& h = header_of(clip, type, joint);
  TrackView view;
  view.header = h;
  view.num_samples = clip.num_samples;
  view.codec = clip.codec;
  view.payload = clip.payload;
  view.params = checked_span(clip.params, h.first_param, h.num_params, "params", clip, joint);
  if (h.kind == TrackKind::animated) {
    if (h.num_keys < 2)
      throw Error(clip.name + ": decode: joint " + std::to_string(joint) +
                  ": an animated track needs 2 keys");
    view.frames = checked_span(clip.key_frames, h.first_key, h.num_keys, "key frames", clip, joint);
    view.anchors = checked_span(clip.anchor_keys, h.first_anchor, h.num_anchors, "anchors", clip, joint);
    // A velocity-chained track's size is the sum of its blocks: walking them on every
    // call would cost more than the decode, and every read of the payload is checked
    // anyway, so only the start is checked here (the loader checks the whole track).
    const uint64_t bits = clip.codec == Codec::velocity_chained
                              ? 0
                              : track_payload_bits(clip.codec, type == TrackType::rotation, h, clip.payload);
    if (h.bit_offset > uint64_t(clip.payload.size()) * 8 ||
        bits > uint64_t(clip.payload.size()) * 8 - h.bit_offset)
      throw Error(clip.name + ": decode: joint " + std::to_string(joint) + ": keys go past the payload");
  }
  return view;
}

// Branchless (a conditional move a halving): a random seek searches every animated
// track, and std::upper_bound's branches went the wrong way about half the time,
// each discarding the key decodes in flight behind it.
uint32_t segment_key(std::span<const uint32_t> frames, uint32_t frame) {
  if (frames.size() < 2) return 0;
  // The last of frames[0 .. size − 2] at or before `frame` (else the first).
  const uint32_t* base = frames.data();
  for (size_t count = frames.size() - 1; count > 1;) {
    const size_t half = count / 2;
    base = base[half] <= frame ? base + half : base;
    count -= half;
  }
  return uint32_t(base - frames.data());
}

FloatRange float_range(double lo, double hi) {
  FloatRange r;
  r.min = float(lo);
  while (double(r.min) > lo) r.min = std::nextafter(r.min, -std::numeric_limits<float>::infinity());
  r.extent = float(hi - double(r.min));
  while (double(r.min) + double(r.extent) < hi)
    r.extent = std::nextafter(r.extent, std::numeric_limits<float>::infinity());
  return r;
}

uint32_t encode_field(double value, const quant::Range& range, int bits) {
  if (bits == 0) return 0;
  return quant::encode_in_range(std::clamp(value, range.min, range.min + range.extent), range, bits);
}

double decode_field(uint32_t code, const quant::Range& range, int bits) {
  if (bits == 0) return range.min;
  return quant::decode_in_range(code, range, bits);
}

RotationSegment constant_rotation_segment(Quatd q, Codec codec) {
  RotationSegment s;
  s.key = 0;
  s.frame0 = 0;
  s.frame1 = UINT32_MAX;
  s.q = q;
  s.q1 = q;
  s.axis = {1, 0, 0};
  s.speed = 0;
  s.v0 = codec == Codec::expmap ? quat_log(q) : Vec3d{0, 0, 0};
  s.delta = {0, 0, 0};
  return s;
}

VectorSegment constant_vector_segment(Vec3d v) {
  VectorSegment s;
  s.key = 0;
  s.frame0 = 0;
  s.frame1 = UINT32_MAX;
  s.value = v;
  s.velocity = {0, 0, 0};
  return s;
}

}  // namespace vela::codec
