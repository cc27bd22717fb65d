// vela/decode.h — reading keys back: segment values for the runtime (scalar code,
// shared by every ISA, so all of them see bit-identical segment constants).
#pragma once

#include <cstdint>

#include "vela/compressed_clip.h"
#include "vela/segment.h"

namespace vela {

// The key segment of `joint`'s rotation track containing `frame` (clamped to the
// track). For velocity_chained, `previous` (an earlier segment of the same track, if
// the caller has one: best the one just before) lets the decoder continue the chain
// from it instead of replaying it from the nearest anchor.
RotationSegment decode_rotation_segment(const CompressedClip& clip, uint32_t joint, uint32_t frame,
                                        const RotationSegment* previous = nullptr);
VectorSegment decode_translation_segment(const CompressedClip& clip, uint32_t joint, uint32_t frame);
VectorSegment decode_scale_segment(const CompressedClip& clip, uint32_t joint, uint32_t frame);

}  // namespace vela
