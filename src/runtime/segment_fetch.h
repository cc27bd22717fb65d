// One joint's key segments, ready for the runtime: the codec's scalar decoder for
// constant and animated tracks, the skeleton's bind pose for bind tracks, with the
// fields a constant track leaves unset filled so that every variant's formula
// reproduces the constant (speed 0, delta 0, v0 = log q, q1 = q).
#pragma once

#include <cstdint>

#include "vela/compressed_clip.h"
#include "vela/segment.h"

namespace vela::runtime {

inline constexpr uint32_t kForever = UINT32_MAX;  // frame1 of constant and bind tracks

// `cached` is the joint's previous segment (or null); it is passed on to the
// decoder when `frame` lies in the very next segment (velocity_chained uses it).
RotationSegment fetch_rotation(const CompressedClip& clip, uint32_t joint, uint32_t frame,
                               const RotationSegment* cached);
VectorSegment fetch_translation(const CompressedClip& clip, uint32_t joint, uint32_t frame);
VectorSegment fetch_scale(const CompressedClip& clip, uint32_t joint, uint32_t frame);

// Throws vela::Error if the clip's track tables do not match its skeleton.
void check_clip_shape(const CompressedClip& clip);

}  // namespace vela::runtime
