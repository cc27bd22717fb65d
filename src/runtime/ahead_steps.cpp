#include "runtime/ahead_steps.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "runtime/constant_width.h"
#include "runtime/segment_table_rows.h"
#include "vela/error.h"

namespace vela::runtime {
namespace {

// About this many segments a refill (8 full batches of simd::kKeyLanes), in whole frames.
constexpr double kSegmentsPerRefill = 8.0 * double(simd::kKeyLanes);
// A forward step that refreshes more segments than this (on average) fills its batches
// already: decoding ahead would only add a copy a segment (131_01 and 131_02, 120 Hz
// played at 60 Hz, ~28 segments a step: 1–11 % slower with it; the 24 Hz clips, 15–18:
// 3–15 % faster).
constexpr double kMostSegmentsAStep = 1.5 * double(simd::kKeyLanes);
constexpr uint32_t kMaxHorizonFrames = 32;

// The most segments of a track of key frames `frames` that begin in any `window` frames
// (its most in one refill).
size_t most_begun_within(std::span<const uint32_t> frames, uint32_t window) {
  const size_t starts = frames.size() - 1;  // (its last key begins none)
  size_t most = 0;
  for (size_t first = 0, past = 0; first < starts; ++first) {
    while (past < starts && frames[past] < frames[first] + window) ++past;
    most = std::max(most, past - first);
  }
  return most;
}

}  // namespace

template <class Segment>
AheadSteps<Segment>::AheadSteps(const std::vector<codec::TrackView>& views, const std::vector<Cache>& caches,
                                const Store& lanes, Codec codec, uint32_t num_samples,
                                ChainCrossingBatch* chains)
    : lanes_(lanes) {
  constexpr bool kRotations = std::is_same_v<Segment, RotationSegment>;
  chained_ = codec == Codec::velocity_chained && (chains || !kRotations);
  if (kRotations && chained_) chains_ = chains;
  const std::vector<uint8_t> streams =
      chains_ ? ChainCrossingBatch::written_streams() : KeyBatch<Segment>::written_streams(codec);
  const size_t n = streams.size();
  usable_ = (chains_ ? n == 12 : n == 6 || n == 9 || n == 12) && num_samples >= 2;  // (what step() unrolls)
  if (usable_) std::copy(streams.begin(), streams.end(), stream_index_);
  streams_ = streams.size();
  size_t segments = 0;
  track_of_joint_.resize(views.size());
  for (size_t j = 0; j < views.size(); ++j) {
    if (views[j].header.kind != TrackKind::animated) continue;  // (never stale: its lane is written once)
    const bool decoded =
        chained_ ? chained_animated(views[j]) && caches[j].chain : caches[j].batch_track != kNotBatched;
    if (!decoded || views[j].frames.size() < 2) usable_ = false;
    if (chained_) slots_.push_back(caches[j].chain);
    track_of_joint_[j] = uint32_t(tracks_.size());
    tracks_.push_back({&views[j], uint32_t(j), caches[j].batch_track});
    segments += views[j].frames.size() - 1;
  }
  if (tracks_.empty()) usable_ = false;
  if (!usable_) return;
  last_start_ = num_samples - 2;
  end_frame_ = num_samples - 1;
  segments_per_frame_ = double(segments) / double(end_frame_);
  horizon_frames_ =
      uint32_t(std::clamp(kSegmentsPerRefill / segments_per_frame_, 1.0, double(kMaxHorizonFrames)));
}

// (Once, at the first step decoded ahead: a context that only seeks keeps no queue.)
template <class Segment>
void AheadSteps<Segment>::allocate() {
  size_t capacity = 0;
  std::vector<uint32_t> run_base(chains_ ? tracks_.size() : 0), run_count(run_base.size());
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const size_t most = most_begun_within(tracks_[i].view->frames, horizon_frames_);
    if (chains_) run_base[i] = uint32_t(capacity);  // (its room: the most it begins in one refill)
    capacity += most;
  }
  std::vector<uint32_t> run_entries(chains_ ? capacity : 0), order(chains_ ? capacity : 0);
  capacity = (capacity + simd::kKeyLanes - 1) / simd::kKeyLanes * simd::kKeyLanes;  // (decode_run's room)
  // The streams decode_run writes (the others stay null): those a step copies (a chain
  // run's last round writes a whole vector past its count), and frame0.
  const size_t room = capacity + (chains_ ? simd::ChainCrossings::kLanes : 0);
  const size_t stream_bytes = room * sizeof(float), bytes = stream_bytes * (streams_ + 1);
  AlignedBytes pool = allocate_aligned(bytes);
  std::memset(pool.get(), 0, bytes);
  std::vector<uint32_t> joints(capacity), batch_tracks(capacity), keys(capacity);
  std::vector<uint32_t> next_key(tracks_.size()), next_frame(tracks_.size());
  runs_.reserve(chains_ ? tracks_.size() : 0);
  Store queue{};
  const auto pointers = lane_stream_slots(queue);
  for (size_t k = 0; k < streams_; ++k)
    *pointers[stream_index_[k]] = reinterpret_cast<float*>(pool.get() + stream_bytes * k);
  queue.frame0 = reinterpret_cast<int32_t*>(pool.get() + stream_bytes * streams_);
  const auto lanes = lane_streams(lanes_);
  for (size_t k = 0; k < streams_; ++k) {
    to_[k] = lanes[stream_index_[k]];
    from_[k] = *pointers[stream_index_[k]];
  }
  pool_ = std::move(pool);  // (the members only once every allocation has succeeded)
  queue_ = queue;
  joints_ = std::move(joints);
  batch_tracks_ = std::move(batch_tracks);
  keys_ = std::move(keys);
  next_key_ = std::move(next_key);
  next_frame_ = std::move(next_frame);
  run_entries_ = std::move(run_entries);
  run_base_ = std::move(run_base);
  run_count_ = std::move(run_count);
  order_ = std::move(order);
  pool_bytes_ = bytes;
  capacity_ = capacity;
}

