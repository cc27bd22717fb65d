// The chained velocity codec: a key stores only the angular velocity of its
// segment; its pose is where the previous segment ends (chain_math.h). Each
// velocity is fitted from the decoded chain pose to the source pose at the next
// key, so quantization error does not accumulate.
//
// A velocity is the rotation vector v = axis · angle of its segment, on a grid of
// step 2^−bits[1] radians: v = N · step with integer N. Keys come in blocks of
// kChainedBlockKeys; every N is stored as the change from the key before (a block
// that starts at an anchor stores its first N as is), each component in the fewest
// bits that hold the block's changes. Motion is smooth at the sample rates of motion capture, so those
// changes are much smaller than the velocities themselves: a block of slow or steady motion costs a few bits
// per key, and only the blocks that need it pay for a fast or jerky one. Full poses (smallest three) are
// stored for anchor keys — key 0, then block starts at least every anchor_keys keys and every anchor_frames
// frames — each with the offset of its block, so a seek replays at most the keys since the anchor.
//
// The velocities are stored as grid_blocks.h describes; an anchor's value is its
// pose (smallest three, 2 + 3·bits[0] bits).
#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "codec/chain_cursors.h"
#include "codec/chain_math.h"
#include "codec/codecs.h"
#include "codec/grid_blocks.h"
#include "vela/error.h"
#include "vela/quantize.h"

