// The chained velocity codec: a key stores only the angular velocity of its
// segment; its pose is where the previous segment ends (chain_math.h). Each
// velocity is fitted from the decoded chain pose to the source pose at the next
// key, so quantization error does not accumulate.
//
// A velocity is the rotation vector v = axis · angle of its segment, on a grid of
// step 2^−bits[1] radians: v = N · step with integer N. Keys come in blocks of
// kChainedBlockKeys; every N is stored as the change from the key before (a block
// that starts at an anchor stores its first N as is), each component in the fewest
// bits that hold the block's values. Motion is smooth at the sample rates of motion capture, so those changes
// are much smaller than the velocities themselves: a block of slow or steady
// motion costs a few bits per key, and only the blocks that need it pay for a fast
// or jerky one. Full poses (smallest three) are stored for anchor keys — key 0,
// then block starts at least every anchor_keys keys and every anchor_frames frames
// — each with the offset of its block, so a seek replays at most the keys since
// the anchor.
//
// Track layout (after bit_offset):
//   anchors: num_anchors × [pose: 2 + 3·bits[0]] [block offset: bits[2]]
//   blocks:  [fresh: 1 bit] [change widths x y z: 3 × 5 bits]
//            fresh (every anchor's block): [first widths: 3 × 5 bits] [first N]
//                                          [(keys − 1) × 3 changes]
//            other blocks: keys × 3 changes, the first from the previous block's last
//            (fields in offset binary: value + 2^(width − 1))
#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "codec/chain_math.h"
#include "codec/codecs.h"
#include "vela/error.h"
#include "vela/quantize.h"

