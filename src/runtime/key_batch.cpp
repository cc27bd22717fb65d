#include "runtime/key_batch.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>

#include "codec/chain_math.h"
#include "codec/codecs.h"
#include "quant/checks.h"
#include "runtime/lane_outputs.h"
#include "runtime/lane_writers.h"
#include "runtime/segment_table_rows.h"
#include "vela/error.h"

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
// components in index order; the bits above them are ignored) into lane l, its
// fields' constants track.[0]'s.
template <class Track>
[[gnu::always_inline]] inline void stage_smallest_three(simd::SmallestThreeLanes& lanes, size_t l,
                                                        uint64_t code, const Track& track) {
  lanes.code[l] = code;
  lanes.bits[l] = track.bits[0];
  lanes.half[l] = track.scale[0];
  lanes.inverse_half[l] = track.inverse_scale[0];
}

// A snorm field's constants (component c of `track`): its half range and inverse.
template <class Track>
void prepare_snorm(Track& track, int c, int bits) {
  track.bits[c] = uint64_t(bits);
  track.scale[c] = quant::detail::snorm_half_range(bits);
  track.inverse_scale[c] = kInverseHalfRange[size_t(bits)];
}

// A unorm field's constants in [min, min + extent] (a 0-bit field: code 0, scale 1,
// and its range's extent is given as 0 so that it decodes to the range's min, as
// codec::decode_field does).
template <class Track>
void prepare_unorm(Track& track, int c, int bits, float min, float extent) {
  track.bits[c] = uint64_t(bits);
  track.scale[c] = bits == 0 ? 1.0 : quant::detail::max_code(bits);
  track.inverse_scale[c] = bits == 0 ? 1.0 : kInverseUnormScale[size_t(bits)];
  track.min[c] = double(min);
  track.extent[c] = bits == 0 ? 0.0 : double(extent);
}

uint64_t key_offset(const codec::TrackView& view, uint32_t key) {
  return view.header.bit_offset + uint64_t(key) * view.header.key_bits;
}

// As codec::decode_keyframe_key reads the segment's two keys.
template <class Track>
[[gnu::always_inline]] inline void stage(simd::KeyframeKeys& lanes, size_t l, const Track& track,
                                         uint32_t key) {
  const codec::TrackView& view = *track.view;
  const int code_bits = int(2 + 3 * track.bits[0]);
  const quant::BitReader in = view.reader();
  const uint64_t offset = key_offset(view, key);
  stage_smallest_three(lanes.pose[0], l, in.read_unmasked(offset, code_bits), track);
  stage_smallest_three(lanes.pose[1], l, in.read_unmasked(offset + view.header.key_bits, code_bits), track);
}

// As codec::decode_velocity_key reads the key: pose, axis u and v, angle.
template <class Track>
[[gnu::always_inline]] inline void stage(simd::VelocityKeys& lanes, size_t l, const Track& track,
                                         uint32_t key) {
  const codec::TrackView& view = *track.view;
  const quant::BitReader in = view.reader();
  const uint64_t offset = key_offset(view, key), pose_bits = 2 + 3 * track.bits[0];
  stage_smallest_three(lanes.pose, l, in.read_unmasked(offset, int(pose_bits)), track);
  lanes.axis_angle[l] = in.read_unmasked(offset + pose_bits, int(2 * track.bits[1] + track.bits[2]));
  lanes.axis_bits[l] = track.bits[1];
  lanes.angle_bits[l] = track.bits[2];
  lanes.axis_half[l] = track.scale[1];
  lanes.axis_inverse_half[l] = track.inverse_scale[1];
  lanes.angle_scale[l] = track.scale[2];
  lanes.angle_inverse_scale[l] = track.inverse_scale[2];
  lanes.angle_extent[l] = track.extent[2];
  lanes.frames[l] = codec::segment_frames(view.frames[key], view.frames[key + 1]);
}

// As codec::expmap_key (read_log) and codec::decode_vector (read_value) read the
// segment's two keys: three range fields each.
template <class Track>
[[gnu::always_inline]] inline void stage(simd::VectorKeys& lanes, size_t l, const Track& track,
                                         uint32_t key) {
  const codec::TrackView& view = *track.view;
  const quant::BitReader in = view.reader();
  const int total = int(track.bits[0] + track.bits[1] + track.bits[2]);
  for (uint32_t which = 0; which < 2; ++which)
    lanes.code[which][l] = in.read_unmasked(key_offset(view, key + which), total);
  for (int c = 0; c < 3; ++c) {
    lanes.bits[c][l] = track.bits[c];
    lanes.scale[c][l] = track.scale[c];
    lanes.inverse_scale[c][l] = track.inverse_scale[c];
    lanes.min[c][l] = track.min[c];
    lanes.extent[c][l] = track.extent[c];
  }
  const uint32_t span = view.frames[key + 1] - view.frames[key];  // (a uint32 difference, as they take it)
  lanes.inverse_frames[l] = span < kInverseFrames.size() ? kInverseFrames[span] : 1.0 / double(span);
}

// The keyframe codec's lane rate, from its segment's frames (the other codecs' kernels
// compute theirs: nothing to write). Overloads, not `if constexpr` in the generic lambdas
// that call them: clang checks a discarded branch's expressions that do not depend on the
// lambda's own parameters.
void write_keyframe_rate(const simd::KeyframeKeys&, RotationStore& out, size_t lane, uint32_t frame0,
                         uint32_t frame1) {
  out.rate[lane] = keyframe_rate(frame0, frame1);
}
template <class Lanes, class Store>
void write_keyframe_rate(const Lanes&, Store&, size_t, uint32_t, uint32_t) {}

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

