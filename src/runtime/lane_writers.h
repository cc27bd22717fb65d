// Internal: how a key segment becomes the values of one lane of a Context's streams
// (the constants the kernels read). The refresh of a stale lane writes them; a
// SegmentTable keeps them for every segment, written by these same functions, so
// that a lane copied from a table holds bit for bit what a refresh would write.
#pragma once

#include <cstddef>

#include "codec/chain_cursors.h"
#include "codec/track_view.h"
#include "runtime/context_state.h"
#include "vela/compressed_clip.h"
#include "vela/segment.h"

namespace vela::runtime {

// A rotation segment of `codec` into lane j: velocity codecs a = q, b = q ⊗ (axis, 0),
// c = axis, rate = speed/2; expmap c = v0, d = delta; keyframe a = q, b = q1,
// rate = 1/(frame1 − frame0). Always frame0 and frame1.
void write_rotation(RotationStore& r, Codec codec, size_t j, const RotationSegment& seg);

// A velocity_chained key straight from its cursor, as velocity_segment would build it.
void write_chained_rotation(RotationStore& r, size_t j, const codec::TrackView& view,
                            const codec::RotationChainCursor& c);

// A translation or scale segment: value, velocity, frame0, frame1.
void write_vector(VectorStore& v, size_t j, const VectorSegment& seg);

}  // namespace vela::runtime
