#include "runtime/chain_crossings.h"

#include <algorithm>

#include "codec/chain_math.h"
#include "codec/grid_blocks.h"

namespace vela::runtime {

namespace {

// Lane l's segment, as the scalar write_chained_rotation would write it.
void write_segment(const simd::ChainCrossings& lanes, size_t l, const codec::TrackView& view, uint32_t key,
                   size_t joint, RotationStore& out) {
  for (int i = 0; i < 4; ++i) {
    out.a[i][joint] = lanes.a[i][l];
    out.b[i][joint] = lanes.b[i][l];
  }
  for (int i = 0; i < 3; ++i) out.c[i][joint] = lanes.c[i][l];
  out.rate[joint] = lanes.rate[l];
  out.frame0[joint] = stream_frame(view.frames[key]);
  out.frame1[joint] = stream_frame(view.frames[key + 1]);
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
  const codec::RotationChainCursor& c = **track.slot;
  for (int i = 0; i < 4; ++i) lanes.pose[i][l] = c.pose[i];
  for (int i = 0; i < 3; ++i) lanes.left[i][l] = c.vector[i];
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
  codec::RotationChainCursor& c = **lane_[l].slot;
  c.pose = Quatd(lanes.pose[0][l], lanes.pose[1][l], lanes.pose[2][l], lanes.pose[3][l]);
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
      for (int i = 0; i < 4; ++i) lanes.pose[i][kept] = lanes.pose[i][l];
      for (int i = 0; i < 3; ++i) lanes.left[i][kept] = lanes.left[i][l];
      lane_[kept] = lane_[l];
      lane_[l].slot = nullptr;
    }
    ++kept;
  }
  return kept;
}

void ChainCrossingBatch::flush(const simd::KernelTable& kernels, RotationStore& out) {
  // One per thread, hot in cache whichever Context runs, and zero at first: the
  // lanes the kernel computes past `count` (whole double vectors) hold what an
  // earlier step left or zeros, finite either way, as the kernel needs.
  static thread_local simd::ChainCrossings lanes{};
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

}  // namespace vela::runtime
