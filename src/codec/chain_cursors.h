// Internal: velocity-chained tracks decoded key after key. A cursor keeps the grid
// reader where its key's value ended, with the chain's state at that key, so that
// playing forward costs one chain step per key: no anchor search, no seek, no block
// header read again. The runtime keeps one per animated chained track; the key
// decoders (decode_velocity_chained_key, decode_chained_vector_key) are built on
// them, so both chain exactly as the encoder does.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "codec/grid_blocks.h"
#include "vela/math.h"
#include "vela/segment.h"

namespace vela::codec {

// A rotation track at `key`: the reader has just read the key's velocity.
struct RotationChainCursor {
  explicit RotationChainCursor(const grid::Reader& r) : reader(r) {}
  // With its reader at an anchor's block (built in place).
  RotationChainCursor(const TrackView& view, const grid::Layout& l, size_t anchor_index)
      : reader(view, l, anchor_index) {}
  grid::Reader reader;
  uint32_t key = 0;
  size_t next_anchor = 0;  // index in view.anchors of the first anchor after `key`
  Quatd pose;              // the pose at `key`
  Vec3d vector;            // the key's grid velocity, in radians

  // The velocity as a unit axis (x if it is zero) and an angle in [0, π].
  void axis_angle(Vec3d& axis, double& angle) const {
    angle = std::sqrt(vector.x * vector.x + vector.y * vector.y + vector.z * vector.z);
    axis = angle > 0 ? Vec3d{vector.x / angle, vector.y / angle, vector.z / angle} : Vec3d{1, 0, 0};
  }
};

// A translation or scale track at `key`: the reader has just read its displacement.
struct VectorChainCursor {
  explicit VectorChainCursor(const grid::Reader& r) : reader(r) {}
  VectorChainCursor(const TrackView& view, const grid::Layout& l, size_t anchor_index)
      : reader(view, l, anchor_index) {}
  grid::Reader reader;
  uint32_t key = 0;
  size_t next_anchor = 0;
  Vec3d value;         // at `key`
  Vec3d displacement;  // of the key's segment, on its block's grid
};

// Whether walking a cursor forward to `key` passes no anchor (else starting at the
// anchor is nearer).
template <class Cursor>
bool can_walk(std::span<const uint32_t> anchors, const Cursor& c, uint32_t key) {
  return c.key <= key && (c.next_anchor >= anchors.size() || anchors[c.next_anchor] > key);
}

// Moves `cursor` to `key` of an animated velocity_chained track: forward from where it
// is if no anchor lies between (the cursor must belong to this track), else from the
// anchor at or before `key`. Throws vela::Error if `key` starts no segment.
void move_cursor(const TrackView& view, uint32_t key, std::optional<RotationChainCursor>& cursor);
// The segment of `key`, moving `cursor` there.
RotationSegment chained_rotation_segment(const TrackView& view, uint32_t key,
                                         std::optional<RotationChainCursor>& cursor);
VectorSegment chained_vector_segment(const TrackView& view, uint32_t key,
                                     std::optional<VectorChainCursor>& cursor);

}  // namespace vela::codec