namespace vela::codec {
namespace chained_detail {
namespace {

constexpr int kWidthBits = 5;
constexpr int kCoarseningBits = 2;
// A block header: a flag (1: the block starts afresh, as every anchor's block does),
// its grid's coarsening, the widths of the changes, then for a fresh block the widths
// of its first velocity.
constexpr int kHeaderBits = 1 + kCoarseningBits + 3 * kWidthBits;
constexpr int kFreshHeaderBits = kHeaderBits + 3 * kWidthBits;
// A velocity's angle never exceeds π (shortest path); grid rounding can add a
// little, anything beyond this is a corrupt track.
constexpr double kLargestAngle = 3.15;
constexpr double kHalfTurn = 3.14159265358979323846;

// A block of velocities: a fresh block stores its first velocity as is (first[c]
// bits); any other block counts its first velocity, like all the others, as the
// change from the key before (the previous block's last).
struct BlockWidths {
  bool fresh = true;
  uint8_t coarsening = 0;  // the block's grid step is the track's · 2^coarsening
  uint8_t first[3] = {0, 0, 0};
  uint8_t change[3] = {0, 0, 0};
  int first_bits() const { return fresh ? first[0] + first[1] + first[2] : change_bits(); }
  int change_bits() const { return change[0] + change[1] + change[2]; }
  int header_bits() const { return fresh ? kFreshHeaderBits : kHeaderBits; }
  int width(bool first_key, int c) const { return first_key && fresh ? first[c] : change[c]; }
};

uint64_t block_bits(const BlockWidths& w, uint32_t keys) {
  return uint64_t(w.header_bits()) + uint64_t(w.first_bits()) +
         uint64_t(keys - 1) * uint64_t(w.change_bits());
}

// (Reading kFreshHeaderBits may pass the end of a short last block of a track at the
// end of the payload, so the flag is read first.)
BlockWidths read_widths(const quant::BitReader& in, uint64_t at) {
  BlockWidths w;
  w.fresh = in.read(at, 1) != 0;
  w.coarsening = uint8_t(in.read(at + 1, kCoarseningBits));
  const uint64_t packed = in.read(at + 1 + kCoarseningBits, (w.fresh ? 6 : 3) * kWidthBits);
  for (int c = 0; c < 3; ++c) {
    w.change[c] = uint8_t((packed >> (kWidthBits * c)) & 31);
    if (w.fresh) w.first[c] = uint8_t((packed >> (kWidthBits * (3 + c))) & 31);
  }
  return w;
}

void write_widths(quant::BitWriter& out, const BlockWidths& w) {
  out.write(w.fresh ? 1 : 0, 1);
  out.write(w.coarsening, kCoarseningBits);
  uint64_t packed = 0;
  for (int c = 0; c < 3; ++c) {
    packed |= uint64_t(w.change[c]) << (kWidthBits * c);
    if (w.fresh) packed |= uint64_t(w.first[c]) << (kWidthBits * (3 + c));
  }
  out.write(packed, (w.fresh ? 6 : 3) * kWidthBits);
}

// Bits of the smallest two's-complement range [−2^(w−1), 2^(w−1)) holding x (0 for 0).
uint8_t signed_width(int64_t x) {
  if (x == 0) return 0;
  const uint64_t magnitude = x < 0 ? uint64_t(-(x + 1)) : uint64_t(x);
  return uint8_t(std::bit_width(magnitude) + 1);
}

void write_signed(quant::BitWriter& out, int64_t x, int width) {
  if (width > 0) out.write(uint64_t(x + (int64_t(1) << (width - 1))), width);
}

int64_t read_signed(const quant::BitReader& in, uint64_t at, int width) {
  if (width == 0) return 0;
  return int64_t(in.read(at, width)) - (int64_t(1) << (width - 1));
}

struct GridVelocity {
  int64_t n[3] = {0, 0, 0};
};

// The grid step of a block: the track's, doubled `coarsening` times.
double block_step(double track_step, int coarsening) { return std::ldexp(track_step, coarsening); }

// `g` moved from a grid of step `from` to one of step `to` (the nearest point; the
// steps are powers of two apart, so this is exact arithmetic on every decoder).
GridVelocity regrid(GridVelocity g, double from, double to) {
  if (from == to) return g;
  for (int64_t& n : g.n) n = std::llround(double(n) * from / to);
  return g;
}

}  // namespace

// Where the parts of one track are, from its header.
struct Layout {
  uint32_t records = 0;  // num_keys − 1
  uint32_t blocks = 0;
  int pose_bits = 0;
  int offset_bits = 0;
  double step = 0;
  uint64_t anchors_at = 0;
  uint64_t blocks_at = 0;
};

Layout layout_of(const TrackHeader& h) {
  Layout l;
  l.records = h.num_keys > 0 ? h.num_keys - 1 : 0;
  l.blocks = (l.records + kChainedBlockKeys - 1) / kChainedBlockKeys;
  l.pose_bits = 2 + 3 * h.bits[0];
  l.offset_bits = h.bits[2];
  l.step = std::ldexp(1.0, -int(h.bits[1]));
  l.anchors_at = h.bit_offset;
  l.blocks_at = h.bit_offset + uint64_t(h.num_anchors) * uint64_t(l.pose_bits + l.offset_bits);
  return l;
}

uint32_t keys_in_block(const Layout& l, uint32_t block) {
  return std::min(kChainedBlockKeys, l.records - block * kChainedBlockKeys);
}

// The velocity a grid vector stands for, split as the segment math wants it. The
// encoder and the decoder both come through here (IEEE-exact operations only).
void split_velocity(const GridVelocity& g, double step, Vec3d& vector, Vec3d& axis, double& angle) {
  vector = {double(g.n[0]) * step, double(g.n[1]) * step, double(g.n[2]) * step};
  angle = std::sqrt(vector.x * vector.x + vector.y * vector.y + vector.z * vector.z);
  axis = angle > 0 ? Vec3d{vector.x / angle, vector.y / angle, vector.z / angle} : Vec3d{1, 0, 0};
}

}  // namespace chained_detail

using namespace chained_detail;
using namespace velocity_detail;

uint64_t velocity_chained_track_bits(const TrackHeader& h, std::span<const uint8_t> payload) {
  const Layout l = layout_of(h);
  const uint64_t size = uint64_t(payload.size()) * 8;
  if (l.blocks_at > size) return kInvalidTrackBits;
  const quant::BitReader in(payload);
  uint64_t at = l.blocks_at;
  for (uint32_t b = 0; b < l.blocks; ++b) {
    if (size - at < 1 || size - at < uint64_t(in.read(at, 1) ? kFreshHeaderBits : kHeaderBits))
      return kInvalidTrackBits;
    const uint64_t bits = block_bits(read_widths(in, at), keys_in_block(l, b));
    if (bits > size - at) return kInvalidTrackBits;
    at += bits;
  }
  return at - h.bit_offset;
}

namespace {

std::vector<uint32_t> choose_anchors(const RotationTrackInput& in) {
  const uint32_t every =
      std::max<uint32_t>(1, (in.anchor_keys + kChainedBlockKeys - 1) / kChainedBlockKeys) * kChainedBlockKeys;
  std::vector<uint32_t> anchors = {0};
  for (uint32_t k = kChainedBlockKeys; k + 1 < uint32_t(in.frames.size()); k += kChainedBlockKeys) {
    const uint32_t last = anchors.back();
    if (k - last >= every || double(in.frames[k] - in.frames[last]) >= in.anchor_frames) anchors.push_back(k);
  }
  return anchors;
}

// The nearest grid point, or if that turns by more than π (a coarse grid near a
// half turn), the one towards zero, which turns by no more than the velocity.
GridVelocity to_grid(Vec3d axis, double angle, double step) {
  GridVelocity g;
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
  std::vector<GridVelocity> velocities;  // one per record
  std::vector<Quatd> poses;              // at every key but the last
};

uint8_t coarsening_of(const RotationTrackInput& in, uint32_t block) {
  return block < in.block_coarsening.size() ? std::min(in.block_coarsening[block], kMaxBlockCoarsening) : 0;
}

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
    Vec3d axis, vector;
    double angle = 0;
    fit(pose, in.samples[in.frames[k + 1]], axis, angle);
    const double step = block_step(track_step, coarsening_of(in, k / kChainedBlockKeys));
    chain.velocities[k] = to_grid(axis, angle, step);
    split_velocity(chain.velocities[k], step, vector, axis, angle);
    pose = chain_end(velocity_segment(k, in.frames[k], in.frames[k + 1], pose, axis, angle));
  }
  return chain;
}

