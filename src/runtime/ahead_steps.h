// Internal: playing forward, a decoding Context's lanes stepped from segments decoded
// ahead of time, for the codecs whose keys a KeyBatch decodes (keyframe, velocity,
// expmap, and their translations and scales) and for velocity_chained: its rotations'
// chain steps a ChainCrossingBatch takes (runtime/chain_crossings.h), its translations
// and scales walked from their cursors.
//
// Decoded when it comes, each key crossing costs a pass over the channel's lanes to
// find it (find_stale, then frame_window), a key search, and a batch of the few lanes
// that cross in that pose (6 of 16 on a 24 Hz clip at 60 Hz) staged and written back
// one by one, whose results the sampling kernel loads at once and waits for. Here the
// segments every track begins in the next few frames are decoded together, in full
// batches, into a queue in the order playback enters them (a batch's results land
// there as whole vectors; a chain run's land round after round, also as whole vectors,
// each entry's place noted); a frame step then copies its queued segments into their
// lanes and frame0, as a SegmentTable's step rows are copied (runtime/context.cpp),
// and the window of fresh frames comes from the queue. The lanes' values are bit for
// bit those of the refresh they replace (the same kernels decode the same keys). What
// only a search reads, the lanes' frame1 and the caches' segment, is left behind while
// stepping and written when the queue is left (disarm()), so that a jump afterwards
// searches the lanes as usual; a chained track's cursor, which a refill moves on to the
// last key queued, stays there (a later refresh that needs an earlier key starts it
// again, as a seek does). Three limits keep it where it gains (each
// measured: bench/HISTORY.md, "Keys decoded ahead"): it starts only in a context
// refreshed twice in a row on its thread (runtime/context.cpp: in a crowd the queue would
// be out of the cache by its next step), only at its second forward step in a row (a
// seek landing just past the window would decode a refill for nothing), and only for
// steps that begin, on average, at most a batch and a half of segments (larger ones fill
// their batches already); a velocity_chained queue, once stepping, goes on when another
// context was sampled in between and through steps of many segments (leaving it would
// leave its cursors ahead: bench/HISTORY.md, "Chained keys decoded ahead"). A Context
// keeps the queue from the first step it decodes ahead on (room for a refill of about
// 128 segments: bytes(), 5–10 KB for the rotations of 13_07 and 81_18 with the keyframe,
// velocity and expmap codecs, 10–12 KB with velocity_chained, 1.3 KB for their root's
// translation).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <vector>

#include "runtime/chain_crossings.h"
#include "runtime/context_state.h"
#include "runtime/key_batch.h"
#include "runtime/segment_fetch.h"

namespace vela::runtime {

// One channel's (Segment: RotationSegment for rotations, VectorSegment for translations
// or scales).
template <class Segment>
class AheadSteps {
 public:
  using Store = typename KeyBatch<Segment>::Store;
  using Cache = std::conditional_t<std::is_same_v<Segment, RotationSegment>, RotationCache, VectorCache>;

  // A channel of `views` (one per joint: they must outlive this) whose caches are
  // `caches` (their batch numbers and cursor slots are read here) and whose lanes are
  // `lanes` (their memory must outlive this), in a clip of `num_samples` frames and
  // `codec`; `chains` steps the rotations of a velocity_chained clip (null for the
  // other channels: a chained translation or scale is walked from its cursor,
  // decode_chained_vectors).
  AheadSteps(const std::vector<codec::TrackView>& views, const std::vector<Cache>& caches, const Store& lanes,
             Codec codec, uint32_t num_samples, ChainCrossingBatch* chains = nullptr);

  // Playing forward onto or just past the end of the channel's window of fresh frames
  // (`fresh`, as the lanes hold them), to `frame`: copies every queued segment begun up
  // to `frame` into its lane, decoding the next frames' segments when the queue runs
  // out, and sets `fresh` from the queue. Not stepping from the queue yet, it starts only
  // if the context is `hot` (refreshed twice in a row on its thread), at its second
  // forward step in a row (see disarm()), and if every chained track's cursor is at the
  // key its lane holds (not so after the queue was left, until that track's next
  // refresh: its cursor stood ahead). Stepping already, it goes on only if `hot`, or if
  // velocity_chained. False if it does not step: also if the channel has an animated
  // track no KeyBatch or chain decodes, for a step that begins, by the channel's average,
  // more than a batch and a half of segments (unless velocity_chained and stepping
  // already: leaving the queue would leave its cursors ahead, and their next refresh
  // would start them again at an anchor), or if a key cannot be read (vela::Error, which
  // a validated clip's keys never raise; each forward step tries again). The caller then
  // disarm()s, writing back what a search reads, and refreshes the lanes (reporting an
  // unreadable key only when playback reaches it).
  bool step(FreshFrames& fresh, std::vector<Cache>& caches, KeyBatch<Segment>& batch,
            const simd::KernelTable& kernels, int32_t frame, bool hot);
  // Leaves the queue, if stepping from it: writes each stepped lane's frame1 and its
  // cache's segment (not a chained rotation's: its cursor is searched from), then forgets
  // what is queued (the lanes are then refreshed another way, a hot forward step if
  // `forward`). The queue is armed only at the second forward step in a row: a seek that
  // lands a few frames past the window (random access, ~1 call in 56 on 13_07) decodes
  // nothing ahead.
  void disarm(std::vector<Cache>& caches, bool forward) {
    if (armed_) write_back(caches);
    armed_ = false;
    forward_before_ = forward;
  }
  // Forgets the queue without writing anything back (the lanes were invalidated).
  void reset() { armed_ = forward_before_ = false; }
  uint64_t steps() const { return steps_; }  // calls of step() that stepped (for tests)
  bool armed() const { return armed_; }      // stepping from the queue (frame1 left behind)
  // Memory held by the queue: none until the first step decoded ahead (or, chained, its
  // first try).
  size_t bytes() const {
    return pool_bytes_ + (joints_.size() * 3 + run_entries_.size() + order_.size()) * sizeof(uint32_t);
  }

