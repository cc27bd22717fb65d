// Internal: the encoders and key decoders of every codec. Each codec's key layout
// lives in its own file (velocity_codec.cpp, velocity_chained_codec.cpp,
// expmap_codec.cpp, keyframe_codec.cpp, vector_track_codec.cpp); the formula of a
// track's size is vela::track_payload_bits.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/track_view.h"
#include "vela/compressed_clip.h"
#include "vela/segment.h"

namespace vela::codec {

// Field widths of a rotation key, per codec (TrackHeader::bits):
//  velocity:                   [0] smallest-three bits per component of a stored pose,
//                              [1] octahedral bits per axis component, [2] angle bits
//  velocity_chained:           [0] smallest-three bits of an anchor pose, [1] velocity grid
//                              step 2^−bits[1] rad; the encoder sets [2] (anchor offsets)
//  expmap:                     [0..2] bits of each rotation-vector component
//  keyframe:                   [0] smallest-three bits per component
// Translations and scales:     [0..2] bits of each component.
struct FieldBits {
  uint8_t b[3] = {0, 0, 0};
};

struct RotationTrackInput {
  std::span<const Quatd> samples;    // the source, every sample
  std::span<const uint32_t> frames;  // key frames: strictly increasing, 0 … last sample, >= 2
  FieldBits bits;
  uint32_t anchor_keys = 16;    // velocity_chained: a stored pose at least every N keys
  double anchor_frames = 30.0;  // … and every this many frames
  // velocity_chained: per block of kChainedBlockKeys keys, how many times its grid
  // is coarser than 2^−bits[1] (doubling each time, at most kMaxBlockCoarsening);
  // missing blocks use the track's grid.
  std::span<const uint8_t> block_coarsening;
};

// Limits of each field (quantize.h), used by the bit search.
FieldBits min_rotation_bits(Codec codec);
FieldBits max_rotation_bits(Codec codec);
FieldBits min_vector_bits(Codec codec);
FieldBits max_vector_bits(Codec codec);

// Encodes an animated rotation track. For velocity_chained, `chain_poses` (if not
// null) receives the pose the encoder used at every key but the last, for tests.
EncodedTrack encode_rotation_track(Codec codec, const RotationTrackInput& input,
                                   std::vector<Quatd>* chain_poses = nullptr);
EncodedTrack encode_velocity_track(const RotationTrackInput& input);
EncodedTrack encode_velocity_chained_track(const RotationTrackInput& input, std::vector<Quatd>* chain_poses);
EncodedTrack encode_expmap_track(const RotationTrackInput& input);
EncodedTrack encode_keyframe_track(const RotationTrackInput& input);
EncodedTrack encode_constant_rotation(Quatd q);  // 4 float params
EncodedTrack encode_bind_track();

// The segment starting at key `key` of an animated rotation track.
RotationSegment decode_velocity_key(const TrackView& view, uint32_t key);
RotationSegment decode_velocity_chained_key(const TrackView& view, uint32_t key,
                                            const RotationSegment* previous);
// velocity_chained: keys per block of velocities (grid_blocks.h), and the largest
// per-block coarsening of the grid (in doublings).
inline constexpr uint32_t kChainedBlockKeys = 16;
inline constexpr uint8_t kMaxBlockCoarsening = 3;
// The bits of an animated velocity_chained track (its blocks' widths are in
// `payload` from header.bit_offset), or kInvalidTrackBits if they do not fit in it.
uint64_t velocity_chained_track_bits(const TrackHeader& header, std::span<const uint8_t> payload,
                                     bool rotation);
// What is wrong with an animated velocity_chained rotation track's anchors and
// velocities ("" if nothing): the loader's check of what the layout cannot show.
std::string velocity_chained_problem(const TrackView& view);
RotationSegment decode_expmap_key(const TrackView& view, uint32_t key);
// The same without the poses at its ends (q and q1 left at the identity: two
// exponentials, with libm's sine and cosine): the runtime's lanes take v0, delta and
// the frames only.
RotationSegment decode_expmap_key_vectors(const TrackView& view, uint32_t key);
RotationSegment decode_keyframe_key(const TrackView& view, uint32_t key);

// A constant rotation track's value (its params, normalized).
Quatd constant_rotation_value(const TrackView& view);
// Any rotation track (bind: `bind` is the value) at `frame`.
RotationSegment decode_rotation(const TrackView& view, uint32_t frame, Quatd bind,
                                const RotationSegment* previous);

struct VectorTrackInput {
  std::span<const Vec3d> samples;
  std::span<const uint32_t> frames;
  FieldBits bits;
  // velocity_chained (chained_vector_codec.cpp): as RotationTrackInput.
  uint32_t anchor_keys = 16;
  double anchor_frames = 30.0;
  std::span<const uint8_t> block_coarsening;
};
// Codecs other than velocity_chained: keys of range-reduced fixed point; bits[c] per component.
EncodedTrack encode_vector_track(const VectorTrackInput& input);
// velocity_chained: positions chained by displacements on a grid of 2^(8 − bits[1])
// units, stored as grid_blocks.h describes (an anchor's value: its position).
EncodedTrack encode_chained_vector_track(const VectorTrackInput& input);
// `previous`, if not null, is an earlier segment of the same track: the decoder
// continues from it when no anchor lies between.
VectorSegment decode_chained_vector_key(const TrackView& view, uint32_t key, const VectorSegment* previous);
std::string chained_vector_problem(const TrackView& view);
EncodedTrack encode_constant_vector(Vec3d v);  // 3 float params
// `previous` (or null): an earlier segment of the track, for velocity_chained.
VectorSegment decode_vector(const TrackView& view, uint32_t frame, Vec3d bind,
                            const VectorSegment* previous = nullptr);

// Shared pieces of the velocity codecs.
namespace velocity_detail {
// Axis and angle (shortest path, angle in [0, π]) turning `from` into `to` in from's frame.
void fit(Quatd from, Quatd to, Vec3d& axis, double& angle);
void write_velocity(quant::BitWriter& out, Vec3d axis, double angle, double angle_extent,
                    const FieldBits& bits);
void read_velocity(const quant::BitReader& in, uint64_t offset, double angle_extent, const FieldBits& bits,
                   Vec3d& axis, double& angle);
inline int velocity_bits(const FieldBits& bits) { return 2 * bits.b[1] + bits.b[2]; }
inline int pose_bits(const FieldBits& bits) { return 2 + 3 * bits.b[0]; }
}  // namespace velocity_detail

}  // namespace vela::codec
