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

// A rotation velocity v as a unit axis (x if it is zero) and an angle |v|, as every
// decoder of velocity_chained splits it (simd/chain_crossings_impl.h in lanes): by one
// division and three products, not three divisions (the lanes wait on each).
inline void velocity_axis_angle(const Vec3d& v, Vec3d& axis, double& angle) {
  angle = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  const double inverse = 1.0 / angle;
  axis = angle > 0 ? Vec3d{v.x * inverse, v.y * inverse, v.z * inverse} : Vec3d{1, 0, 0};
}

// A rotation track at `key`: the reader has just read the key's velocity.
struct RotationChainCursor {
  // With its reader at an anchor's block (built in place).
  RotationChainCursor(const TrackView& view, const grid::Layout& l, size_t anchor_index)
      : reader(view, l, anchor_index) {}
  // With its reader at the start of `block`, at payload bit `block_at`.
  RotationChainCursor(const TrackView& view, const grid::Layout& l, uint32_t block, uint64_t block_at)
      : reader(view, l, block, block_at) {}
  grid::Reader reader;
  uint32_t key = 0;
  size_t next_anchor = 0;  // index in view.anchors of the first anchor after `key`
  Quatd pose;              // the pose at `key`
  Vec3d vector;            // the key's grid velocity, in radians

  // The velocity as a unit axis (x if it is zero) and an angle in [0, π].
  void axis_angle(Vec3d& axis, double& angle) const { velocity_axis_angle(vector, axis, angle); }
};

// What a cursor needs to be rebuilt at its key without replaying the chain there
// (runtime::SeekIndex keeps one every few keys): the key's pose and velocity, the
// bit offset of the key's block, and the first anchor after it. A cursor restored
// from it (restore_cursor) steps on exactly as the one it was taken from.
struct RotationChainSnapshot {
  Quatd pose;
  Vec3d vector;
  uint64_t block_at = 0;
  uint32_t key = 0;
  uint32_t next_anchor = 0;
};
inline RotationChainSnapshot snapshot_of(const RotationChainCursor& c) {
  return {c.pose, c.vector, c.reader.block_at(), c.key, uint32_t(c.next_anchor)};
}

// A velocity's angle never exceeds π (shortest path); grid rounding can add a
// little, anything beyond this is a corrupt track.
inline constexpr double kLargestAngle = 3.15;

// A rotation velocity N · step read at `key`: throws vela::Error if it turns by
// more than kLargestAngle.
[[noreturn]] void throw_velocity_beyond_half_turn(uint32_t key, double angle);
inline Vec3d checked_velocity(const grid::Vector& g, double step, uint32_t key) {
  const Vec3d v = grid::scaled(g, step);
  const double angle2 = v.x * v.x + v.y * v.y + v.z * v.z;
  if (!(angle2 <= kLargestAngle * kLargestAngle)) [[unlikely]]
    throw_velocity_beyond_half_turn(key, std::sqrt(angle2));
  return v;
}

// One step's reading half: moves `c` to its next key and reads that key's velocity,
// leaving `pose` at the key before. The caller must then set pose = chain_step(old
// pose, old vector) (the step in velocity_chained_codec.cpp does; the runtime batches
// it across tracks). Throws like checked_velocity; the cursor must be dropped then.
inline void read_next_velocity(RotationChainCursor& c) {
  ++c.key;
  const grid::Vector g = c.reader.next();  // (before step(): next() may enter a block on another grid)
  c.vector = checked_velocity(g, c.reader.step(), c.key);
}

// A translation or scale track at `key`: the reader has just read its displacement.
struct VectorChainCursor {
  VectorChainCursor(const TrackView& view, const grid::Layout& l, size_t anchor_index)
      : reader(view, l, anchor_index) {}
  VectorChainCursor(const TrackView& view, const grid::Layout& l, uint32_t block, uint64_t block_at)
      : reader(view, l, block, block_at) {}
  grid::Reader reader;
  uint32_t key = 0;
  size_t next_anchor = 0;
  Vec3d value;         // at `key`
  Vec3d displacement;  // of the key's segment, on its block's grid
};

