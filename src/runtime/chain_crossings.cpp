#include "runtime/chain_crossings.h"

#include <algorithm>
#include <array>

#include "codec/chain_math.h"
#include "codec/grid_blocks.h"
#include "runtime/lane_outputs.h"
#include "runtime/lane_writers.h"

namespace vela::runtime {

namespace {

// One per thread, hot in cache whichever Context runs, and zero at first: the lanes
// the kernel computes past `count` (whole double vectors) hold what an earlier step
// left or zeros, finite either way, as the kernel needs.
thread_local simd::ChainCrossings chain_lanes{};

// Lane l's segment, as the scalar write_chained_rotation would write it.
void write_segment(const simd::ChainCrossings& lanes, size_t l, const codec::TrackView& view, uint32_t key,
                   size_t joint, RotationStore& out) {
  write(lanes, l, joint, out);
  out.frame0[joint] = stream_frame(view.frames[key]);
  out.frame1[joint] = stream_frame(view.frames[key + 1]);
}

// Lane l takes cursor c's pose and velocity.
void load_cursor(simd::ChainCrossings& lanes, size_t l, const codec::RotationChainCursor& c) {
  for (int i = 0; i < 4; ++i) lanes.pose[i][l] = c.pose[i];
  for (int i = 0; i < 3; ++i) lanes.left[i][l] = c.vector[i];
}

// Lane l's pose into cursor c.
void keep_lane_pose(const simd::ChainCrossings& lanes, size_t l, codec::RotationChainCursor& c) {
  c.pose = Quatd(lanes.pose[0][l], lanes.pose[1][l], lanes.pose[2][l], lanes.pose[3][l]);
}

// Moves lane `from`'s pose and velocity to lane `to`.
void move_lane(simd::ChainCrossings& lanes, size_t from, size_t to) {
  for (int i = 0; i < 4; ++i) lanes.pose[i][to] = lanes.pose[i][from];
  for (int i = 0; i < 3; ++i) lanes.left[i][to] = lanes.left[i][from];
}

// Whether cursor c's next key is an anchor of its track (where walk_to starts again).
bool anchor_next(const codec::TrackView& view, const codec::RotationChainCursor& c) {
  return c.next_anchor < view.anchors.size() && view.anchors[c.next_anchor] == c.key + 1;
}

// While a run's next key is an anchor, starts its cursor there and writes that segment's
// values from it, at `at` (then the next position). Whether a segment is left for the
// lanes to step into.
bool enter_anchors(const ChainCrossingBatch::Run& run, uint32_t& done, RotationStore& out, uint32_t* order,
                   uint32_t& at) {
  while (done < run.count) {
    if (!anchor_next(*run.view, **run.slot)) return true;
    codec::start_at_anchor(*run.view, (*run.slot)->next_anchor, *run.slot);
    write_chained_values(out, at, *run.view, **run.slot);
    order[run.entries[done++]] = at++;
  }
  return false;
}

}  // namespace

void ChainCrossingBatch::restart(const codec::TrackView& view,
                                 std::optional<codec::RotationChainCursor>& slot, uint32_t key,
                                 const TrackSnapshots& seeks) {
  codec::check_segment_key(view, key);
  try {
    const size_t anchor = codec::grid::anchor_before(view, key);
    // (No anchor lies after the snapshot up to `key`; at the anchor itself the
    // snapshot holds its state, without the pose to decode.)
    if (!seeks.at.empty()) {
      const codec::RotationChainSnapshot& s = seeks.at[key / seeks.every_keys];
      if (s.key >= view.anchors[anchor]) return codec::restore_cursor(view, s, slot);
    }
    codec::start_at_anchor(view, anchor, slot);
  } catch (...) {
    slot.reset();
    throw;
  }
}

void ChainCrossingBatch::load(simd::ChainCrossings& lanes, size_t l, const Pending& track) {
  lane_[l] = track;
  load_cursor(lanes, l, **track.slot);
  lanes.frames[l] = 1.0;  // (until its last step: only that step's constants are written)
}

void ChainCrossingBatch::read_velocity(simd::ChainCrossings& lanes, size_t l) {
  codec::RotationChainCursor& c = **lane_[l].slot;
  codec::read_next_velocity(c);
  for (int i = 0; i < 3; ++i) lanes.entered[i][l] = c.vector[i];
  if (lane_[l].steps == 1) {
    lanes.frames[l] = codec::segment_frames(lane_[l].view->frames[c.key], lane_[l].view->frames[c.key + 1]);
    lanes.constants = true;
  }
}

void ChainCrossingBatch::keep_pose(const simd::ChainCrossings& lanes, size_t l) {
  keep_lane_pose(lanes, l, **lane_[l].slot);
}

size_t ChainCrossingBatch::finish_round(simd::ChainCrossings& lanes, size_t busy, RotationStore& out,
                                        size_t& next) {
  bool emptied = false;
  for (size_t l = 0; l < busy; ++l) {
    Pending& p = lane_[l];
    if (--p.steps > 0) continue;
    keep_pose(lanes, l);
    write_segment(lanes, l, *p.view, (*p.slot)->key, p.joint, out);
    if (next < pending_.size()) {
      load(lanes, l, pending_[next++]);
    } else {
      p.slot = nullptr;
      emptied = true;
    }
  }
  return emptied ? pack(lanes, busy) : busy;
}

size_t ChainCrossingBatch::pack(simd::ChainCrossings& lanes, size_t busy) {
  size_t kept = 0;
  for (size_t l = 0; l < busy; ++l) {
    if (!lane_[l].slot) continue;
    if (l != kept) {
      move_lane(lanes, l, kept);
      lane_[kept] = lane_[l];
      lane_[l].slot = nullptr;
    }
    ++kept;
  }
  return kept;
}

void ChainCrossingBatch::flush(const simd::KernelTable& kernels, RotationStore& out) {
  simd::ChainCrossings& lanes = chain_lanes;
  size_t next = 0, busy = 0;
  while (busy < kLanes && next < pending_.size()) load(lanes, busy++, pending_[next++]);
  // Each round steps every busy lane's track once; a lane whose track is done takes
  // the next queued one, or is packed away. A track's pose stays in its lane (the
  // kernel's output is the next step's input) until its last step.
  while (busy > 0) {
    lanes.constants = false;
    size_t l = 0;
    try {
      for (; l < busy; ++l) read_velocity(lanes, l);
    } catch (...) {
      abandon_after(lanes, l, busy, kernels, out);
      throw;
    }
    lanes.count = busy;
    kernels.cross_chained_keys(lanes);
    busy = finish_round(lanes, busy, out, next);
  }
  pending_.clear();
}

void ChainCrossingBatch::abandon_after(simd::ChainCrossings& lanes, size_t failed, size_t busy,
                                       const simd::KernelTable& kernels, RotationStore& out) {
  (*lane_[failed].slot).reset();
  // The lanes after the failed one have not read this round: their cursors stand at
  // the key they entered last round, whose pose is in the lane.
  for (size_t l = failed + 1; l < busy; ++l) keep_pose(lanes, l);
  // The ones before it have read: their step is taken (and written if it was their last).
  if (failed > 0) {
    lanes.count = failed;
    kernels.cross_chained_keys(lanes);
    for (size_t l = 0; l < failed; ++l) {
      keep_pose(lanes, l);
      if (--lane_[l].steps == 0)
        write_segment(lanes, l, *lane_[l].view, (*lane_[l].slot)->key, lane_[l].joint, out);
    }
  }
  abandon();
}

std::vector<uint8_t> ChainCrossingBatch::written_streams() {
  return streams_written<RotationStore>(chain_lanes);
}

void ChainCrossingBatch::decode_run(const simd::KernelTable& kernels, std::span<const Run> runs,
                                    RotationStore& out, uint32_t* order) {
  try {
    step_runs(kernels, runs, out, order);
  } catch (...) {
    // (Some cursors have read a key whose pose is still in a lane: none may be resumed.)
    for (const Run& run : runs) run.slot->reset();
    throw;
  }
}

void ChainCrossingBatch::step_runs(const simd::KernelTable& kernels, std::span<const Run> runs,
                                   RotationStore& out, uint32_t* order) {
  simd::ChainCrossings& lanes = chain_lanes;
  std::array<RunLane, kLanes> in{};
  size_t next = 0, busy = 0;
  uint32_t at = 0;  // where the next values go
  // Lane l takes the next run with a segment left to step into (its anchors' written).
  const auto take = [&](size_t l) {
    while (next < runs.size()) {
      RunLane lane{&runs[next++], 0};
      if (!enter_anchors(*lane.run, lane.done, out, order, at)) continue;
      in[l] = lane;
      load_cursor(lanes, l, **lane.run->slot);
      return true;
    }
    return false;
  };
  while (busy < kLanes && take(busy)) ++busy;
  lanes.constants = true;  // (every step enters a segment that is written)
  while (busy > 0) {
    for (size_t l = 0; l < busy; ++l) {
      const Run& run = *in[l].run;
      codec::RotationChainCursor& c = **run.slot;
      codec::read_next_velocity(c);
      for (int i = 0; i < 3; ++i) lanes.entered[i][l] = c.vector[i];
      lanes.frames[l] = codec::segment_frames(run.view->frames[c.key], run.view->frames[c.key + 1]);
    }
    lanes.count = busy;
    kernels.cross_chained_keys(lanes);
    // The round's values go to [at, at + busy) (the lanes past them are overwritten by
    // what follows). A lane whose run ends or reaches an anchor hands its pose back to
    // the cursor, goes on from the anchor or takes the next run, or is packed away.
    write_run(lanes, at, out);
    const uint32_t round = at;
    at += uint32_t(busy);
    size_t kept = 0;
    for (size_t l = 0; l < busy; ++l) {
      RunLane& lane = in[l];
      const Run& run = *lane.run;
      order[run.entries[lane.done++]] = round + uint32_t(l);
      codec::RotationChainCursor& c = **run.slot;
      if (lane.done == run.count || anchor_next(*run.view, c)) {
        keep_lane_pose(lanes, l, c);
        if (enter_anchors(run, lane.done, out, order, at))
          load_cursor(lanes, l, **run.slot);
        else if (!take(l))
          continue;
      }
      if (l != kept) {
        move_lane(lanes, l, kept);
        in[kept] = in[l];
      }
      ++kept;
    }
    busy = kept;
  }
}

}  // namespace vela::runtime
