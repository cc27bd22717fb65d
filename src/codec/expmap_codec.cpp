// The exp-map codec: a key stores a rotation vector (three range-reduced fixed
// point components; the 2·3 range floats are the track's params); between keys
// the runtime lerps the vector and takes exp.
//
// Logs are chosen continuous along the track (quat_log_continuous), which keeps
// the ranges compact, and re-based by 2π along their axis when they would leave
// |v| < 2π − margin (the run-time exp kernels are valid up to 2π). A re-based key
// is no longer next to its neighbour, so the decoder picks, per segment, the
// representatives v or v − 2π·v̂ of its two ends that are nearest each other:
// each segment interpolates continuously, and |v| stays <= 2π along it (|v| is
// convex along a line).
#include <algorithm>
#include <cmath>

#include "codec/codecs.h"
#include "codec/expmap_layout.h"
#include "vela/quantize.h"

namespace vela::codec {
namespace {

constexpr double kRebaseAbove = kExpmapTwoPi - 0.5;

FieldBits bits_of(const TrackHeader& h) { return {{h.bits[0], h.bits[1], h.bits[2]}}; }

int record_bits(const FieldBits& bits) { return bits.b[0] + bits.b[1] + bits.b[2]; }

Vec3d other_representative(Vec3d v) {
  const double len = length(v);
  if (!(len > kExpmapShortest)) return v;
  return v * ((len - kExpmapTwoPi) / len);
}

}  // namespace

EncodedTrack encode_expmap_track(const RotationTrackInput& in) {
  const size_t n = in.frames.size();
  std::vector<Vec3d> logs(n);
  Vec3d previous{0, 0, 0};
  for (size_t k = 0; k < n; ++k) {
    Vec3d v =
        k == 0 ? quat_log(in.samples[in.frames[0]]) : quat_log_continuous(in.samples[in.frames[k]], previous);
    if (length(v) > kRebaseAbove) v = other_representative(v);
    logs[k] = previous = v;
  }
  EncodedTrack track;
  FloatRange ranges[3];
  for (int c = 0; c < 3; ++c) {
    double lo = logs[0][c], hi = logs[0][c];
    for (const Vec3d& v : logs) lo = std::min(lo, v[c]), hi = std::max(hi, v[c]);
    ranges[c] = float_range(lo, hi);
  }
  track.params = {ranges[0].min,    ranges[1].min,    ranges[2].min,
                  ranges[0].extent, ranges[1].extent, ranges[2].extent};
  for (const Vec3d& v : logs)
    for (int c = 0; c < 3; ++c)
      track.bits.write(encode_field(v[c], ranges[c].range(), in.bits.b[c]), in.bits.b[c]);
  track.frames.assign(in.frames.begin(), in.frames.end());
  TrackHeader& h = track.header;
  h.kind = TrackKind::animated;
  for (int i = 0; i < 3; ++i) h.bits[i] = in.bits.b[i];
  h.key_bits = uint16_t(record_bits(in.bits));
  h.num_keys = uint32_t(n);
  h.num_params = 6;
  return track;
}

namespace {

Vec3d read_log(const TrackView& view, const FieldBits& bits, uint32_t key) {
  const quant::BitReader in = view.reader();
  uint64_t offset = view.header.bit_offset + uint64_t(key) * view.header.key_bits;
  Vec3d v;
  for (int c = 0; c < 3; ++c) {
    const quant::Range range{double(view.params[c]), double(view.params[3 + c])};
    v[c] = decode_field(uint32_t(in.read(offset, bits.b[c])), range, bits.b[c]);
    offset += bits.b[c];
  }
  return v;
}

double distance_squared(Vec3d a, Vec3d b) { return dot(a - b, a - b); }

// A key's segment without its poses; `end`: the rotation vector it ends at. (Returned
// by value, so that the caller's object is the result: runtime/segment_fetch.cpp.)
RotationSegment expmap_key(const TrackView& view, uint32_t key, Vec3d& end) {
  const FieldBits bits = bits_of(view.header);
  const Vec3d a = read_log(view, bits, key), b = read_log(view, bits, key + 1);
  const Vec3d as[2] = {a, other_representative(a)}, bs[2] = {b, other_representative(b)};
  int best_a = 0, best_b = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      if (distance_squared(as[i], bs[j]) < distance_squared(as[best_a], bs[best_b])) best_a = i, best_b = j;
  RotationSegment s;
  s.key = key;
  s.frame0 = view.frames[key];
  s.frame1 = view.frames[key + 1];
  const double span = double(s.frame1 - s.frame0);
  s.v0 = as[best_a];
  s.delta = (bs[best_b] - as[best_a]) * (1.0 / span);
  s.axis = {1, 0, 0};
  s.speed = 0;
  end = bs[best_b];
  return s;
}

}  // namespace

RotationSegment decode_expmap_key_vectors(const TrackView& view, uint32_t key) {
  Vec3d end;
  return expmap_key(view, key, end);
}

RotationSegment decode_expmap_key(const TrackView& view, uint32_t key) {
  Vec3d end;
  RotationSegment s = expmap_key(view, key, end);
  s.q = quat_exp(s.v0);
  s.q1 = quat_exp(end);
  return s;
}

}  // namespace vela::codec