// Builds `cursor` (either kind) in place at `key`, whose block starts at payload bit
// `block_at`, its reader just past the key's value `grid_value` (grid step × integer:
// what the next change is counted from), `next_anchor` the first anchor after it.
// The caller then sets the chain's state at `key` (pose or value, and the velocity or
// displacement). Throws vela::Error if the block is corrupt: the cursor must be
// dropped then.
template <class Cursor>
Cursor& emplace_cursor_at(const TrackView& view, const grid::Layout& l, uint32_t key, uint64_t block_at,
                          const Vec3d& grid_value, size_t next_anchor, std::optional<Cursor>& cursor) {
  Cursor& c = cursor.emplace(view, l, key / kChainedBlockKeys, block_at);
  c.reader.seek(key + 1, {grid_value.x, grid_value.y, grid_value.z});
  c.key = key;
  c.next_anchor = next_anchor;
  return c;
}

// Whether walking a cursor forward from `at` (the first anchor after it: index
// `next_anchor`) to `key` passes no anchor (else starting at the anchor is nearer).
inline bool can_walk(std::span<const uint32_t> anchors, uint32_t at, size_t next_anchor, uint32_t key) {
  return at <= key && (next_anchor >= anchors.size() || anchors[next_anchor] > key);
}

// Throws vela::Error if `key` starts no segment (the track's last key starts none).
[[noreturn]] void throw_no_segment_at(uint32_t key);
inline void check_segment_key(const TrackView& view, uint32_t key) {
  if (size_t(key) + 1 >= view.frames.size()) throw_no_segment_at(key);
}

// The walk both chained codecs share. `start(anchor_index)` puts the cursor at an
// anchor (its stored value, its block); `step(cursor)` moves it one key on inside an
// anchor's span. The cursor goes forward from where it is if no anchor lies between,
// else from the anchor at or before `key`; at each anchor it passes it restarts
// there, as a decode from that anchor would. If decoding throws, the cursor is
// dropped: a half-moved one would claim a key whose values it does not hold.
template <class Cursor, class Start, class Step>
void walk_to(const TrackView& view, uint32_t key, std::optional<Cursor>& cursor, Start start, Step step) {
  check_segment_key(view, key);
  try {
    const bool next = cursor && cursor->key + 1 == key;  // sequential playback
    if (!next && !(cursor && can_walk(view.anchors, cursor->key, cursor->next_anchor, key)))
      start(grid::anchor_before(view, key));
    while (cursor->key < key) {
      const size_t a = cursor->next_anchor;
      if (a < view.anchors.size() && view.anchors[a] == cursor->key + 1)
        start(a);
      else
        step(*cursor);
    }
  } catch (...) {
    cursor.reset();
    throw;
  }
}

// Whether decoding `key` may continue from `previous`, a segment of this track (or
// null): it is earlier, its block is known and no anchor lies between. Gives the
// index of the first anchor after it.
template <class Segment>
std::optional<size_t> resumable(const TrackView& view, const Segment* previous, uint32_t key) {
  if (!previous || !grid::is_track_segment(view, *previous) || previous->key >= key ||
      previous->block_bit == 0)
    return std::nullopt;
  const size_t next_anchor = grid::anchor_before(view, previous->key) + 1;
  if (!can_walk(view.anchors, previous->key, next_anchor, key)) return std::nullopt;
  return next_anchor;
}

// Puts `cursor` at the anchor `anchor_index` of an animated velocity_chained
// rotation track (its stored pose, its first velocity), built in place. Throws
// vela::Error if the anchor or its block is corrupt.
void start_at_anchor(const TrackView& view, size_t anchor_index, std::optional<RotationChainCursor>& cursor);

// Puts `cursor` where `snapshot` (taken on this track) was taken, built in place.
// Throws vela::Error if the snapshot's block is corrupt (the cursor must be dropped).
void restore_cursor(const TrackView& view, const RotationChainSnapshot& snapshot,
                    std::optional<RotationChainCursor>& cursor);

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
