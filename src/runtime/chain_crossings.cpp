#include "runtime/chain_crossings.h"

#include <algorithm>
#include <exception>

#include "codec/chain_math.h"
#include "codec/grid_blocks.h"

namespace vela::runtime {

namespace {

constexpr size_t kLanes = simd::ChainCrossings::kLanes;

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

size_t ChainCrossingBatch::stage(simd::ChainCrossings& lanes, size_t begin, size_t n,
                                 std::exception_ptr* error) {
  for (size_t l = 0; l < n; ++l) {
    const Pending& p = pending_[begin + l];
    codec::RotationChainCursor& c = **p.slot;
    for (int i = 0; i < 4; ++i) lanes.pose[i][l] = c.pose[i];
    for (int i = 0; i < 3; ++i) lanes.left[i][l] = c.vector[i];
    try {
      codec::read_next_velocity(c);
    } catch (...) {
      p.slot->reset();
      *error = std::current_exception();
      return l;
    }
    for (int i = 0; i < 3; ++i) lanes.entered[i][l] = c.vector[i];
    const uint32_t frame0 = p.view->frames[c.key], frame1 = p.view->frames[c.key + 1];
    lanes.frames[l] = codec::segment_frames(frame0, frame1);
  }
  return n;
}

void ChainCrossingBatch::flush(const simd::KernelTable& kernels, RotationStore& out) {
  // One per thread, hot in cache whichever Context runs, and zero at first: the
  // lanes the kernel computes past `count` (whole double vectors) hold what an
  // earlier step left or zeros, finite either way, as the kernel needs.
  static thread_local simd::ChainCrossings lanes{};
  while (!pending_.empty()) {
    // One step for every pending track, kLanes at a time; the finished ones leave.
    size_t kept = 0;
    for (size_t begin = 0; begin < pending_.size(); begin += kLanes) {
      const size_t n = std::min(kLanes, pending_.size() - begin);
      std::exception_ptr error;
      lanes.count = stage(lanes, begin, n, &error);
      if (lanes.count > 0) kernels.cross_chained_keys(lanes);
      for (size_t l = 0; l < lanes.count; ++l) {
        Pending p = pending_[begin + l];
        codec::RotationChainCursor& c = **p.slot;
        c.pose = Quatd(lanes.pose[0][l], lanes.pose[1][l], lanes.pose[2][l], lanes.pose[3][l]);
        if (--p.steps == 0)
          write_segment(lanes, l, *p.view, c.key, p.joint, out);
        else
          pending_[kept++] = p;  // (kept <= begin + l: nothing unread is overwritten)
      }
      if (error) {
        abandon();
        std::rethrow_exception(error);
      }
    }
    pending_.resize(kept);
  }
}

}  // namespace vela::runtime