namespace vela::codec {
namespace {

using grid::Vector;
using namespace velocity_detail;

constexpr double kHalfTurn = 3.14159265358979323846;

grid::Layout layout_of(const TrackHeader& h) { return grid::rotation_layout(h); }

// The nearest grid point, or if that turns by more than π (a coarse grid near a
// half turn), the one towards zero, which turns by no more than the velocity.
Vector to_grid(Vec3d axis, double angle, double step) {
  Vector g;
  double length2 = 0;
  for (int c = 0; c < 3; ++c) {
    g.n[c] = std::llround(axis[c] * angle / step);
    length2 += double(g.n[c]) * step * double(g.n[c]) * step;
  }
  if (length2 > kHalfTurn * kHalfTurn)
    for (int c = 0; c < 3; ++c) g.n[c] = int64_t(std::trunc(axis[c] * angle / step));
  return g;
}

struct Chain {
  std::vector<Vector> velocities;  // one per key but the last, on its block's grid
  std::vector<Quatd> poses;        // at every key but the last
};

Chain run_chain(const RotationTrackInput& in, const std::vector<uint32_t>& anchors,
                const std::vector<Quatd>& anchor_poses, double track_step) {
  const size_t records = in.frames.size() - 1;
  Chain chain;
  chain.velocities.resize(records);
  chain.poses.resize(records);
  size_t next_anchor = 0;
  Quatd pose;
  for (uint32_t k = 0; k < records; ++k) {
    if (next_anchor < anchors.size() && anchors[next_anchor] == k) pose = anchor_poses[next_anchor++];
    chain.poses[k] = pose;
    Vec3d axis;
    double angle = 0;
    fit(pose, in.samples[in.frames[k + 1]], axis, angle);
    const double step =
        grid::block_step(track_step, grid::coarsening_of(in.block_coarsening, k / kChainedBlockKeys));
    const Vector& g = chain.velocities[k] = to_grid(axis, angle, step);
    // What the decoder will chain with (checked_velocity, chain_cursors.h).
    pose = chain_step(pose, grid::scaled(g, step));
  }
  return chain;
}

Quatd read_anchor_pose(const TrackView& view, const grid::Layout& l, size_t anchor_index) {
  return quant::decode_smallest_three(view.reader().read(l.anchor_at(anchor_index), l.value_bits),
                                      view.header.bits[0]);
}

}  // namespace

EncodedTrack encode_velocity_chained_track(const RotationTrackInput& in, std::vector<Quatd>* chain_poses) {
  const FieldBits& bits = in.bits;
  const std::vector<uint32_t> anchors = grid::choose_anchors(in.frames, in.anchor_keys, in.anchor_frames);
  std::vector<uint64_t> anchor_codes(anchors.size());
  std::vector<Quatd> anchor_poses(anchors.size());
  for (size_t i = 0; i < anchors.size(); ++i) {
    anchor_codes[i] = quant::encode_smallest_three(in.samples[in.frames[anchors[i]]], bits.b[0]);
    anchor_poses[i] = quant::decode_smallest_three(anchor_codes[i], bits.b[0]);
  }
  const double step = std::ldexp(1.0, -int(bits.b[1]));
  const Chain chain = run_chain(in, anchors, anchor_poses, step);
  quant::BitWriter blocks;
  const std::vector<uint64_t> starts =
      grid::write_blocks(blocks, chain.velocities, in.block_coarsening, anchors, step);
  const auto write_pose = [&](quant::BitWriter& out, size_t i) {
    out.write(anchor_codes[i], pose_bits(bits));
  };
  if (chain_poses) *chain_poses = chain.poses;
  return grid::assemble_track(in.frames, anchors, write_pose, blocks, starts, bits.b[0], bits.b[1]);
}

namespace {

// The next key inside an anchor's span: its pose is where the key before ends.
void step(RotationChainCursor& c) {
  c.pose = chain_step(c.pose, c.vector);
  read_next_velocity(c);
}

// A cursor at the key of `s`, a decoded segment of this track (its block known):
// the segment's pose is the key's, and its grid velocity what the next change is
// counted from.
void emplace_at_segment(const TrackView& view, const RotationSegment& s, size_t next_anchor,
                        std::optional<RotationChainCursor>& cursor) {
  RotationChainCursor& c =
      emplace_cursor_at(view, layout_of(view.header), s.key, s.block_bit - 1, s.v0, next_anchor, cursor);
  c.pose = s.q;
  c.vector = s.v0;
}

RotationSegment segment_at(const TrackView& view, const RotationChainCursor& c) {
  Vec3d axis;
  double angle = 0;
  c.axis_angle(axis, angle);
  RotationSegment s =
      velocity_segment(c.key, view.frames[c.key], view.frames[c.key + 1], c.pose, axis, angle);
  s.v0 = c.vector;  // the grid velocity, from which the next key's change is counted
  s.block_bit = c.reader.block_at() + 1;
  return s;
}

}  // namespace

// (Built in place: a seek restarts cursors often, and copying a just-built one
// costs more than building it.)
void start_at_anchor(const TrackView& view, size_t anchor_index, std::optional<RotationChainCursor>& cursor) {
  const grid::Layout l = layout_of(view.header);
  RotationChainCursor& c = cursor.emplace(view, l, anchor_index);
  c.key = view.anchors[anchor_index];
  c.next_anchor = anchor_index + 1;
  c.pose = read_anchor_pose(view, l, anchor_index);
  const Vector g = c.reader.next();  // (before step(): next() may enter a block on another grid)
  c.vector = checked_velocity(g, c.reader.step(), c.key);
}

void restore_cursor(const TrackView& view, const RotationChainSnapshot& snapshot,
                    std::optional<RotationChainCursor>& cursor) {
  RotationChainCursor& c = emplace_cursor_at(view, layout_of(view.header), snapshot.key, snapshot.block_at,
                                             snapshot.vector, snapshot.next_anchor, cursor);
  c.pose = snapshot.pose;
  c.vector = snapshot.vector;
}

void throw_no_segment_at(uint32_t key) {
  throw Error("decode: velocity-chained track: no segment at key " + std::to_string(key));
}

void throw_velocity_beyond_half_turn(uint32_t key, double angle) {
  throw Error("decode: velocity-chained track: key " + std::to_string(key) + " turns by " +
              std::to_string(angle) + " rad, more than half a turn");
}

void move_cursor(const TrackView& view, uint32_t key, std::optional<RotationChainCursor>& cursor) {
  walk_to(
      view, key, cursor, [&](size_t anchor) { start_at_anchor(view, anchor, cursor); }, step);
}

RotationSegment chained_rotation_segment(const TrackView& view, uint32_t key,
                                         std::optional<RotationChainCursor>& cursor) {
  move_cursor(view, key, cursor);
  return segment_at(view, *cursor);
}

RotationSegment decode_velocity_chained_key(const TrackView& view, uint32_t key,
                                            const RotationSegment* previous) {
  if (previous && grid::is_track_segment(view, *previous) && previous->key == key) return *previous;
  std::optional<RotationChainCursor> cursor;
  if (const std::optional<size_t> next_anchor = resumable(view, previous, key))
    emplace_at_segment(view, *previous, *next_anchor, cursor);
  return chained_rotation_segment(view, key, cursor);
}

std::string velocity_chained_problem(const TrackView& view) {
  return grid::check_track(view, layout_of(view.header), [](uint32_t key, const Vector& g, double step) {
    const double angle = length(grid::scaled(g, step));
    if (angle <= kLargestAngle) return std::string();
    return "key " + std::to_string(key) + " turns by " + std::to_string(angle) +
           " rad, more than half a turn";
  });
}

}  // namespace vela::codec
