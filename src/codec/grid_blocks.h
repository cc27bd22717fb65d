// Internal: the storage the velocity-chained codec shares between its rotation and
// vector tracks. A track keeps one integer 3-vector per key but the last (a
// velocity on a grid of 2^−bits[1] rad, or a displacement on one of 2^(8 − bits[1])
// units), in blocks of
// kChainedBlockKeys keys; every value is stored as the change from the key before
// (a block that starts at an anchor stores its first value as is), each component
// in the fewest bits that hold the block's changes. A block may use a grid 2^c
// times coarser than the track's. Anchors (key 0, then block starts) store what
// the codec needs to start there (a pose, a position) and their block's offset.
//
// Track layout (after bit_offset):
//   anchors: num_anchors × [anchor value] [block offset: bits[2]]
//   blocks:  [fresh: 1] [coarsening c: 2] [change widths x y z: 3 × 5]
//            fresh: [first widths x y z: 3 × 5] [first value] [(keys − 1) × 3 changes]
//            other: [keys × 3 changes], the first from the previous block's last value
//            (fields in offset binary: value + 2^(width − 1); width 0 is 0)
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "codec/codecs.h"
#include "vela/math.h"
#include "vela/quantize.h"

namespace vela::codec::grid {

struct Vector {
  int64_t n[3] = {0, 0, 0};
};

// What a grid vector stands for: N · step, per component (as every decoder computes it).
inline Vec3d scaled(const Vector& g, double step) {
  return {double(g.n[0]) * step, double(g.n[1]) * step, double(g.n[2]) * step};
}

// The grid step of a block: the track's, doubled `coarsening` times (in [0, 3]).
// (Inline: a chained crossing asks for it.)
inline double block_step(double track_step, int coarsening) { return track_step * double(1 << coarsening); }

// Where the parts of one track are, from its header.
struct Layout {
  uint32_t records = 0;  // num_keys − 1
  uint32_t blocks = 0;
  int value_bits = 0;   // of an anchor's value
  int offset_bits = 0;  // of an anchor's block offset
  double step = 0;      // the track's grid
  uint64_t anchors_at = 0;
  uint64_t blocks_at = 0;

  uint32_t keys_in_block(uint32_t block) const;
  uint64_t anchor_at(size_t anchor) const {
    return anchors_at + uint64_t(anchor) * (value_bits + offset_bits);
  }
};
// A rotation's anchor value is its pose (smallest three: 2 + 3·bits[0] bits) and its
// grid 2^−bits[1] rad; a translation's or scale's anchor value is its position (3
// grid coordinates of bits[0] bits) and its grid 2^(8 − bits[1]) units.
Layout rotation_layout(const TrackHeader& h);
Layout vector_layout(const TrackHeader& h);

// Anchor keys: 0, then block starts at least every `every_keys` keys (rounded up to
// blocks) and every `every_frames` frames.
std::vector<uint32_t> choose_anchors(std::span<const uint32_t> frames, uint32_t every_keys,
                                     double every_frames);

// The anchor at or before `key` (its index in view.anchors); throws if key 0 has
// none. (A Reader built at an anchor checks that it starts a block.)
size_t anchor_before(const TrackView& view, uint32_t key);

// The coarsening of `block` (0 where the list is short).
uint8_t coarsening_of(std::span<const uint8_t> coarsening, uint32_t block);

// Writes `values` (on their blocks' grids) as blocks; returns each block's offset
// from the first block.
std::vector<uint64_t> write_blocks(quant::BitWriter& out, std::span<const Vector> values,
                                   std::span<const uint8_t> coarsening, std::span<const uint32_t> anchors,
                                   double track_step);

// The bits of a track laid out as `l` in `payload` (anchors and blocks), or
// kInvalidTrackBits if its blocks do not fit.
uint64_t track_bits(const Layout& l, std::span<const uint8_t> payload);

// An animated track from its parts: each anchor's value (written by
// `write_anchor_value(out, anchor index)`) and its block's offset, then the blocks
// (`starts` as write_blocks returned them). Sets the header: bits[0], bits[1] as
// given, bits[2] the offset width, no fixed key size, no params.
EncodedTrack assemble_track(std::span<const uint32_t> frames, std::span<const uint32_t> anchors,
                            const std::function<void(quant::BitWriter&, size_t)>& write_anchor_value,
                            const quant::BitWriter& blocks, std::span<const uint64_t> starts, uint8_t bits0,
                            uint8_t bits1);

// A block's header.
struct BlockWidths {
  bool fresh = true;       // starts afresh: its first value is stored as is
  uint8_t coarsening = 0;  // its grid step is the track's · 2^coarsening
  uint8_t first[3] = {0, 0, 0};
  uint8_t change[3] = {0, 0, 0};
  int first_bits() const { return fresh ? first[0] + first[1] + first[2] : change_bits(); }
  int change_bits() const { return change[0] + change[1] + change[2]; }
  int header_bits() const;
  int width(bool first_key, int c) const { return first_key && fresh ? first[c] : change[c]; }
};

// Reads one track's values key after key, from an anchor on.
class Reader {
 public:
  Reader(const TrackView& view, const Layout& layout, size_t anchor_index);
  // From the start of `block`, at payload bit `block_at` (where a previous decode found it).
  Reader(const TrackView& view, const Layout& layout, uint32_t block, uint64_t block_at);
  uint32_t key() const { return key_; }
  // Where the block of the last value next() returned starts.
  uint64_t block_at() const { return block_at_; }
  // The grid step of the block of the last value next() returned.
  double step() const { return step_; }
  // The value of key() on its block's grid (then moves to the next key).
  Vector next();
  // Moves to `key` (after the anchor, in its span), the key before which had the
  // value `before` (grid step × integer): whole blocks are skipped by their widths.
  void seek(uint32_t key, const double (&before)[3]);