 private:
  struct Track {
    const codec::TrackView* view;
    uint32_t joint;
    uint32_t batch_track;  // its number in the Context's KeyBatch
  };
  static constexpr size_t kMaxStreams = 12;  // copied by a step: velocity rotations' (a b c rate)
  void allocate();
  bool cursors_at_lanes() const;
  void arm(const FreshFrames& fresh, const std::vector<Cache>& caches);
  void refill(KeyBatch<Segment>& batch, const simd::KernelTable& kernels);
  template <bool kChained, bool kRuns>
  uint32_t queue_frames(uint32_t base, uint32_t end);
  void decode_chained(const simd::KernelTable& kernels);  // (refill's, velocity_chained rotations)
  void decode_chained_vectors();                          // (… and translations or scales)
  void write_back(std::vector<Cache>& caches);
  static constexpr uint32_t kNoStart = UINT32_MAX;
  // The frame segment `key` of `t` begins at, or kNoStart if it is not one (its last key).
  static uint32_t segment_start(const Track& t, uint32_t key) {
    return size_t(key) + 1 < t.view->frames.size() ? t.view->frames[key] : kNoStart;
  }
  template <size_t kStreams, bool kOrdered>
  void apply_through(int32_t frame, int32_t& from);

  std::vector<Track> tracks_;  // the channel's animated tracks
  bool usable_ = true;         // every animated track batched, or chained
  // velocity_chained: the tracks' cursor slots; for rotations, what a refill hands chains_
  // (each track's run: its entries in the queue, in its room of run_entries_ from
  // run_base_[i], run_count_[i] of them), and where the values of each entry landed
  // (ChainCrossingBatch::decode_run).
  bool chained_ = false;
  ChainCrossingBatch* chains_ = nullptr;
  std::vector<decltype(Cache::chain)> slots_;
  std::vector<ChainCrossingBatch::Run> runs_;
  std::vector<uint32_t> run_entries_, run_base_, run_count_, order_;
  uint32_t last_start_ = 0;        // the last frame a segment can begin at (num_samples − 2)
  uint32_t end_frame_ = 0;         // where every animated track's last segment ends (num_samples − 1)
  uint32_t horizon_frames_ = 1;    // frames decoded by one refill, at most
  double segments_per_frame_ = 0;  // the channel's animated tracks', on average
  Store lanes_{};
  size_t streams_ = 0;  // copied by a step: KeyBatch's or ChainCrossingBatch's written_streams() …
  uint8_t stream_index_[kMaxStreams] = {};  // … as indices into lane_streams() of a Store
  float* to_[kMaxStreams] = {};             // those streams of lanes_ …
  const float* from_[kMaxStreams] = {};     // … and of queue_ (set with it)

  // The queue: segments [next_, count_) of the last refill, in frame order, entry p's
  // frame0 in lane p of queue_, its values in lane p of the streams a step copies (lane
  // order_[p] for a chain run), its joint, its track's number in the batch (not for a
  // chain run), and its key.
  AlignedBytes pool_;
  size_t pool_bytes_ = 0;
  size_t capacity_ = 0;
  Store queue_{};
  std::vector<uint32_t> joints_, batch_tracks_, keys_;
  std::vector<uint32_t> next_key_;        // per track: the first segment not queued …
  std::vector<uint32_t> next_frame_;      // … and the frame it begins at (kNoStart: none)
  std::vector<uint32_t> track_of_joint_;  // each animated joint's number in tracks_
  uint32_t next_ = 0, count_ = 0;
  uint32_t horizon_ = 0;        // every segment begun at or before it is queued or copied
  uint32_t refill_frames_ = 1;  // the next refill's: 1 after arming, doubled up to horizon_frames_
  bool armed_ = false;
  bool forward_before_ = false;  // the channel's last refresh was a forward step
  uint64_t steps_ = 0;
};

extern template class AheadSteps<RotationSegment>;
extern template class AheadSteps<VectorSegment>;

}  // namespace vela::runtime
