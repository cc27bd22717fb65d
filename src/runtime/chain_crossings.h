// Internal: sequential playback's key crossings of velocity_chained rotation tracks,
// gathered during one refresh and stepped together in the ISA's double lanes
// (simd::ChainCrossings, simd/chain_crossings_impl.h). Playing forward, almost every
// crossing is one plain step from the key before: the track's grid reader reads the
// next velocity (scalar: the fields' widths vary by block), and the chain step and
// the segment's constants, the arithmetic, run several tracks at a time. Anything
// else (a seek, an anchor, a cursor that is gone) is decoded alone, as before.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "codec/chain_cursors.h"
#include "runtime/context_state.h"
#include "simd/kernels.h"

namespace vela::runtime {

// One refresh's batch (on the stack: nothing to keep between calls). Every crossing
// added must be flushed before the streams are read, including when a later decode
// throws: see Context::State::prepare.
class ChainCrossingBatch {
 public:
  ChainCrossingBatch() { lanes_.count = 0; }
  // Takes the crossing of `joint`'s chained rotation track to the segment holding
  // `frame` if one plain step reaches it: reads the next key's velocity, writes the
  // lane's frames into `out` and leaves its constants for flush(). Returns false
  // (nothing done) otherwise. Throws vela::Error like the decoder, dropping the
  // cursor.
  bool add(const codec::TrackView& view, std::optional<codec::RotationChainCursor>& cursor, uint32_t frame,
           size_t joint, RotationStore& out);
  bool full() const { return lanes_.count == simd::ChainCrossings::kLanes; }
  // Steps every crossing added, completes its cursor and writes its segment's
  // constants into `out`.
  void flush(const simd::KernelTable& kernels, RotationStore& out);

 private:
  simd::ChainCrossings lanes_;  // (uninitialized but for count)
  codec::RotationChainCursor* cursors_[simd::ChainCrossings::kLanes];
  size_t joints_[simd::ChainCrossings::kLanes];
};

}  // namespace vela::runtime