 private:
  // How to take a key's three fields (in offset binary) out of one read of `total`
  // bits: field c is (bits >> shift[c]) & mask[c], less bias[c].
  struct Fields {
    int total = 0;
    int widths[3] = {0, 0, 0};
    uint8_t shift[3] = {0, 0, 0};
    uint64_t mask[3] = {0, 0, 0};
    int64_t bias[3] = {0, 0, 0};
  };
  // Sets every member of `f` for a key of a block of widths `w` (its first key or
  // the others).
  static void set_fields(Fields& f, const BlockWidths& w, bool first_key);
  Vector next_wide(const Fields& f, bool absolute);  // fields of more than 56 bits

  uint32_t block_end() const;
  void start_block();
  void enter_next_block();

  quant::BitReader in_;
  Layout l_;
  uint32_t block_ = 0, key_ = 0;
  uint32_t block_first_ = 0, block_end_ = 0;  // the block's keys: [block_first_, block_end_)
  uint64_t block_at_ = 0, at_ = 0;
  BlockWidths widths_;
  double step_ = 0;                      // block_step(l_.step, widths_.coarsening)
  Fields first_fields_, change_fields_;  // of the block's first key and of the others
  Vector current_;
};

// Inline: the key decoders call it once per key.
inline Vector Reader::next() {
  if (key_ == block_end_) enter_next_block();
  const bool first = key_ == block_first_;
  const bool absolute = first && widths_.fresh;
  const Fields& f = first ? first_fields_ : change_fields_;
  if (f.total > 56) [[unlikely]]
    return next_wide(f, absolute);
  const uint64_t packed = in_.read_unmasked(at_, f.total);  // the three fields at once
  int64_t values[3];
  for (int c = 0; c < 3; ++c) values[c] = int64_t((packed >> f.shift[c]) & f.mask[c]) - f.bias[c];
  for (int c = 0; c < 3; ++c) current_.n[c] = absolute ? values[c] : current_.n[c] + values[c];
  at_ += uint64_t(f.total);
  ++key_;
  return current_;
}

// Whether `s` is one of this track's segments (its frames are the track's): only
// such a cached segment is resumed from (a blank or foreign one is ignored).
template <class Segment>
bool is_track_segment(const TrackView& view, const Segment& s) {
  return size_t(s.key) + 1 < view.frames.size() && s.frame0 == view.frames[s.key] &&
         s.frame1 == view.frames[s.key + 1];
}

// Walks every value of a track: anchors must sit at block starts, point at their
// blocks, and those blocks be fresh; `visit(key, value, step)` may return a problem.
// Returns "" or what is wrong.
std::string check_track(const TrackView& view, const Layout& l,
                        const std::function<std::string(uint32_t, const Vector&, double)>& visit);

}  // namespace vela::codec::grid
