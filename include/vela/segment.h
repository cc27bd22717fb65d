// vela/segment.h — the values one key segment contributes at run time.
//
// Between two keys of a track, the runtime needs only a handful of numbers: the
// codec's decoder (src/codec/*) produces them once per key crossing, the kernels
// (simd/*) evaluate them every frame. Times inside a segment are measured in
// frames (source samples) from `frame0`: u = t·sample_rate − frame0, in
// [0, frame1 − frame0]. The last segment of an animated track also holds the
// track's last frame (u = frame1 − frame0); frames beyond it clamp to it.
#pragma once

#include <cstdint>

#include "vela/compressed_clip.h"
#include "vela/math.h"

namespace vela {

struct RotationSegment {
  uint32_t key = 0;        // index of the key that starts the segment, within the track
  uint32_t frame0 = 0;     // the segment covers frames [frame0, frame1)
  uint32_t frame1 = 0;     // (for a constant or bind track: frame1 = UINT32_MAX)
  Quatd q;                 // velocity*/keyframe: pose at frame0; constant: the value
  Vec3d axis{1, 0, 0};     // velocity*: unit rotation axis (in the key's local frame)
  double speed = 0;        // velocity*: radians per frame, speed·(frame1−frame0) ≤ π
  Vec3d v0;                // expmap: rotation vector at frame0 (velocity_chained: the
                           // key's grid velocity, which its decoder continues from)
  Vec3d delta;             // expmap: change of the rotation vector per frame
  Quatd q1;                // keyframe: pose at frame1 (aligned with q)
  uint64_t block_bit = 0;  // velocity_chained: 1 + where the block of `key` starts (0: not known)
};

struct VectorSegment {  // translations and scales
  uint32_t key = 0;
  uint32_t frame0 = 0;
  uint32_t frame1 = 0;
  Vec3d value;     // at frame0
  Vec3d velocity;  // change per frame
  // velocity_chained: value at frame1 − value, exactly as the decoder adds it (the
  // next key starts there; velocity is this over frame1 − frame0, rounded).
  Vec3d displacement;
  uint64_t block_bit = 0;  // velocity_chained: 1 + where the block of `key` starts (0: not known)
};

// The exact motion models in double precision: the reference every runtime path
// is measured against.
Quatd evaluate_velocity(const RotationSegment& s, double u);  // q ⊗ quat(axis, speed·u)
Quatd evaluate_expmap(const RotationSegment& s, double u);    // exp(v0 + u·delta)
Quatd evaluate_keyframe(const RotationSegment& s, double u);  // nlerp(q, q1, u/(frame1−frame0))
Vec3d evaluate_vector(const VectorSegment& s, double u);      // value + u·velocity
// The exact rotation model of `codec` (one of the three above).
Quatd evaluate_rotation(Codec codec, const RotationSegment& s, double u);

}  // namespace vela
