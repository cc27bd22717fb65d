// Internal: the keyframe codec's animated rotation tracks that a refresh finds
// stale, gathered and decoded together in the ISA's double lanes
// (simd::KeyframeKeys, simd/keyframe_keys_impl.h). Each track's search and bit reads
// stay scalar (every track has its own key frames and widths); the arithmetic of its
// two smallest-three keys, a chain of divisions and square roots, runs several
// tracks at a time. A random seek refreshes every animated track at once: their
// chains then share instructions instead of following each other.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/track_view.h"
#include "runtime/context_state.h"
#include "simd/kernels.h"
#include "vela/segment.h"

namespace vela::runtime {

// A Context's (kept: its queue is sized once, for all its animated keyframe tracks).
class KeyframeKeyBatch {
 public:
  explicit KeyframeKeyBatch(size_t tracks) { pending_.reserve(tracks); }

  // Reads `joint`'s animated keyframe track's segment at `key` (which starts one) and
  // queues it for flush(); `segment` is where its cache keeps it. Throws vela::Error
  // (nothing queued) if the track's width is not a smallest-three width or its keys
  // lie outside the payload.
  void add(const codec::TrackView& view, uint32_t key, size_t joint, RotationSegment& segment);
  // Decodes every queued segment, writes its lane of `out` (constants and frames) and
  // its cache's key and frames (all a later search reads of it).
  void flush(const simd::KernelTable& kernels, RotationStore& out);
  // Forgets what is queued (after an error: those lanes stay stale).
  void abandon() { pending_.clear(); }

 private:
  struct Pending {
    uint64_t codes[2];  // the segment's first and last key, as written
    int bits;           // a kept field's
    uint32_t key, frame0, frame1;
    size_t joint;
    RotationSegment* segment;
  };
  // (Staged in one loop before the kernel, not as each track is added: measured 5 %
  // faster on random access.)
  static void stage(simd::KeyframeKeys& lanes, size_t l, const Pending& p);

  std::vector<Pending> pending_;
};

}  // namespace vela::runtime
