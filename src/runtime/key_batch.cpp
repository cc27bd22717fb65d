#include "runtime/key_batch.h"

#include <algorithm>
#include <array>
#include <limits>

#include "codec/chain_math.h"
#include "codec/codecs.h"
#include "quant/checks.h"
#include "runtime/lane_writers.h"

namespace vela::runtime {
namespace {

constexpr int kWidestField = 24;  // the widest the kernels' tests cover exhaustively

// 1 / scale rounded to nearest, for every width up to kWidestField (computed by the
// compiler): a snorm's half range 2^(bits-1) - 1 (from 2 bits), a unorm's 2^bits - 1.
constexpr std::array<double, kWidestField + 1> kInverseHalfRange = [] {
  std::array<double, kWidestField + 1> inverse{};
  for (int bits = 2; bits <= kWidestField; ++bits)
    inverse[size_t(bits)] = 1.0 / double((uint64_t(1) << (bits - 1)) - 1);
  return inverse;
}();
constexpr std::array<double, kWidestField + 1> kInverseUnormScale = [] {
  std::array<double, kWidestField + 1> inverse{};
  for (int bits = 1; bits <= kWidestField; ++bits)
    inverse[size_t(bits)] = 1.0 / double((uint64_t(1) << bits) - 1);
  return inverse;
}();
// 1.0 / n for segments shorter than 256 frames (the 1 / span of the expmap codec's
// rotations and of translations and scales).
constexpr std::array<double, 256> kInverseFrames = [] {
  std::array<double, 256> inverse{};
  inverse[0] = std::numeric_limits<double>::infinity();  // 1.0 / 0.0
  for (size_t n = 1; n < inverse.size(); ++n) inverse[n] = 1.0 / double(n);
  return inverse;
}();

bool within(int bits, int lo, int hi) { return bits >= lo && bits <= hi; }

// A smallest-three code (its fields LSB first: the dropped index, then the kept
// components in index order; the bits above them are ignored) into lane l.
void stage_smallest_three(simd::SmallestThreeLanes& lanes, size_t l, uint64_t code, int bits) {
  lanes.code[l] = code;
  lanes.bits[l] = uint64_t(bits);
  lanes.half[l] = quant::detail::snorm_half_range(bits);
  lanes.inverse_half[l] = kInverseHalfRange[size_t(bits)];
}

// A unorm field's scale and inverse (a 0-bit field: code 0, scale 1, and its range's
// extent is given as 0 so that it decodes to the range's min, as codec::decode_field
// does).
void stage_unorm_scale(double& scale, double& inverse, int bits) {
  scale = bits == 0 ? 1.0 : quant::detail::max_code(bits);
  inverse = bits == 0 ? 1.0 : kInverseUnormScale[size_t(bits)];
}

uint64_t key_offset(const codec::TrackView& view, uint32_t key) {
  return view.header.bit_offset + uint64_t(key) * view.header.key_bits;
}

// As codec::decode_keyframe_key reads the segment's two keys.
template <class Pending>
void stage(simd::KeyframeKeys& lanes, size_t l, const Pending& p) {
  const codec::TrackView& view = *p.view;
  const int bits = view.header.bits[0];
  const quant::BitReader in = view.reader();
  const uint64_t offset = key_offset(view, p.key);
  stage_smallest_three(lanes.pose[0], l, in.read_unmasked(offset, 2 + 3 * bits), bits);
  stage_smallest_three(lanes.pose[1], l, in.read_unmasked(offset + view.header.key_bits, 2 + 3 * bits), bits);
}

// As codec::decode_velocity_key reads the key: pose, axis u and v, angle.
template <class Pending>
void stage(simd::VelocityKeys& lanes, size_t l, const Pending& p) {
  const codec::TrackView& view = *p.view;
  const int pose_bits = view.header.bits[0], axis_bits = view.header.bits[1],
            angle_bits = view.header.bits[2];
  const quant::BitReader in = view.reader();
  uint64_t offset = key_offset(view, p.key);
  stage_smallest_three(lanes.pose, l, in.read_unmasked(offset, 2 + 3 * pose_bits), pose_bits);
  offset += 2 + 3 * pose_bits;
  lanes.axis_angle[l] = in.read_unmasked(offset, 2 * axis_bits + angle_bits);
  lanes.axis_bits[l] = uint64_t(axis_bits);
  lanes.angle_bits[l] = uint64_t(angle_bits);
  lanes.axis_half[l] = quant::detail::snorm_half_range(axis_bits);
  lanes.axis_inverse_half[l] = kInverseHalfRange[size_t(axis_bits)];
  stage_unorm_scale(lanes.angle_scale[l], lanes.angle_inverse_scale[l], angle_bits);
  lanes.angle_extent[l] = angle_bits == 0 ? 0.0 : double(view.params[0]);
  lanes.frames[l] = codec::segment_frames(view.frames[p.key], view.frames[p.key + 1]);
}

// As codec::expmap_key (read_log) and codec::decode_vector (read_value) read the
// segment's two keys: three range fields each.
template <class Pending>
void stage(simd::VectorKeys& lanes, size_t l, const Pending& p) {
  const codec::TrackView& view = *p.view;
  const quant::BitReader in = view.reader();
  const int total = view.header.bits[0] + view.header.bits[1] + view.header.bits[2];
  for (int which = 0; which < 2; ++which)
    lanes.code[which][l] = in.read_unmasked(key_offset(view, p.key + uint32_t(which)), total);
  for (int c = 0; c < 3; ++c) {
    lanes.bits[c][l] = uint64_t(view.header.bits[c]);
    stage_unorm_scale(lanes.scale[c][l], lanes.inverse_scale[c][l], view.header.bits[c]);
    lanes.min[c][l] = double(view.params[c]);
    lanes.extent[c][l] = view.header.bits[c] == 0 ? 0.0 : double(view.params[3 + c]);
  }
  const uint32_t span =
      view.frames[p.key + 1] - view.frames[p.key];  // (a uint32 difference, as they take it)
  lanes.inverse_frames[l] = span < kInverseFrames.size() ? kInverseFrames[span] : 1.0 / double(span);
}

// Lane l's constants into joint j's lane of `out`, as write_rotation and write_vector
// write them.
template <class Lanes>
void write_poses(const Lanes& lanes, size_t l, size_t j, RotationStore& out) {
  for (int c = 0; c < 4; ++c) {
    out.a[c][j] = lanes.a[c][l];
    out.b[c][j] = lanes.b[c][l];
  }
}

template <class Pending>
void write(const simd::KeyframeKeys& lanes, size_t l, const Pending& p, RotationStore& out) {
  write_poses(lanes, l, p.joint, out);
  // (A validated clip's key frames increase up to its last frame, runtime::validated_track_views:
  // frame1 is never kForever here.)
  out.rate[p.joint] = keyframe_rate(p.view->frames[p.key], p.view->frames[p.key + 1]);
}

template <class Pending>
void write(const simd::VelocityKeys& lanes, size_t l, const Pending& p, RotationStore& out) {
  write_poses(lanes, l, p.joint, out);
  for (int c = 0; c < 3; ++c) out.c[c][p.joint] = lanes.c[c][l];
  out.rate[p.joint] = lanes.rate[l];
}

template <class Pending>
void write(const simd::VectorKeys& lanes, size_t l, const Pending& p, RotationStore& out) {  // expmap
  for (int c = 0; c < 3; ++c) {
    out.c[c][p.joint] = lanes.v0[c][l];
    out.d[c][p.joint] = lanes.delta[c][l];
  }
}

template <class Pending>
void write(const simd::VectorKeys& lanes, size_t l, const Pending& p, VectorStore& out) {
  for (int c = 0; c < 3; ++c) {
    out.value[c][p.joint] = lanes.v0[c][l];
    out.velocity[c][p.joint] = lanes.delta[c][l];
  }
}

// (A key's fields are read at once: 64 bits at most together.)
bool range_fields_within(const codec::TrackView& view) {
  const int b0 = view.header.bits[0], b1 = view.header.bits[1], b2 = view.header.bits[2];
  return within(b0, 0, kWidestField) && within(b1, 0, kWidestField) && within(b2, 0, kWidestField) &&
         b0 + b1 + b2 <= 64 && view.params.size() >= 6;
}

bool rotation_taken(const codec::TrackView& view) {
  const int b0 = view.header.bits[0], b1 = view.header.bits[1], b2 = view.header.bits[2];
  switch (view.codec) {
    case Codec::keyframe:
      return within(b0, 2, 20);
    case Codec::velocity:
      return within(b0, 2, 20) && within(b1, 4, kWidestField) && within(b2, 0, kWidestField) &&
             2 * b1 + b2 <= 64 && !view.params.empty();
    case Codec::expmap:
      return range_fields_within(view);
    case Codec::velocity_chained:
      return false;
  }
  return false;
}

}  // namespace

template <class Segment>
bool KeyBatch<Segment>::takes(const codec::TrackView& view) {
  if (view.header.kind != TrackKind::animated) return false;
  if constexpr (std::is_same_v<Segment, RotationSegment>)
    return rotation_taken(view);
  else
    return view.codec != Codec::velocity_chained && range_fields_within(view);
}

template <class Segment>
template <class Lanes>
void KeyBatch<Segment>::flush_as(void (*decode)(Lanes&), Store& out) {
  // One per thread and kind of lanes, hot in cache whichever Context runs (lanes
  // past `count` hold what an earlier batch left, or zeros: computed and ignored).
  static thread_local Lanes lanes{};
  try {
    for (size_t begin = 0; begin < pending_.size(); begin += simd::kKeyLanes) {
      lanes.count = std::min(simd::kKeyLanes, pending_.size() - begin);
      for (size_t l = 0; l < lanes.count; ++l) stage(lanes, l, pending_[begin + l]);
      decode(lanes);
      for (size_t l = 0; l < lanes.count; ++l) {
        const Pending& p = pending_[begin + l];
        write(lanes, l, p, out);
        const uint32_t frame0 = p.view->frames[p.key], frame1 = p.view->frames[p.key + 1];
        out.frame0[p.joint] = stream_frame(frame0);
        out.frame1[p.joint] = stream_frame(frame1);
        p.segment->key = p.key;
        p.segment->frame0 = frame0;
        p.segment->frame1 = frame1;
      }
    }
  } catch (...) {
    abandon();
    throw;
  }
  pending_.clear();
}

template <class Segment>
void KeyBatch<Segment>::flush(const simd::KernelTable& kernels, Store& out) {
  if (pending_.empty()) return;
  if constexpr (std::is_same_v<Segment, VectorSegment>) {
    flush_as(kernels.decode_vector_keys, out);
  } else {
    switch (pending_.front().view->codec) {  // (a clip's tracks are all of its codec)
      case Codec::keyframe:
        return flush_as(kernels.decode_keyframe_keys, out);
      case Codec::velocity:
        return flush_as(kernels.decode_velocity_keys, out);
      case Codec::expmap:
        return flush_as(kernels.decode_expmap_keys, out);
      case Codec::velocity_chained:
        abandon();  // (takes() takes no track of it)
    }
  }
}

template class KeyBatch<RotationSegment>;
template class KeyBatch<VectorSegment>;

}  // namespace vela::runtime