// The change of key k's velocity from the key before, on key k's grid (from zero for key 0).
int64_t change_at(const Chain& chain, const RotationTrackInput& in, uint32_t k, int c) {
  if (k == 0) return chain.velocities[0].n[c];
  const double track_step = std::ldexp(1.0, -int(in.bits.b[1]));
  const double from = block_step(track_step, coarsening_of(in, (k - 1) / kChainedBlockKeys));
  const double to = block_step(track_step, coarsening_of(in, k / kChainedBlockKeys));
  return chain.velocities[k].n[c] - regrid(chain.velocities[k - 1], from, to).n[c];
}

BlockWidths widths_of(const Chain& chain, const RotationTrackInput& in, uint32_t first, uint32_t keys,
                      bool fresh) {
  BlockWidths w;
  w.fresh = fresh;
  w.coarsening = coarsening_of(in, first / kChainedBlockKeys);
  for (int c = 0; c < 3; ++c) {
    if (fresh) w.first[c] = signed_width(chain.velocities[first].n[c]);
    for (uint32_t k = fresh ? first + 1 : first; k < first + keys; ++k)
      w.change[c] = std::max(w.change[c], signed_width(change_at(chain, in, k, c)));
  }
  return w;
}

void write_block(quant::BitWriter& out, const Chain& chain, const RotationTrackInput& in, uint32_t first,
                 uint32_t keys, const BlockWidths& w) {
  write_widths(out, w);
  for (uint32_t k = first; k < first + keys; ++k)
    for (int c = 0; c < 3; ++c) {
      const bool absolute = k == first && w.fresh;
      write_signed(out, absolute ? chain.velocities[k].n[c] : change_at(chain, in, k, c),
                   w.width(k == first, c));
    }
}

}  // namespace

EncodedTrack encode_velocity_chained_track(const RotationTrackInput& in, std::vector<Quatd>* chain_poses) {
  const size_t n = in.frames.size();
  const FieldBits& bits = in.bits;
  const std::vector<uint32_t> anchors = choose_anchors(in);
  std::vector<uint64_t> anchor_codes(anchors.size());
  std::vector<Quatd> anchor_poses(anchors.size());
  for (size_t i = 0; i < anchors.size(); ++i) {
    anchor_codes[i] = quant::encode_smallest_three(in.samples[in.frames[anchors[i]]], bits.b[0]);
    anchor_poses[i] = quant::decode_smallest_three(anchor_codes[i], bits.b[0]);
  }
  const double step = std::ldexp(1.0, -int(bits.b[1]));
  const Chain chain = run_chain(in, anchors, anchor_poses, step);

  Layout l;
  l.records = uint32_t(n - 1);
  l.blocks = (l.records + kChainedBlockKeys - 1) / kChainedBlockKeys;
  quant::BitWriter blocks;
  std::vector<uint64_t> block_starts(l.blocks);
  size_t next_anchor = 0;
  for (uint32_t b = 0; b < l.blocks; ++b) {
    const uint32_t first = b * kChainedBlockKeys, keys = keys_in_block(l, b);
    const bool fresh = next_anchor < anchors.size() && anchors[next_anchor] == first;
    next_anchor += fresh;
    block_starts[b] = blocks.bit_size();
    write_block(blocks, chain, in, first, keys, widths_of(chain, in, first, keys, fresh));
  }
  const int offset_bits = std::bit_width(block_starts.back());

  EncodedTrack track;
  for (size_t i = 0; i < anchors.size(); ++i) {
    track.bits.write(anchor_codes[i], pose_bits(bits));
    if (offset_bits > 0) track.bits.write(block_starts[anchors[i] / kChainedBlockKeys], offset_bits);
  }
  const quant::BitReader block_reader(blocks.bytes());
  for (uint64_t at = 0; at < blocks.bit_size(); at += 32) {
    const int chunk = int(std::min<uint64_t>(32, blocks.bit_size() - at));
    track.bits.write(block_reader.read(at, chunk), chunk);
  }
  track.frames.assign(in.frames.begin(), in.frames.end());
  track.anchors = anchors;
  TrackHeader& h = track.header;
  h.kind = TrackKind::animated;
  h.bits[0] = bits.b[0];
  h.bits[1] = bits.b[1];
  h.bits[2] = uint8_t(offset_bits);
  h.key_bits = 0;  // keys have no fixed size: the blocks' widths say
  h.num_keys = uint32_t(n);
  h.num_params = 0;
  h.num_anchors = uint32_t(anchors.size());
  if (chain_poses) *chain_poses = chain.poses;
  return track;
}

