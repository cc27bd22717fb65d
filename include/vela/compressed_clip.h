// vela/compressed_clip.h — a compressed clip in memory: exactly what a .vela file holds.
//
// Every joint has three tracks (rotation, translation, scale). A track is either
// the bind value (nothing stored), a constant (one value), or animated: keys at
// source-sample indices ("frames"), always including the first and the last
// sample, with a fixed number of bits per key inside the track so that key k is
// found without decoding keys 0..k-1. What a key holds depends on the codec;
// the codec's own source file (src/codec/<codec>_codec.cpp) is the one place
// that writes and reads it.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vela/skeleton.h"

namespace vela {

enum class Codec : uint8_t {
  velocity = 0,          // key: pose + angular velocity (axis, speed)
  velocity_chained = 1,  // key: axis + speed; pose chained from the previous key
  expmap = 2,            // key: rotation vector; lerp of exp-maps between keys
  keyframe = 3,          // key: quaternion (smallest three); nlerp between keys
};

// How the runtime evaluates rotations between keys.
enum class Variant : uint8_t {
  straightforward = 0,  // velocity codecs: q_key ⊗ quat(axis, speed·dt)
  slerp180_sincos = 1,  // velocity codecs: cos(h)·q + sin(h)·e, xsimd::sincos
  slerp180_poly5 = 2,   // … degree-5 minimax sine
  slerp180_poly7 = 3,   // … degree-7 minimax sine
  onlerp = 4,           // velocity codecs: optimized nlerp of q and e
  expmap_poly = 5,      // expmap codec: sinc polynomials in |v|²
  expmap_sincos = 6,    // expmap codec: xsimd::sincos of |v|/2
  nlerp = 7,            // keyframe codec
};

enum class TrackKind : uint8_t { bind = 0, constant = 1, animated = 2 };

struct TrackHeader {
  TrackKind kind = TrackKind::bind;
  uint8_t bits[4] = {0, 0, 0, 0};  // codec-specific field widths of one key
  uint16_t key_bits = 0;           // bits of one key (its stride in the payload; 0 for velocity_chained)
  uint32_t num_keys = 0;           // constant: 1; animated: >= 2
  uint32_t first_key = 0;          // index of key 0 in CompressedClip::key_frames
  uint32_t first_param = 0;        // index into CompressedClip::params
  uint32_t num_params = 0;         // range reduction, constant value, …
  uint64_t bit_offset = 0;         // key 0 in CompressedClip::payload, in bits
  uint32_t first_anchor = 0;       // velocity_chained: index into anchor_keys
  uint32_t num_anchors = 0;        // keys whose full pose is stored
};

struct CompressedClip {
  std::string name;
  Skeleton skeleton;  // names and parents are not counted as compressed size
  double sample_rate = 30.0;
  uint32_t num_samples = 0;

  Codec codec = Codec::velocity;
  Variant variant = Variant::slerp180_poly7;  // the decoder the error was measured through
  double error_tolerance = 0.01;              // the guarantee, clip units
  double shell_distance = 3.0;                // 0: per-joint vertex distances

  std::vector<TrackHeader> rotations;     // one per joint
  std::vector<TrackHeader> translations;  // one per joint
  std::vector<TrackHeader> scales;        // one per joint
  // Frame index of every key of every animated track (constant and bind tracks
  // have none: their num_keys = 1 / 0 refers to the stored value, not to frames).
  std::vector<uint32_t> key_frames;
  std::vector<uint32_t> anchor_keys;  // velocity_chained: key indices with a stored pose
  std::vector<float> params;          // per-track floats
  std::vector<uint8_t> payload;       // bit-packed keys (LSB first)

  size_t num_joints() const { return skeleton.num_joints(); }
  double duration() const { return num_samples > 1 ? double(num_samples - 1) / sample_rate : 0.0; }
  uint64_t total_keys() const { return key_frames.size(); }
  // The source clip's size by ACL's convention (RawClip::raw_bytes): joints × samples × 40.
  uint64_t raw_bytes() const { return uint64_t(num_joints()) * num_samples * 40u; }
};

const char* codec_name(Codec codec);
const char* variant_name(Variant variant);
// Throw vela::Error listing the valid names.
Codec parse_codec(const std::string& name);
Variant parse_variant(const std::string& name);
// Whether `variant` can play data of `codec`, and the default one.
bool variant_supports(Codec codec, Variant variant);
Variant default_variant(Codec codec);

// Bits a track occupies in `payload` from its bit_offset (the one function the
// codecs, the file and the loader share). Layout of animated tracks, per codec:
//  velocity:         (num_keys − 1) records of key_bits: pose, axis, angle (the
//                    last key only ends the last segment, nothing is stored for it)
//  velocity_chained: num_anchors full values (poses, positions) with their block
//                    offsets, then blocks of 16 velocities or displacements whose
//                    widths each block's header gives (src/codec/grid_blocks.h),
//                    translations and scales too; the size is read from
//                    `payload`, so the track must lie in it
//  expmap, keyframe: num_keys records of key_bits
//  translations and scales of the other codecs: num_keys records of key_bits
// Constant and bind tracks store nothing in the payload (constants are params).
// Returns kInvalidTrackBits if a velocity_chained track's blocks do not fit.
inline constexpr uint64_t kInvalidTrackBits = ~uint64_t(0);
uint64_t track_payload_bits(Codec codec, bool rotation, const TrackHeader& header,
                            std::span<const uint8_t> payload);

}  // namespace vela