// One set of lanes per thread and kind, hot in cache whichever Context runs (lanes past
// a batch's count hold what an earlier batch left, or zeros: computed and ignored).
template <class Lanes>
Lanes& thread_lanes() {
  static thread_local Lanes lanes{};
  return lanes;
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
std::vector<uint8_t> KeyBatch<Segment>::written_streams(Codec codec) {
  if constexpr (std::is_same_v<Segment, VectorSegment>) {
    return streams_written<VectorStore>(thread_lanes<simd::VectorKeys>());  // (every codec's)
  } else {
    switch (codec) {
      case Codec::velocity_chained:
        return {};
      case Codec::keyframe:
        return streams_written<RotationStore>(thread_lanes<simd::KeyframeKeys>());
      case Codec::velocity:
        return streams_written<RotationStore>(thread_lanes<simd::VelocityKeys>());
      default:  // expmap
        return streams_written<RotationStore>(thread_lanes<simd::VectorKeys>());
    }
  }
}

template <class Segment>
uint32_t KeyBatch<Segment>::prepare(const codec::TrackView& view) {
  // (Its widths index the tables of inverses, and it reads the params takes() checked.)
  if (!takes(view)) throw Error("internal: a key batch was given a track it does not take");
  Track track{};
  track.view = &view;
  const uint8_t* bits = view.header.bits;
  if (std::is_same_v<Segment, RotationSegment> && view.codec != Codec::expmap) {  // smallest three
    prepare_snorm(track, 0, bits[0]);                                             // the pose
    if (view.codec == Codec::velocity) {
      prepare_snorm(track, 1, bits[1]);
      prepare_unorm(track, 2, bits[2], 0.0f, view.params[0]);
    }
  } else {
    for (int c = 0; c < 3; ++c) prepare_unorm(track, c, bits[c], view.params[c], view.params[3 + c]);
  }
  tracks_.push_back(track);
  return uint32_t(tracks_.size() - 1);
}

// (Its loop stages a key a lane, the most frequent work of a refill: stage() is inlined
// into it.)
template <class Segment>
template <class Lanes, class At, class Written>
void KeyBatch<Segment>::decode_batches(void (*decode)(Lanes&), size_t count, At at, Written written) {
  Lanes& lanes = thread_lanes<Lanes>();
  for (size_t begin = 0; begin < count; begin += simd::kKeyLanes) {
    lanes.count = std::min(simd::kKeyLanes, count - begin);
    for (size_t l = 0; l < lanes.count; ++l) {
      const auto [track, key] = at(begin + l);
      stage(lanes, l, tracks_[track], key);
    }
    decode(lanes);
    written(lanes, begin);
  }
}

template <class Segment>
template <class Run>
void KeyBatch<Segment>::with_decoder(const simd::KernelTable& kernels, uint32_t track, Run run) {
  if constexpr (std::is_same_v<Segment, VectorSegment>) {
    run(kernels.decode_vector_keys);
  } else {
    switch (tracks_[track].view->codec) {  // (a clip's tracks are all of its codec)
      case Codec::keyframe:
        return run(kernels.decode_keyframe_keys);
      case Codec::velocity:
        return run(kernels.decode_velocity_keys);
      case Codec::expmap:
        return run(kernels.decode_expmap_keys);
      case Codec::velocity_chained:  // (takes() takes no track of it)
        throw Error("internal: a key batch was given a velocity_chained track");
    }
  }
}

template <class Segment>
void KeyBatch<Segment>::flush(const simd::KernelTable& kernels, Store& out) {
  if (pending_.empty()) return;
  try {
    with_decoder(kernels, pending_.front().track, [&](auto decode) {
      const auto at = [&](size_t i) { return std::pair{pending_[i].track, pending_[i].key}; };
      decode_batches(decode, pending_.size(), at, [&](const auto& lanes, size_t begin) {
        for (size_t l = 0; l < lanes.count; ++l) {
          const Pending& p = pending_[begin + l];
          const codec::TrackView& view = *tracks_[p.track].view;
          write(lanes, l, p.joint, out);
          const uint32_t frame0 = view.frames[p.key], frame1 = view.frames[p.key + 1];
          // (A validated clip's key frames increase up to its last frame,
          // runtime::validated_track_views: frame1 is never kForever here.)
          write_keyframe_rate(lanes, out, p.joint, frame0, frame1);
          out.frame0[p.joint] = stream_frame(frame0);
          out.frame1[p.joint] = stream_frame(frame1);
          p.segment->key = p.key;
          p.segment->frame0 = frame0;
          p.segment->frame1 = frame1;
        }
      });
    });
  } catch (...) {
    abandon();
    throw;
  }
  pending_.clear();
}

template <class Segment>
void KeyBatch<Segment>::decode_run(const simd::KernelTable& kernels, const uint32_t* tracks,
                                   const uint32_t* keys, size_t count, Store& out) {
  if (count == 0) return;
  with_decoder(kernels, tracks[0], [&](auto decode) {
    const auto at = [&](size_t i) { return std::pair{tracks[i], keys[i]}; };
    decode_batches(decode, count, at, [&](const auto& lanes, size_t begin) {
      write_run(lanes, begin, out);
      for (size_t l = 0; l < lanes.count; ++l) {
        const std::span<const uint32_t> frames = tracks_[tracks[begin + l]].view->frames;
        const uint32_t key = keys[begin + l], frame0 = frames[key];
        write_keyframe_rate(lanes, out, begin + l, frame0, frames[key + 1]);
        out.frame0[begin + l] = stream_frame(frame0);
      }
    });
  });
}

template class KeyBatch<RotationSegment>;
template class KeyBatch<VectorSegment>;

}  // namespace vela::runtime