namespace {

// Reads the velocities of one track key after key, from an anchor on.
class VelocityReader {
 public:
  VelocityReader(const TrackView& view, const Layout& layout, size_t anchor_index)
      : in_(view.reader()), l_(layout) {
    const uint64_t record = l_.anchors_at + uint64_t(anchor_index) * uint64_t(l_.pose_bits + l_.offset_bits);
    block_at_ = l_.blocks_at + in_.read(record + uint64_t(l_.pose_bits), l_.offset_bits);
    block_ = view.anchors[anchor_index] / kChainedBlockKeys;
    key_ = block_ * kChainedBlockKeys;
    start_block();
    if (!widths_.fresh)
      throw Error("decode: velocity-chained track: the block of anchor key " + std::to_string(key_) +
                  " does not start afresh");
  }

  uint32_t key() const { return key_; }
  // The grid step of the block of the last key next() returned.
  double step() const { return block_step(l_.step, widths_.coarsening); }

  // The velocity of key() on its block's grid (then moves to the next key).
  GridVelocity next() {
    if (key_ == block_end()) enter_next_block();
    const bool absolute = key_ == block_ * kChainedBlockKeys && widths_.fresh;
    for (int c = 0; c < 3; ++c) {
      const int width = widths_.width(absolute, c);
      const int64_t value = read_signed(in_, at_, width);
      current_.n[c] = absolute ? value : current_.n[c] + value;
      at_ += uint64_t(width);
    }
    ++key_;
    return current_;
  }

  // Moves to `key` (after the anchor, in its span), the key before which had the
  // velocity `before` (radians): whole blocks are skipped by their widths alone.
  void seek(uint32_t key, Vec3d before) {
    while (key - 1 >= block_end()) enter_next_block();
    for (int c = 0; c < 3; ++c) current_.n[c] = std::llround(before[c] / step());
    const uint32_t first = block_ * kChainedBlockKeys;
    at_ = block_at_ + uint64_t(widths_.header_bits());
    if (key > first)
      at_ += uint64_t(widths_.first_bits()) + uint64_t(key - first - 1) * widths_.change_bits();
    key_ = key;
  }

 private:
  uint32_t block_end() const { return block_ * kChainedBlockKeys + keys_in_block(l_, block_); }

  void start_block() {
    if (block_ >= l_.blocks)
      throw Error("decode: velocity-chained track: key " + std::to_string(key_) + " has no block");
    widths_ = read_widths(in_, block_at_);
    at_ = block_at_ + uint64_t(widths_.header_bits());
  }

  // A block that does not start afresh continues from the last velocity, on its own grid.
  void enter_next_block() {
    const double step_before = step();
    block_at_ += block_bits(widths_, keys_in_block(l_, block_));
    ++block_;
    start_block();
    if (!widths_.fresh) current_ = regrid(current_, step_before, step());
  }

