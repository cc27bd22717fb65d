// Internal: the state of one compression — a plan per track (kind, key frames,
// field bits), its encoding, and the decoded poses with their errors — and the
// steps that change it (key_insertion.cpp, bit_allocation.cpp, compress.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "codec/codecs.h"
#include "codec/decoder_error.h"
#include "vela/compress.h"
#include "vela/raw_clip.h"

namespace vela::codec {

struct TrackPlan {
  TrackKind kind = TrackKind::bind;
  std::vector<uint32_t> frames;  // animated: key frames
  FieldBits bits;                // animated: field widths
  Quatd constant_rotation;       // constant rotation value
  Vec3d constant_vector;         // constant translation / scale value
  bool exhausted = false;        // keys at every sample and the widest fields: nothing left to refine
  std::vector<uint8_t> block_coarsening;  // velocity_chained: per block of keys (empty: none)
  EncodedTrack encoded;
};

class Compressor {
 public:
  Compressor(const RawClip& source, const CompressSettings& settings);

  const RawClip& source() const { return source_; }
  const CompressSettings& settings() const { return settings_; }
  DecodedPoses& poses() { return poses_; }
  TrackPlan& plan(TrackType type, uint32_t joint) { return plans_[size_t(type)][joint]; }
  const TrackPlan& plan(TrackType type, uint32_t joint) const { return plans_[size_t(type)][joint]; }
  size_t num_joints() const { return source_.num_joints(); }
  uint32_t last_frame() const { return source_.num_samples - 1; }

  // Bind, constant or animated (keys at the first and last sample) per track.
  void classify();
  // Re-encodes a track from its plan and re-decodes its samples (errors refresh lazily).
  void update(TrackType type, uint32_t joint);
  // Inserts keys (and widens fields) until every joint's error is <= target at
  // every sample. Throws vela::Error if a violation cannot be attributed to any
  // track that can still be refined.
  void insert_keys(double target);
  // Narrows fields while the clip stays within target.
  void allocate_bits(double target);
  // velocity_chained: coarsens each block's velocity grid while the clip stays within target.
  void coarsen_blocks(double target);

  // Estimated stored size in bits (payload, params, key frames as gaps).
  uint64_t estimated_bits() const;
  CompressedClip assemble() const;

  // Initial field widths of an animated track.
  FieldBits initial_bits(TrackType type) const;
  FieldBits max_bits(TrackType type) const;
  FieldBits min_bits(TrackType type) const;

 private:
  double lever(uint32_t ancestor, uint32_t joint, uint32_t sample) const;
  void encode(TrackType type, uint32_t joint);  // the plan's encoding (update decodes it)
  void coarsen_each_block(double target);       // a trial per block
  void coarsen_blocks_together(double target);  // a trial per track and level

  const RawClip& source_;
  CompressSettings settings_;
  DecodedPoses poses_;
  std::array<std::vector<TrackPlan>, 3> plans_;
  std::vector<double> max_lever_;  // per joint: largest distance to a descendant's vertices
};

}  // namespace vela::codec
