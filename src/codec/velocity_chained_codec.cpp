// The chained velocity codec: a key stores only the angular velocity (axis +
// angle, as in the velocity codec); its pose is where the previous segment ends
// (chain_math.h). Each velocity is fitted from the decoded chain pose to the
// source pose at the next key, so quantization error does not accumulate. Full
// poses (smallest three) are stored for anchor keys — key 0, then at least every
// anchor_keys keys and every anchor_frames frames — after the velocity records,
// so a seek replays at most that many segments.
#include <algorithm>
#include <cmath>

#include "codec/chain_math.h"
#include "codec/codecs.h"
#include "vela/error.h"
#include "vela/quantize.h"

namespace vela::codec {
namespace {

using namespace velocity_detail;

FieldBits bits_of(const TrackHeader& h) { return {{h.bits[0], h.bits[1], h.bits[2]}}; }

std::vector<uint32_t> choose_anchors(const RotationTrackInput& in) {
  const uint32_t every = std::max<uint32_t>(1, in.anchor_keys);
  std::vector<uint32_t> anchors = {0};
  for (uint32_t k = 1; k + 1 < uint32_t(in.frames.size()); ++k) {
    const uint32_t last = anchors.back();
    if (k - last >= every || double(in.frames[k] - in.frames[last]) >= in.anchor_frames) anchors.push_back(k);
  }
  return anchors;
}

struct Chain {
  std::vector<Vec3d> axes;
  std::vector<double> angles;
  std::vector<Quatd> poses;  // at every key but the last
  double largest = 0;        // largest fitted angle
};

// Runs the chain with velocities quantized against `extent` (or unquantized if
// extent < 0, to find the range).
Chain run_chain(const RotationTrackInput& in, const std::vector<uint32_t>& anchors,
                const std::vector<Quatd>& anchor_poses, double extent) {
  const size_t n = in.frames.size();
  Chain chain;
  chain.axes.resize(n - 1);
  chain.angles.resize(n - 1);
  chain.poses.resize(n - 1);
  size_t next_anchor = 0;
  Quatd pose;
  for (uint32_t k = 0; k + 1 < n; ++k) {
    if (next_anchor < anchors.size() && anchors[next_anchor] == k) pose = anchor_poses[next_anchor++];
    chain.poses[k] = pose;
    Vec3d axis;
    double angle = 0;
    fit(pose, in.samples[in.frames[k + 1]], axis, angle);
    chain.largest = std::max(chain.largest, angle);
    if (extent >= 0) {
      // What the decoder will read back.
      quant::BitWriter scratch;
      write_velocity(scratch, axis, angle, extent, in.bits);
      read_velocity(quant::BitReader(scratch.bytes()), 0, extent, in.bits, axis, angle);
    }
    chain.axes[k] = axis;
    chain.angles[k] = angle;
    pose = chain_end(velocity_segment(k, in.frames[k], in.frames[k + 1], pose, axis, angle));
  }
  return chain;
}

}  // namespace

EncodedTrack encode_velocity_chained_track(const RotationTrackInput& in, std::vector<Quatd>* chain_poses) {
  const size_t n = in.frames.size();
  const FieldBits& bits = in.bits;
  const std::vector<uint32_t> anchors = choose_anchors(in);
  std::vector<uint64_t> anchor_codes(anchors.size());
  std::vector<Quatd> anchor_poses(anchors.size());
  for (size_t i = 0; i < anchors.size(); ++i) {
    anchor_codes[i] = quant::encode_smallest_three(in.samples[in.frames[anchors[i]]], bits.b[0]);
    anchor_poses[i] = quant::decode_smallest_three(anchor_codes[i], bits.b[0]);
  }
  // The angle range comes from an unquantized chain; the quantized chain fits
  // slightly different angles, so widen the range until none is clamped.
  double largest = run_chain(in, anchors, anchor_poses, -1.0).largest;
  FloatRange range = float_range(0.0, std::min(largest * (1.0 + 1.0 / 64), 3.14159265358979323846));
  Chain chain;
  for (int attempt = 0;; ++attempt) {
    chain = run_chain(in, anchors, anchor_poses, range.extent);
    if (chain.largest <= double(range.extent) || attempt == 3) break;
    range = float_range(0.0, std::min(chain.largest * (1.0 + 1.0 / 16), 3.14159265358979323846));
  }
  EncodedTrack track;
  track.params = {range.extent};
  for (size_t k = 0; k + 1 < n; ++k)
    write_velocity(track.bits, chain.axes[k], chain.angles[k], range.extent, bits);
  for (const uint64_t code : anchor_codes) track.bits.write(code, pose_bits(bits));
  track.frames.assign(in.frames.begin(), in.frames.end());
  track.anchors = anchors;
  TrackHeader& h = track.header;
  h.kind = TrackKind::animated;
  for (int i = 0; i < 3; ++i) h.bits[i] = bits.b[i];
  h.key_bits = uint16_t(velocity_bits(bits));
  h.num_keys = uint32_t(n);
  h.num_params = 1;
  h.num_anchors = uint32_t(anchors.size());
  if (chain_poses) *chain_poses = chain.poses;
  return track;
}

namespace {

Quatd read_anchor(const TrackView& view, const FieldBits& bits, size_t anchor_index) {
  const uint64_t offset = view.header.bit_offset + uint64_t(view.header.num_keys - 1) * view.header.key_bits +
                          uint64_t(anchor_index) * pose_bits(bits);
  return quant::decode_smallest_three(view.reader().read(offset, pose_bits(bits)), bits.b[0]);
}

RotationSegment segment_from(const TrackView& view, const FieldBits& bits, uint32_t key, Quatd pose) {
  Vec3d axis;
  double angle = 0;
  read_velocity(view.reader(), view.header.bit_offset + uint64_t(key) * view.header.key_bits,
                double(view.params[0]), bits, axis, angle);
  return velocity_segment(key, view.frames[key], view.frames[key + 1], pose, axis, angle);
}

}  // namespace

RotationSegment decode_velocity_chained_key(const TrackView& view, uint32_t key,
                                            const RotationSegment* previous) {
  const FieldBits bits = bits_of(view.header);
  if (view.anchors.empty() || view.anchors[0] != 0)
    throw Error("decode: a velocity_chained track must have an anchor at key 0");
  // The anchor at or before `key`.
  const auto it = std::upper_bound(view.anchors.begin(), view.anchors.end(), key) - 1;
  const size_t anchor_index = size_t(it - view.anchors.begin());
  const uint32_t anchor_key = *it;
  if (anchor_key == key) return segment_from(view, bits, key, read_anchor(view, bits, anchor_index));
  if (previous && previous->key == key) return *previous;
  if (previous && previous->key + 1 == key) return segment_from(view, bits, key, chain_end(*previous));
  RotationSegment segment = segment_from(view, bits, anchor_key, read_anchor(view, bits, anchor_index));
  for (uint32_t k = anchor_key + 1; k <= key; ++k) segment = segment_from(view, bits, k, chain_end(segment));
  return segment;
}

}  // namespace vela::codec
