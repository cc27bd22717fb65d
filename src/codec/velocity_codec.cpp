// The velocity codec: every key stores its pose (smallest three) and the angular
// velocity that carries it to the next key's decoded pose by the next key's
// frame, as a unit axis (precise octahedral) and an angle in [0, extent] (fixed
// point; extent, the track's largest angle, is its one param). The segment's
// speed is angle / (frame1 − frame0).
#include <algorithm>
#include <cmath>

#include "codec/chain_math.h"
#include "codec/codecs.h"
#include "vela/quantize.h"

namespace vela::codec {
namespace velocity_detail {

void fit(Quatd from, Quatd to, Vec3d& axis, double& angle) {
  to_axis_angle(normalize(conjugate(from) * to), axis, angle);
  if (!(angle > 0)) axis = {1, 0, 0}, angle = 0;
}

void write_velocity(quant::BitWriter& out, Vec3d axis, double angle, double angle_extent,
                    const FieldBits& bits) {
  const quant::OctCode code = quant::encode_octahedral_precise(axis, bits.b[1]);
  out.write(code.u, bits.b[1]);
  out.write(code.v, bits.b[1]);
  out.write(encode_field(angle, {0.0, angle_extent}, bits.b[2]), bits.b[2]);
}

void read_velocity(const quant::BitReader& in, uint64_t offset, double angle_extent, const FieldBits& bits,
                   Vec3d& axis, double& angle) {
  quant::OctCode code;
  code.u = uint32_t(in.read(offset, bits.b[1]));
  code.v = uint32_t(in.read(offset + bits.b[1], bits.b[1]));
  axis = quant::decode_octahedral(code, bits.b[1]);
  angle = decode_field(uint32_t(in.read(offset + 2u * bits.b[1], bits.b[2])), {0.0, angle_extent}, bits.b[2]);
}

}  // namespace velocity_detail

namespace {

using namespace velocity_detail;

FieldBits bits_of(const TrackHeader& h) { return {{h.bits[0], h.bits[1], h.bits[2]}}; }

}  // namespace

EncodedTrack encode_velocity_track(const RotationTrackInput& in) {
  const size_t n = in.frames.size();
  const FieldBits& bits = in.bits;
  std::vector<uint64_t> pose_codes(n - 1);
  std::vector<Quatd> poses(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) {
    pose_codes[k] = quant::encode_smallest_three(in.samples[in.frames[k]], bits.b[0]);
    poses[k] = quant::decode_smallest_three(pose_codes[k], bits.b[0]);
  }
  std::vector<Vec3d> axes(n - 1);
  std::vector<double> angles(n - 1);
  double largest = 0;
  for (size_t k = 0; k + 1 < n; ++k) {
    const Quatd target = k + 2 < n ? poses[k + 1] : in.samples[in.frames[n - 1]];
    fit(poses[k], target, axes[k], angles[k]);
    largest = std::max(largest, angles[k]);
  }
  EncodedTrack track;
  const FloatRange range = float_range(0.0, largest);
  track.params = {range.extent};
  for (size_t k = 0; k + 1 < n; ++k) {
    track.bits.write(pose_codes[k], pose_bits(bits));
    write_velocity(track.bits, axes[k], angles[k], range.extent, bits);
  }
  track.frames.assign(in.frames.begin(), in.frames.end());
  TrackHeader& h = track.header;
  h.kind = TrackKind::animated;
  for (int i = 0; i < 3; ++i) h.bits[i] = bits.b[i];
  h.key_bits = uint16_t(pose_bits(bits) + velocity_bits(bits));
  h.num_keys = uint32_t(n);
  h.num_params = 1;
  return track;
}

RotationSegment decode_velocity_key(const TrackView& view, uint32_t key) {
  const FieldBits bits = bits_of(view.header);
  const quant::BitReader in = view.reader();
  const uint64_t offset = view.header.bit_offset + uint64_t(key) * view.header.key_bits;
  const Quatd q = quant::decode_smallest_three(in.read(offset, pose_bits(bits)), bits.b[0]);
  Vec3d axis;
  double angle = 0;
  read_velocity(in, offset + pose_bits(bits), double(view.params[0]), bits, axis, angle);
  return velocity_segment(key, view.frames[key], view.frames[key + 1], q, axis, angle);
}

}  // namespace vela::codec
