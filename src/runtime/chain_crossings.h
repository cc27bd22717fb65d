// Internal: the key crossings of velocity_chained rotation tracks, gathered during
// one refresh and stepped together in the ISA's double lanes (simd::ChainCrossings,
// simd/chain_crossings_impl.h). Each track's grid reader reads its next velocity
// (scalar: the fields' widths vary by block); the chain step and the segment's
// constants, the arithmetic, run several tracks at a time. Playing forward a track
// takes one step per crossing (two on a 120 Hz clip played at 60 Hz); a seek starts
// each track at the anchor before its key and steps all of them together, so their
// chains, each waiting on its previous step, overlap instead of running one after
// the other. A track keeps its lane from its first step to its last (its pose is the
// kernel's output and next input, nothing is copied in between), then the next
// queued track takes the lane; the entered segment's constants are computed only in
// rounds where some track takes its last step (in a seek, a few of them). Decoding
// ahead (decode_run, for runtime/ahead_steps.h), every step's segment is kept: each
// round computes them all and stores them as whole vectors.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "codec/chain_cursors.h"
#include "runtime/context_state.h"
#include "runtime/seek_index_tracks.h"
#include "simd/kernels.h"

namespace vela::runtime {

// A Context's (kept: its queue is sized once, for all its chained rotation tracks).
class ChainCrossingBatch {
 public:
  explicit ChainCrossingBatch(size_t chained_tracks) { pending_.reserve(chained_tracks); }

  // Sets out `joint`'s animated chained rotation track for `key`: its cursor (in
  // `slot`) stays if it can walk there in fewer steps than `seeks` are apart (or in
  // one), else it starts at the nearer of the anchor and the snapshot before `key`.
  // If the cursor is at `key` already, returns false: the caller writes the segment
  // from it. Else queues the steps for flush() and returns true. Throws vela::Error if
  // `key` starts no segment (the cursor stays) or the anchor is corrupt (it is dropped).
  bool add(const codec::TrackView& view, std::optional<codec::RotationChainCursor>& slot, uint32_t key,
           size_t joint, const TrackSnapshots& seeks);
  // Takes every queued step, all tracks in lanes together, and writes each track's
  // segment (constants and frames) into `out`. If a track turns out corrupt, the
  // steps begun are finished, its cursor dropped, the rest abandoned (their cursors
  // stand at a key they hold, their lanes stay stale) and vela::Error thrown.
  void flush(const simd::KernelTable& kernels, RotationStore& out);
  // One track's segments decoded ahead (runtime/ahead_steps.h): its cursor stands at
  // the key its lane holds, and the `count` keys after it are entries entries[0 ..
  // count) of the queue, in order.
  struct Run {
    const codec::TrackView* view;
    std::optional<codec::RotationChainCursor>* slot;
    const uint32_t* entries;
    uint32_t count;
  };
  // Moves each run's cursor on through its keys, the tracks in lanes together as in
  // flush() (a lane keeps its track until its run ends), and writes the values of each
  // segment entered (not its frames) into `out`: a round's lanes together, as whole
  // vectors, so entry e goes to lane order[e] of `out` (set here; `out` has room for
  // every run's segments and simd::ChainCrossings::kLanes more). At an anchor the
  // cursor starts there and its segment is written from it, as a refresh does. Throws
  // vela::Error if a key cannot be read: every run's cursor is dropped then (a refresh
  // starts them again at an anchor).
  void decode_run(const simd::KernelTable& kernels, std::span<const Run> runs, RotationStore& out,
                  uint32_t* order);
  // The streams decode_run() writes, as indices into runtime::lane_streams() of a
  // RotationStore.
  static std::vector<uint8_t> written_streams();
  // Forgets what is queued (after an error elsewhere: every cursor holds its key).
  void abandon() {
    pending_.clear();
    lane_.fill({});
  }
  // The most steps a queued track has still to take (0 if none is queued; for tests).
  uint32_t most_steps_queued() const {
    uint32_t most = 0;
    for (const Pending& p : pending_) most = p.steps > most ? p.steps : most;
    return most;
  }

 private:
  // Starts `slot` at the later of the anchor and the snapshot at or before `key`.
  static void restart(const codec::TrackView& view, std::optional<codec::RotationChainCursor>& slot,
                      uint32_t key, const TrackSnapshots& seeks);
  struct Pending {
    std::optional<codec::RotationChainCursor>* slot;
    const codec::TrackView* view;
    size_t joint;
    uint32_t steps;  // still to take
  };
  static constexpr size_t kLanes = simd::ChainCrossings::kLanes;

  // Lane l takes the queued `track`: its cursor's pose and velocity.
  void load(simd::ChainCrossings& lanes, size_t l, const Pending& track);
  // Lane l's track reads its next key's velocity (throws like read_next_velocity).
  void read_velocity(simd::ChainCrossings& lanes, size_t l);
  // After a step of lanes [0, busy): a lane whose track took its last step writes its
  // segment and its cursor's pose, and takes the next queued track (pending_[next++])
  // if any. Returns how many lanes are still busy, packed at the front.
  size_t finish_round(simd::ChainCrossings& lanes, size_t busy, RotationStore& out, size_t& next);
  // Moves the busy lanes of [0, busy) to the front (a track's pose and velocity go
  // with it); returns how many.
  size_t pack(simd::ChainCrossings& lanes, size_t busy);
  // Lane l's pose into its track's cursor.
  void keep_pose(const simd::ChainCrossings& lanes, size_t l);
  // After lane `failed`'s read threw (of lanes [0, busy)): every other cursor keeps
  // the key and pose it holds (the lanes before it finish their step), its own is
  // dropped, the queue and the lanes are emptied.
  void abandon_after(simd::ChainCrossings& lanes, size_t failed, size_t busy,
                     const simd::KernelTable& kernels, RotationStore& out);

  // decode_run()'s lanes: a lane's run and how many of its segments are written.
  struct RunLane {
    const Run* run;
    uint32_t done;
  };
  void step_runs(const simd::KernelTable& kernels, std::span<const Run> runs, RotationStore& out,
                 uint32_t* order);

  std::vector<Pending> pending_;
  // Each lane's track and its steps left; null slots from the first idle lane on
  // (between flushes, all).
  std::array<Pending, kLanes> lane_{};
};

// (Inline: sequential playback adds every crossing.)
inline bool ChainCrossingBatch::add(const codec::TrackView& view,
                                    std::optional<codec::RotationChainCursor>& slot, uint32_t key,
                                    size_t joint, const TrackSnapshots& seeks) {
  // As codec::walk_to: forward from the cursor if no anchor lies between (and `key`
  // starts a segment: the next key does if it is not the track's last) nor a
  // snapshot (a whole every_keys steps away, and more than one), else from the
  // anchor or the snapshot at or before `key`.
  const bool walks = slot && codec::can_walk(view.anchors, slot->key, slot->next_anchor, key) &&
                     size_t(key) + 1 < view.frames.size() && key - slot->key < seeks.walk_below;
  if (!walks) restart(view, slot, key, seeks);
  if (slot->key == key) return false;
  pending_.push_back({&slot, &view, joint, key - slot->key});
  return true;
}

}  // namespace vela::runtime
