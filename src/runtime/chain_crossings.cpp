#include "runtime/chain_crossings.h"

#include <algorithm>

namespace vela::runtime {

bool ChainCrossingBatch::add(const codec::TrackView& view, std::optional<codec::RotationChainCursor>& cursor,
                             uint32_t frame, size_t joint, RotationStore& out) {
  if (!cursor) return false;
  codec::RotationChainCursor& c = *cursor;
  const uint32_t key = c.key + 1;
  const std::span<const uint32_t> frames = view.frames;
  if (size_t(key) + 1 >= frames.size() || frame < frames[key] || frame >= frames[key + 1] ||
      !codec::steps_to(view, c, key))
    return false;
  const size_t l = lanes_.count;
  for (int i = 0; i < 4; ++i) lanes_.pose[i][l] = c.pose[i];
  for (int i = 0; i < 3; ++i) lanes_.left[i][l] = c.vector[i];
  try {
    codec::read_next_velocity(c);
  } catch (...) {
    cursor.reset();
    throw;
  }
  for (int i = 0; i < 3; ++i) lanes_.entered[i][l] = c.vector[i];
  const uint32_t frame0 = frames[key], frame1 = frames[key + 1];
  lanes_.frames[l] = frame1 > frame0 ? double(frame1 - frame0) : 1.0;  // as codec::segment_speed
  out.frame0[joint] = stream_frame(frame0);
  out.frame1[joint] = stream_frame(frame1);
  cursors_[l] = &c;
  joints_[l] = joint;
  lanes_.count = l + 1;
  return true;
}

void ChainCrossingBatch::flush(const simd::KernelTable& kernels, RotationStore& out) {
  const size_t n = lanes_.count;
  if (n == 0) return;
  // The kernel computes whole double vectors (at most 8 lanes): the lanes past n get
  // a copy of lane 0, finite values whose results are ignored.
  for (size_t l = n; l < std::min(simd::ChainCrossings::kLanes, (n + 7) / 8 * 8); ++l) {
    for (int i = 0; i < 4; ++i) lanes_.pose[i][l] = lanes_.pose[i][0];
    for (int i = 0; i < 3; ++i) lanes_.left[i][l] = lanes_.left[i][0];
    for (int i = 0; i < 3; ++i) lanes_.entered[i][l] = lanes_.entered[i][0];
    lanes_.frames[l] = lanes_.frames[0];
  }
  kernels.cross_chained_keys(lanes_);
  for (size_t l = 0; l < n; ++l) {
    codec::RotationChainCursor& c = *cursors_[l];
    c.pose = Quatd(lanes_.pose[0][l], lanes_.pose[1][l], lanes_.pose[2][l], lanes_.pose[3][l]);
    const size_t j = joints_[l];
    for (int i = 0; i < 4; ++i) {
      out.a[i][j] = lanes_.a[i][l];
      out.b[i][j] = lanes_.b[i][l];
    }
    for (int i = 0; i < 3; ++i) out.c[i][j] = lanes_.c[i][l];
    out.rate[j] = lanes_.rate[l];
  }
  lanes_.count = 0;
}

}  // namespace vela::runtime