// A chained track's cursor is at its lane's key after any refresh of that lane (its
// cache's segment is not kept); not if the cursor was left ahead when the queue was left
// (disarm()) and the lane was not refreshed since. (None is behind its lane.)
template <class Segment>
bool AheadSteps<Segment>::cursors_at_lanes() const {
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const auto& cursor = *slots_[i];
    const Track& t = tracks_[i];
    if (!cursor || int64_t(t.view->frames[cursor->key]) != int64_t(lanes_.frame0[t.joint])) return false;
  }
  return true;
}

// The lanes are fresh for [fresh.from, fresh.until): each track's next segment begins
// at its lane's frame1, at or after fresh.until, so every segment begun before then is
// in the lanes (those of a chained track's cursor: cursors_at_lanes()).
template <class Segment>
void AheadSteps<Segment>::arm(const FreshFrames& fresh, const std::vector<Cache>& caches) {
  for (size_t i = 0; i < tracks_.size(); ++i) {
    next_key_[i] = (chains_ ? (*slots_[i])->key : caches[tracks_[i].joint].segment.key) + 1;
    next_frame_[i] = segment_start(tracks_[i], next_key_[i]);
  }
  horizon_ = uint32_t(fresh.until) - 1;
  next_ = count_ = 0;
  refill_frames_ = 1;  // (a seek followed by a few forward frames decodes little it does not play)
  armed_ = true;
}

// Queues, frame after frame, every segment begun in the next refill_frames_ frames from
// the first that begins one, and decodes them. (Each frame checks every track's next
// segment, a load and a compare: at most kMaxHorizonFrames such checks a track a refill.
// Written without the branch, each check storing its entry whether taken or not, the
// scan measured slower: more instructions for as many mispredictions.)
template <class Segment>
void AheadSteps<Segment>::refill(KeyBatch<Segment>& batch, const simd::KernelTable& kernels) {
  const uint32_t* const next_frame = next_frame_.data();
  next_ = count_ = 0;
  const uint32_t base =
      *std::min_element(next_frame, next_frame + tracks_.size());  // (no frame before it begins one)
  if (base == kNoStart) return void(horizon_ = last_start_);       // (every track in its last segment)
  const uint32_t end = base + refill_frames_;                      // frames [base, end)
  const uint32_t p = chains_    ? queue_frames<true, true>(base, end)
                     : chained_ ? queue_frames<true, false>(base, end)
                                : queue_frames<false, false>(base, end);
  count_ = p;
  horizon_ = end - 1;
  refill_frames_ = std::min(2 * refill_frames_, horizon_frames_);
  if (chains_) return decode_chained(kernels);  // (these throw if a key cannot be read)
  if (chained_) return decode_chained_vectors();
  batch.decode_run(kernels, batch_tracks_.data(), keys_.data(), p, queue_);
}