  quant::BitReader in_;
  Layout l_;
  uint32_t block_ = 0, key_ = 0;
  uint64_t block_at_ = 0, at_ = 0;
  BlockWidths widths_;
  GridVelocity current_;
};

Quatd read_anchor_pose(const TrackView& view, const Layout& l, size_t anchor_index) {
  const uint64_t record = l.anchors_at + uint64_t(anchor_index) * uint64_t(l.pose_bits + l.offset_bits);
  return quant::decode_smallest_three(view.reader().read(record, l.pose_bits), view.header.bits[0]);
}

RotationSegment segment_from(const TrackView& view, uint32_t key, const GridVelocity& g, double step,
                             Quatd pose) {
  Vec3d vector, axis;
  double angle = 0;
  split_velocity(g, step, vector, axis, angle);
  if (!(angle <= kLargestAngle))
    throw Error("decode: velocity-chained track: key " + std::to_string(key) + " turns by " +
                std::to_string(angle) + " rad, more than half a turn");
  RotationSegment s = velocity_segment(key, view.frames[key], view.frames[key + 1], pose, axis, angle);
  s.v0 = vector;  // the grid velocity, from which the next key's change is counted
  return s;
}

}  // namespace

RotationSegment decode_velocity_chained_key(const TrackView& view, uint32_t key,
                                            const RotationSegment* previous) {
  if (view.anchors.empty() || view.anchors[0] != 0)
    throw Error("decode: a velocity_chained track must have an anchor at key 0");
  if (previous && previous->key == key) return *previous;
  const Layout l = layout_of(view.header);
  // The anchor at or before `key`.
  const auto it = std::upper_bound(view.anchors.begin(), view.anchors.end(), key) - 1;
  const size_t anchor_index = size_t(it - view.anchors.begin());
  const uint32_t anchor_key = *it;
  if (anchor_key % kChainedBlockKeys != 0)
    throw Error("decode: velocity-chained track: anchor key " + std::to_string(anchor_key) +
                " does not start a block");
  VelocityReader reader(view, l, anchor_index);
  RotationSegment segment;
  if (previous && previous->key >= anchor_key && previous->key < key) {
    // Resume from the cached segment: its pose ends where the next key starts, and
    // its grid velocity is what the next key's change is counted from.
    reader.seek(previous->key + 1, previous->v0);
    segment = *previous;
  } else {
    const GridVelocity g = reader.next();
    segment = segment_from(view, anchor_key, g, reader.step(), read_anchor_pose(view, l, anchor_index));
  }
  while (segment.key < key) {
    const uint32_t k = reader.key();
    const GridVelocity g = reader.next();
    segment = segment_from(view, k, g, reader.step(), chain_end(segment));
  }
  return segment;
}

std::string velocity_chained_problem(const TrackView& view) {
  const Layout l = layout_of(view.header);
  for (size_t i = 0; i < view.anchors.size(); ++i)
    if (view.anchors[i] % kChainedBlockKeys != 0)
      return "anchor key " + std::to_string(view.anchors[i]) + " is not the start of a block of " +
             std::to_string(kChainedBlockKeys) + " keys";
  if (view.anchors.empty() || view.anchors[0] != 0) return "no anchor at key 0";
  // Anchors must point at their blocks, and every velocity must be at most a half turn.
  uint64_t block_at = l.blocks_at;
  size_t anchor = 0;
  GridVelocity g;
  double step_before = l.step;
  const quant::BitReader in = view.reader();
  for (uint32_t b = 0; b < l.blocks; ++b) {
    const uint32_t first = b * kChainedBlockKeys, keys = keys_in_block(l, b);
    const BlockWidths w = read_widths(in, block_at);
    if (anchor < view.anchors.size() && view.anchors[anchor] == first) {
      const uint64_t record = l.anchors_at + uint64_t(anchor) * uint64_t(l.pose_bits + l.offset_bits);
      if (l.blocks_at + in.read(record + uint64_t(l.pose_bits), l.offset_bits) != block_at)
        return "anchor " + std::to_string(anchor) + " does not point at the start of its block";
      if (!w.fresh) return "the block of anchor " + std::to_string(anchor) + " does not start afresh";
      ++anchor;
    }
    const double step = block_step(l.step, w.coarsening);
    if (!w.fresh) g = regrid(g, step_before, step);
    step_before = step;
    uint64_t at = block_at + uint64_t(w.header_bits());
    for (uint32_t k = 0; k < keys; ++k) {
      const bool absolute = k == 0 && w.fresh;
      for (int c = 0; c < 3; ++c) {
        const int width = w.width(absolute, c);
        const int64_t value = read_signed(in, at, width);
        g.n[c] = absolute ? value : g.n[c] + value;
        at += uint64_t(width);
      }
      Vec3d vector, axis;
      double angle = 0;
      split_velocity(g, step, vector, axis, angle);
      if (!(angle <= kLargestAngle))
        return "key " + std::to_string(first + k) + " turns by " + std::to_string(angle) +
               " rad, more than half a turn";
    }
    block_at = at;
  }
  if (anchor != view.anchors.size()) return "anchors past the last block";
  return "";
}

}  // namespace vela::codec
