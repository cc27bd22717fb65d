#include "codec/grid_blocks.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "vela/error.h"

namespace vela::codec::grid {
namespace {

constexpr int kWidthBits = 5;
constexpr int kCoarseningBits = 2;
// A header: the fresh flag, the coarsening, the change widths; a fresh block adds
// the widths of its first value.
constexpr int kHeaderBits = 1 + kCoarseningBits + 3 * kWidthBits;
constexpr int kFreshHeaderBits = kHeaderBits + 3 * kWidthBits;

uint64_t block_bits(const BlockWidths& w, uint32_t keys) {
  return uint64_t(w.header_bits()) + uint64_t(w.first_bits()) +
         uint64_t(keys - 1) * uint64_t(w.change_bits());
}

// The flag is read first: a short last block need not hold a fresh header's bits.
// Both reads come before `w` is written (a read that throws leaves it as it was).
// (Into `w` member by member: a BlockWidths returned by value was assembled in
// single-byte stores and read back in one 8-byte load that waited for them, on the
// path of every block a decoder enters.)
void read_widths(const quant::BitReader& in, uint64_t at, BlockWidths& w) {
  const uint64_t flags = in.read(at, 1 + kCoarseningBits);  // fresh, then the coarsening
  const bool fresh = (flags & 1) != 0;
  const uint64_t packed = in.read(at + 1 + kCoarseningBits, (fresh ? 6 : 3) * kWidthBits);
  w.fresh = fresh;
  w.coarsening = uint8_t(flags >> 1);
  for (int c = 0; c < 3; ++c) {
    w.change[c] = uint8_t((packed >> (kWidthBits * c)) & 31);
    w.first[c] = fresh ? uint8_t((packed >> (kWidthBits * (3 + c))) & 31) : 0;
  }
}

BlockWidths read_widths(const quant::BitReader& in, uint64_t at) {
  BlockWidths w;
  read_widths(in, at, w);
  return w;
}

void write_widths(quant::BitWriter& out, const BlockWidths& w) {
  for (int c = 0; c < 3; ++c)
    if (w.first[c] > 31 || w.change[c] > 31)
      throw Error("encode: internal error: a velocity-chained field needs more than 31 bits");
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

// `g` moved from a grid of step `from` to one of step `to` (the nearest point; the
// steps are powers of two apart, so this is exact arithmetic on every decoder).
Vector regrid(Vector g, double from, double to) {
  if (from == to) return g;
  for (int64_t& n : g.n) n = std::llround(double(n) * from / to);
  return g;
}

// The change of key k's value from the key before, on key k's grid (from zero for key 0).
int64_t change_at(std::span<const Vector> values, std::span<const uint8_t> coarsening, double track_step,
                  uint32_t k, int c) {
  if (k == 0) return values[0].n[c];
  const double from = block_step(track_step, coarsening_of(coarsening, (k - 1) / kChainedBlockKeys));
  const double to = block_step(track_step, coarsening_of(coarsening, k / kChainedBlockKeys));
  return values[k].n[c] - regrid(values[k - 1], from, to).n[c];
}

}  // namespace

int BlockWidths::header_bits() const { return fresh ? kFreshHeaderBits : kHeaderBits; }

uint32_t Layout::keys_in_block(uint32_t block) const {
  return std::min(kChainedBlockKeys, records - block * kChainedBlockKeys);
}

namespace {

Layout layout_of(const TrackHeader& h, int anchor_value_bits, int step_exponent) {
  Layout l;
  l.records = h.num_keys > 0 ? h.num_keys - 1 : 0;
  l.blocks = (l.records + kChainedBlockKeys - 1) / kChainedBlockKeys;
  l.value_bits = anchor_value_bits;
  l.offset_bits = h.bits[2];
  l.step = std::bit_cast<double>(uint64_t(1023 + step_exponent) << 52);  // 2^e, exactly (|e| < 1000)
  l.anchors_at = h.bit_offset;
  l.blocks_at = l.anchor_at(h.num_anchors);
  return l;
}

}  // namespace

Layout rotation_layout(const TrackHeader& h) { return layout_of(h, 2 + 3 * h.bits[0], -int(h.bits[1])); }
Layout vector_layout(const TrackHeader& h) { return layout_of(h, 3 * h.bits[0], 8 - int(h.bits[1])); }

std::vector<uint32_t> choose_anchors(std::span<const uint32_t> frames, uint32_t every_keys,
                                     double every_frames) {
  const uint32_t every =
      std::max<uint32_t>(1, (every_keys + kChainedBlockKeys - 1) / kChainedBlockKeys) * kChainedBlockKeys;
  std::vector<uint32_t> anchors = {0};
  for (uint32_t k = kChainedBlockKeys; k + 1 < uint32_t(frames.size()); k += kChainedBlockKeys) {
    const uint32_t last = anchors.back();
    if (k - last >= every || double(frames[k] - frames[last]) >= every_frames) anchors.push_back(k);
  }
  return anchors;
}

uint8_t coarsening_of(std::span<const uint8_t> coarsening, uint32_t block) {
  return block < coarsening.size() ? std::min(coarsening[block], kMaxBlockCoarsening) : 0;
}

std::vector<uint64_t> write_blocks(quant::BitWriter& out, std::span<const Vector> values,
                                   std::span<const uint8_t> coarsening, std::span<const uint32_t> anchors,
                                   double track_step) {
  const uint32_t records = uint32_t(values.size());
  const uint32_t blocks = (records + kChainedBlockKeys - 1) / kChainedBlockKeys;
  std::vector<uint64_t> starts(blocks);
  const uint64_t base = out.bit_size();
  size_t next_anchor = 0;
  for (uint32_t b = 0; b < blocks; ++b) {
    const uint32_t first = b * kChainedBlockKeys;
    const uint32_t end = std::min(records, first + kChainedBlockKeys);
    BlockWidths w;
    w.fresh = next_anchor < anchors.size() && anchors[next_anchor] == first;
    next_anchor += w.fresh;
    w.coarsening = coarsening_of(coarsening, b);
    for (int c = 0; c < 3; ++c) {
      if (w.fresh) w.first[c] = signed_width(values[first].n[c]);
      for (uint32_t k = w.fresh ? first + 1 : first; k < end; ++k)
        w.change[c] = std::max(w.change[c], signed_width(change_at(values, coarsening, track_step, k, c)));
    }
    starts[b] = out.bit_size() - base;
    write_widths(out, w);
    for (uint32_t k = first; k < end; ++k)
      for (int c = 0; c < 3; ++c) {
        const bool absolute = k == first && w.fresh;
        write_signed(out, absolute ? values[k].n[c] : change_at(values, coarsening, track_step, k, c),
                     w.width(k == first, c));
      }
  }
  return starts;
}

uint64_t track_bits(const Layout& l, std::span<const uint8_t> payload) {
  const uint64_t size = uint64_t(payload.size()) * 8;
  if (l.blocks_at > size) return kInvalidTrackBits;
  const quant::BitReader in(payload);
  uint64_t at = l.blocks_at;
  for (uint32_t b = 0; b < l.blocks; ++b) {
    if (size - at < 1 || size - at < uint64_t(in.read(at, 1) ? kFreshHeaderBits : kHeaderBits))
      return kInvalidTrackBits;
    const uint64_t bits = block_bits(read_widths(in, at), l.keys_in_block(b));
    if (bits > size - at) return kInvalidTrackBits;
    at += bits;
  }
  return at - l.anchors_at;
}

EncodedTrack assemble_track(std::span<const uint32_t> frames, std::span<const uint32_t> anchors,
                            const std::function<void(quant::BitWriter&, size_t)>& write_anchor_value,
                            const quant::BitWriter& blocks, std::span<const uint64_t> starts, uint8_t bits0,
                            uint8_t bits1) {
  const int offset_bits = std::bit_width(starts.back());
  EncodedTrack track;
  for (size_t i = 0; i < anchors.size(); ++i) {
    write_anchor_value(track.bits, i);
    if (offset_bits > 0) track.bits.write(starts[anchors[i] / kChainedBlockKeys], offset_bits);
  }
  const quant::BitReader reader(blocks.bytes());
  for (uint64_t at = 0; at < blocks.bit_size(); at += 32) {
    const int chunk = int(std::min<uint64_t>(32, blocks.bit_size() - at));
    track.bits.write(reader.read(at, chunk), chunk);
  }
  track.frames.assign(frames.begin(), frames.end());
  track.anchors.assign(anchors.begin(), anchors.end());
  TrackHeader& h = track.header;
  h.kind = TrackKind::animated;
  h.bits[0] = bits0;
  h.bits[1] = bits1;
  h.bits[2] = uint8_t(offset_bits);
  h.key_bits = 0;  // keys have no fixed size: the blocks' widths say
  h.num_keys = uint32_t(frames.size());
  h.num_params = 0;
  h.num_anchors = uint32_t(anchors.size());
  return track;
}

size_t anchor_before(const TrackView& view, uint32_t key) {
  if (view.anchors.empty() || view.anchors[0] != 0)
    throw Error("decode: a velocity_chained track must have an anchor at key 0");
  const auto it = std::upper_bound(view.anchors.begin(), view.anchors.end(), key) - 1;
  return size_t(it - view.anchors.begin());
}

Reader::Reader(const TrackView& view, const Layout& layout, size_t anchor_index)
    : in_(view.reader()), l_(layout) {
  if (view.anchors[anchor_index] % kChainedBlockKeys != 0)
    throw Error("decode: velocity-chained track: anchor key " + std::to_string(view.anchors[anchor_index]) +
                " does not start a block");
  block_at_ = l_.blocks_at + in_.read(l_.anchor_at(anchor_index) + uint64_t(l_.value_bits), l_.offset_bits);
  block_ = view.anchors[anchor_index] / kChainedBlockKeys;
  key_ = block_ * kChainedBlockKeys;
  start_block();
  if (!widths_.fresh)
    throw Error("decode: velocity-chained track: the block of anchor key " + std::to_string(key_) +
                " does not start afresh");
}

Reader::Reader(const TrackView& view, const Layout& layout, uint32_t block, uint64_t block_at)
    : in_(view.reader()), l_(layout), block_(block), key_(block * kChainedBlockKeys), block_at_(block_at) {
  start_block();
}

// (Member by member into the reader's own: a Fields returned by value was built on
// the stack in narrow stores and copied in by 16-byte loads, each waiting for those
// stores to reach the cache, for both of a block's Fields.)
void Reader::set_fields(Fields& f, const BlockWidths& w, bool first_key) {
  int shift = 0;
  for (int c = 0; c < 3; ++c) {
    const int width = w.width(first_key, c);
    f.widths[c] = width;
    f.shift[c] = uint8_t(shift);
    // (Widths are at most 31: both are 0 for width 0 without a branch.)
    f.mask[c] = (uint64_t(1) << width) - 1;
    f.bias[c] = int64_t((uint64_t(1) << width) >> 1);
    shift += width;
  }
  f.total = shift;
}

Vector Reader::next_wide(const Fields& f, bool absolute) {
  uint64_t at = at_;
  for (int c = 0; c < 3; ++c) {
    const int64_t value = read_signed(in_, at, f.widths[c]);
    current_.n[c] = absolute ? value : current_.n[c] + value;
    at += uint64_t(f.widths[c]);
  }
  at_ = at;
  ++key_;
  return current_;
}

void Reader::seek(uint32_t key, const double (&before)[3]) {
  while (key - 1 >= block_end()) enter_next_block();
  // `before` is a grid point of this block: the quotient is an exact integer.
  for (int c = 0; c < 3; ++c) current_.n[c] = int64_t(before[c] / step());
  const uint32_t first = block_ * kChainedBlockKeys;
  at_ = block_at_ + uint64_t(widths_.header_bits());
  if (key > first) at_ += uint64_t(widths_.first_bits()) + uint64_t(key - first - 1) * widths_.change_bits();
  key_ = key;
}

uint32_t Reader::block_end() const { return block_ * kChainedBlockKeys + l_.keys_in_block(block_); }

void Reader::start_block() {
  if (block_ >= l_.blocks)
    throw Error("decode: velocity-chained track: key " + std::to_string(key_) + " has no block");
  read_widths(in_, block_at_, widths_);
  step_ = block_step(l_.step, widths_.coarsening);
  at_ = block_at_ + uint64_t(widths_.header_bits());
  block_first_ = block_ * kChainedBlockKeys;
  block_end_ = block_end();
  set_fields(first_fields_, widths_, true);
  set_fields(change_fields_, widths_, false);
}

// A block that does not start afresh continues from the last value, on its own grid.
void Reader::enter_next_block() {
  const double step_before = step();
  block_at_ += block_bits(widths_, l_.keys_in_block(block_));
  ++block_;
  start_block();
  if (!widths_.fresh) current_ = regrid(current_, step_before, step());
}

std::string check_track(const TrackView& view, const Layout& l,
                        const std::function<std::string(uint32_t, const Vector&, double)>& visit) {
  for (const uint32_t a : view.anchors)
    if (a % kChainedBlockKeys != 0)
      return "anchor key " + std::to_string(a) + " is not the start of a block of " +
             std::to_string(kChainedBlockKeys) + " keys";
  if (view.anchors.empty() || view.anchors[0] != 0) return "no anchor at key 0";
  const quant::BitReader in = view.reader();
  uint64_t block_at = l.blocks_at;
  size_t anchor = 0;
  Vector g;
  double step_before = l.step;
  for (uint32_t b = 0; b < l.blocks; ++b) {
    const uint32_t first = b * kChainedBlockKeys;
    const BlockWidths w = read_widths(in, block_at);
    if (anchor < view.anchors.size() && view.anchors[anchor] == first) {
      if (l.blocks_at + in.read(l.anchor_at(anchor) + uint64_t(l.value_bits), l.offset_bits) != block_at)
        return "anchor " + std::to_string(anchor) + " does not point at the start of its block";
      if (!w.fresh) return "the block of anchor " + std::to_string(anchor) + " does not start afresh";
      ++anchor;
    }
    const double step = block_step(l.step, w.coarsening);
    if (!w.fresh) g = regrid(g, step_before, step);
    step_before = step;
    uint64_t at = block_at + uint64_t(w.header_bits());
    for (uint32_t k = 0; k < l.keys_in_block(b); ++k) {
      const bool absolute = k == 0 && w.fresh;
      for (int c = 0; c < 3; ++c) {
        const int width = w.width(absolute, c);
        const int64_t value = read_signed(in, at, width);
        g.n[c] = absolute ? value : g.n[c] + value;
        at += uint64_t(width);
      }
      const std::string problem = visit(first + k, g, step);
      if (!problem.empty()) return problem;
    }
    block_at = at;
  }
  if (anchor != view.anchors.size()) return "anchors past the last block";
  return "";
}

}  // namespace vela::codec::grid

namespace vela::codec {

uint64_t velocity_chained_track_bits(const TrackHeader& h, std::span<const uint8_t> payload, bool rotation) {
  return grid::track_bits(rotation ? grid::rotation_layout(h) : grid::vector_layout(h), payload);
}

}  // namespace vela::codec