// refill()'s scan of frames [base, end): each segment begun there, frame after frame, its
// joint and key (and its batch track for a KeyBatch; for a chained track its frame0, and
// for a chain run its entry in its track's room of run_entries_, from run_base_[i]).
// Returns how many.
template <class Segment>
template <bool kChained, bool kRuns>
uint32_t AheadSteps<Segment>::queue_frames(uint32_t base, uint32_t end) {
  // (Locals: the stores below could otherwise alias, and reload, every one of them.)
  uint32_t* const next_key = next_key_.data();
  uint32_t* const next_frame = next_frame_.data();
  uint32_t *const joints = joints_.data(), *const batch_tracks = batch_tracks_.data(),
                  *const keys = keys_.data();
  int32_t* const frame0 = queue_.frame0;
  uint32_t *const run_entries = run_entries_.data(), *const run_base = run_base_.data(),
                  *const run_count = run_count_.data();
  if (kRuns) std::fill(run_count_.begin(), run_count_.end(), 0u);
  const Track* const tracks = tracks_.data();
  const uint32_t count = uint32_t(tracks_.size());
  uint32_t p = 0;
  for (uint32_t f = base; f < end; ++f) {
    for (uint32_t i = 0; i < count; ++i) {
      if (next_frame[i] != f) continue;
      joints[p] = tracks[i].joint;
      keys[p] = next_key[i];
      if constexpr (kChained) {
        frame0[p] = int32_t(f);
        if constexpr (kRuns) run_entries[run_base[i] + run_count[i]++] = p;
      } else {
        batch_tracks[p] = tracks[i].batch_track;  // (KeyBatch::decode_run writes frame0)
      }
      next_frame[i] = segment_start(tracks[i], ++next_key[i]);
      ++p;
    }
  }
  return p;
}

// The queue's segments, each track's cursor stepped through its own (a track's keys
// follow each other in the queue), all of them in the lanes together; their values land
// in round order (order_).
template <class Segment>
void AheadSteps<Segment>::decode_chained(const simd::KernelTable& kernels) {
  if constexpr (std::is_same_v<Segment, RotationSegment>) {
    runs_.clear();
    for (size_t i = 0; i < tracks_.size(); ++i)
      if (run_count_[i] > 0)
        runs_.push_back({tracks_[i].view, slots_[i], run_entries_.data() + run_base_[i], run_count_[i]});
    chains_->decode_run(kernels, runs_, queue_, order_.data());
  }
}

// The queue's segments of a chained translation or scale track, one after the other from
// its cursor (a track's keys follow each other in the queue), as fetch_vector decodes
// them, written as write_vector writes them.
template <class Segment>
void AheadSteps<Segment>::decode_chained_vectors() {
  if constexpr (std::is_same_v<Segment, VectorSegment>) {
    for (uint32_t p = 0; p < count_; ++p) {
      const uint32_t i = track_of_joint_[joints_[p]];
      const VectorSegment s = codec::chained_vector_segment(*tracks_[i].view, keys_[p], *slots_[i]);
      for (int c = 0; c < 3; ++c) {
        queue_.value[c][p] = float(s.value[c]);
        queue_.velocity[c][p] = float(s.velocity[c]);
      }
    }
  }
}

