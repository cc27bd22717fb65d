// Internal: the animated tracks of the velocity, expmap and keyframe codecs that a
// refresh finds stale, gathered and decoded together in the ISA's double lanes
// (simd::VelocityKeys, KeyframeKeys, VectorKeys in simd/kernels.h, their kernels in
// simd/key_lanes_impl.h); rotations in one batch, translations and scales in another. Each track's search and
// reads of its packed codes stay scalar (every track has its own key frames); taking the codes apart into
// fields (each lane by its own widths) and the arithmetic of its key, chains of divisions and square roots,
// run several tracks at a time. A random seek refreshes every animated track at
// once: their chains then share instructions instead of following each other.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "codec/track_view.h"
#include "runtime/context_state.h"
#include "simd/kernels.h"
#include "vela/segment.h"

namespace vela::runtime {

// A Context's (kept: its queue is sized once, for all the tracks it takes).
// Segment: RotationSegment (into a RotationStore) or VectorSegment (VectorStore).
template <class Segment>
class KeyBatch {
 public:
  using Store = std::conditional_t<std::is_same_v<Segment, RotationSegment>, RotationStore, VectorStore>;

  // Room for `queued` tracks in a flush and `tracks` prepared ones.
  explicit KeyBatch(size_t queued, size_t tracks = 0) {
    pending_.reserve(queued);
    tracks_.reserve(tracks);
  }

  // Whether `view` is a track this batch decodes: animated, not velocity_chained,
  // each field of a width its decoder accepts and the kernels' tests cover (up to 24
  // bits), the fields read at once 64 bits at most (any other track is decoded by the
  // codec's scalar decoder, which reports a width it does not accept).
  static bool takes(const codec::TrackView& view);
  // Readies `view` (which it takes, and which must outlive the batch) for add(): its
  // fields' constants, computed once. Returns its number for add().
  uint32_t prepare(const codec::TrackView& view);
  // Queues `joint`'s prepared `track` for its segment at `key` (which starts one);
  // `segment` is where its cache keeps it.
  void add(uint32_t track, uint32_t key, size_t joint, Segment& segment) {
    pending_.push_back({track, key, joint, &segment});
  }
  // Decodes every queued segment, writes its lane of `out` (constants and frames) and
  // its cache's key and frames (all a later search reads of it). If a key cannot be
  // read (vela::Error), the rest are abandoned (their lanes stay stale) and it throws.
  void flush(const simd::KernelTable& kernels, Store& out);
  // The streams flush() and decode_run() write for a track of `codec` but the frames,
  // as indices into runtime::lane_streams() (runtime/segment_table_rows.h) of a Store;
  // none for velocity_chained rotations. (A translation or scale track's lanes take its
  // value and velocity whatever its codec, as write_vector writes them.)
  static std::vector<uint8_t> written_streams(Codec codec);
  // Decodes, as flush() would, the segments at keys[i] of prepared tracks[i] (i <
  // count) into lanes [0, count) of `out` one after the other (the queue of
  // runtime/ahead_steps.h; `out` has room for count rounded up to simd::kKeyLanes),
  // with their frame0 but not their frame1, and without queueing them. Throws
  // vela::Error if a key cannot be read.
  void decode_run(const simd::KernelTable& kernels, const uint32_t* tracks, const uint32_t* keys,
                  size_t count, Store& out);
  // Forgets what is queued (after an error elsewhere: those lanes stay stale).
  void abandon() { pending_.clear(); }

  // A prepared track: its view and what its lanes take of its header and params, by
  // codec. Keyframe: [0] the pose's width, half range and its inverse. Velocity: [0]
  // the same; [1] the axis's; [2] the angle's width, unorm scale (2^bits − 1, 1 for 0
  // bits), its inverse and extent (0 for 0 bits). Range fields (expmap, and every
  // vector track): each component's width, unorm scale and inverse, min and extent.
  struct Track {
    const codec::TrackView* view;
    uint64_t bits[3];
    double scale[3], inverse_scale[3], min[3], extent[3];
  };
  struct Pending {
    uint32_t track;  // in tracks_
    uint32_t key;
    size_t joint;
    Segment* segment;
  };

 private:
  // Decodes `count` segments (at(i): entry i's prepared track and key) batch after
  // batch of simd::kKeyLanes lanes, handing each to written(lanes, its first entry).
  template <class Lanes, class At, class Written>
  void decode_batches(void (*decode)(Lanes&), size_t count, At at, Written written);
  // run(the kernel that decodes the codec of prepared `track`).
  template <class Run>
  void with_decoder(const simd::KernelTable& kernels, uint32_t track, Run run);

  std::vector<Track> tracks_;  // prepared
  std::vector<Pending> pending_;
};

using RotationKeyBatch = KeyBatch<RotationSegment>;
using VectorKeyBatch = KeyBatch<VectorSegment>;

extern template class KeyBatch<RotationSegment>;
extern template class KeyBatch<VectorSegment>;

}  // namespace vela::runtime