// Copies the queued segments begun up to `frame` into their lanes and frame0, one
// after the other (entry p's values at order_[p] if kOrdered, else at p); `from` becomes
// the frame the last of them begins at.
template <class Segment>
template <size_t kStreams, bool kOrdered>
void AheadSteps<Segment>::apply_through(int32_t frame, int32_t& from) {
  const int32_t* const frame0 = queue_.frame0;
  uint32_t last = next_;
  while (last < count_ && frame0[last] <= frame) ++last;
  if (last == next_) return;
  const uint32_t *const joints = joints_.data(), *const order = order_.data();
  for (uint32_t p = next_; p < last; ++p) {
    const uint32_t j = joints[p], at = kOrdered ? order[p] : p;
    for (size_t k = 0; k < kStreams; ++k) to_[k][j] = from_[k][at];
    lanes_.frame0[j] = frame0[p];
  }
  from = frame0[last - 1];
  next_ = last;
}

// Each track's last segment copied is the one before its first still queued (the
// queue holds a track's segments in key order), else its last queued, or (none queued)
// the one its lane held when the queue was armed.
template <class Segment>
void AheadSteps<Segment>::write_back(std::vector<Cache>& caches) {
  std::vector<uint32_t>& stepped = next_key_;  // (no longer needed: reused)
  for (uint32_t& key : stepped) key -= 1;
  for (uint32_t p = count_; p-- > next_;) stepped[track_of_joint_[joints_[p]]] = keys_[p] - 1;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    const uint32_t key = stepped[i], frame0 = t.view->frames[key], frame1 = t.view->frames[key + 1];
    lanes_.frame1[t.joint] = stream_frame(frame1);
    if (chains_) continue;  // (a chained rotation's cursor, not its cache, is searched from)
    Segment& cached = caches[t.joint].segment;  // (all a later search reads of it, as KeyBatch::flush writes)
    cached.key = key;
    cached.frame0 = frame0;
    cached.frame1 = frame1;
  }
}

template <class Segment>
bool AheadSteps<Segment>::step(FreshFrames& fresh, std::vector<Cache>& caches, KeyBatch<Segment>& batch,
                               const simd::KernelTable& kernels, int32_t frame, bool hot) {
  // (Stepping goes on in a hot context, or a chained one, whose cursors would be left
  // ahead; it starts at a hot context's second forward step in a row.)
  const bool goes_on = armed_ && (hot || chained_), starts = !armed_ && hot && forward_before_;
  if (!usable_ || !(fresh.from < fresh.until) || !(goes_on || starts)) return false;
  // (The frames since the channel's latest segment start, fresh.from: at 60 Hz, 1 of a
  // 24 Hz clip, 2 of a 120 Hz one; more after a pause, which only costs a refresh, but
  // for velocity_chained one that leaves the queue is costlier: its cursors stand ahead.)
  const bool large = segments_per_frame_ * double(frame - fresh.from) > kMostSegmentsAStep;
  if (large && !(armed_ && chained_)) return false;
  if (starts && chains_ && !cursors_at_lanes()) return false;
  if (capacity_ == 0) allocate();
  if (starts) arm(fresh, caches);
  int32_t from = fresh.from;
  try {
    const auto step_through = [&](auto streams, auto ordered) {
      for (;;) {
        apply_through<streams, ordered>(frame, from);
        if (next_ < count_ || horizon_ >= last_start_) return;
        refill(batch, kernels);
      }
    };
    const auto in_order = [&](auto streams) { step_through(streams, std::false_type{}); };
    if constexpr (std::is_same_v<Segment, VectorSegment>)  // (value and velocity: 6 streams)
      in_order(std::integral_constant<size_t, 6>{});
    else if (chains_)  // (the velocity codec's 12 streams, in round order)
      step_through(std::integral_constant<size_t, 12>{}, std::true_type{});
    else  // (KeyBatch::written_streams: velocity 12, keyframe 9, expmap 6)
      with_constant_width<12, 9, 6>(streams_, in_order);
  } catch (const Error&) {  // (a key the refill could not read: its segments stay uncopied)
    disarm(caches, false);
    return false;  // (the caller's refresh reports the key if and when playback reaches it)
  }
  fresh = FreshFrames{from, next_ < count_ ? queue_.frame0[next_] : int32_t(end_frame_)};
  ++steps_;
  return true;
}

template class AheadSteps<RotationSegment>;
template class AheadSteps<VectorSegment>;

}  // namespace vela::runtime
