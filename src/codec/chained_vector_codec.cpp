// Translations and scales of the velocity-chained codec: a key's value is where the
// previous segment's displacement ends, as a key's pose is for rotations. The
// displacement of each segment is a point of a grid of step 2^(8 − bits[1]) units
// (a block may use a coarser one), fitted from the decoded value to the source at
// the next key, so rounding does not accumulate; the runtime lerps from a key's value
// by its displacement. Displacements of captured motion change slowly, so most keys
// cost a few bits (grid_blocks.h). An anchor stores its key's value on the grid, in
// bits[0] bits per coordinate.
#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "codec/chain_cursors.h"
#include "codec/codecs.h"
#include "codec/grid_blocks.h"
#include "vela/error.h"

namespace vela::codec {
namespace {

using grid::Vector;

// Grid coordinates stay below 2^28 in magnitude, so changes fit the 31-bit widths.
constexpr double kLargestCoordinate = double(1 << 28);

double grid_step(int bits) { return std::ldexp(1.0, 8 - bits); }

// The finest grid at most `bits` on which every value of the track fits.
int fitting_grid(const VectorTrackInput& in, int bits) {
  double largest = 0;
  for (const uint32_t f : in.frames)
    for (int c = 0; c < 3; ++c) largest = std::max(largest, std::fabs(in.samples[f][c]));
  // Displacements are at most twice the largest value, and a coarser block's grid at most 8 times coarser.
  while (bits > 0 && 2 * largest / grid_step(bits) >= kLargestCoordinate) --bits;
  if (2 * largest / grid_step(bits) >= kLargestCoordinate)
    throw Error("encode: vector values up to " + std::to_string(largest) + " are too large for the grid");
  return bits;
}

int signed_bits(int64_t x) {
  if (x == 0) return 0;
  return std::bit_width(x < 0 ? uint64_t(-(x + 1)) : uint64_t(x)) + 1;
}

}  // namespace

EncodedTrack encode_chained_vector_track(const VectorTrackInput& in) {
  const size_t n = in.frames.size();
  const int bits = fitting_grid(in, in.bits.b[1]);
  const double step = grid_step(bits);
  const std::vector<uint32_t> anchors = grid::choose_anchors(in.frames, in.anchor_keys, in.anchor_frames);
  std::vector<Vector> anchor_values(anchors.size());
  std::vector<Vector> displacements(n - 1);
  Vec3d value;
  size_t next_anchor = 0;
  for (uint32_t k = 0; k + 1 < n; ++k) {
    if (next_anchor < anchors.size() && anchors[next_anchor] == k) {
      Vector& a = anchor_values[next_anchor++];
      for (int c = 0; c < 3; ++c) {
        a.n[c] = std::llround(in.samples[in.frames[k]][c] / step);
        value[c] = double(a.n[c]) * step;
      }
    }
    const double block =
        grid::block_step(step, grid::coarsening_of(in.block_coarsening, k / kChainedBlockKeys));
    for (int c = 0; c < 3; ++c) {
      displacements[k].n[c] = std::llround((in.samples[in.frames[k + 1]][c] - value[c]) / block);
      value[c] += double(displacements[k].n[c]) * block;
    }
  }
  quant::BitWriter blocks;
  const std::vector<uint64_t> starts =
      grid::write_blocks(blocks, displacements, in.block_coarsening, anchors, step);
  int value_bits = 0;
  for (const Vector& a : anchor_values)
    for (int c = 0; c < 3; ++c) value_bits = std::max(value_bits, signed_bits(a.n[c]));

  const auto write_position = [&](quant::BitWriter& out, size_t i) {
    for (int c = 0; c < 3; ++c)
      if (value_bits > 0)
        out.write(uint64_t(anchor_values[i].n[c] + (int64_t(1) << (value_bits - 1))), value_bits);
  };
  return grid::assemble_track(in.frames, anchors, write_position, blocks, starts, uint8_t(value_bits),
                              uint8_t(bits));
}

namespace {

Vec3d read_anchor_value(const TrackView& view, const grid::Layout& l, size_t anchor_index) {
  const quant::BitReader in = view.reader();
  const int bits = view.header.bits[0];
  Vec3d v;
  for (int c = 0; c < 3; ++c) {
    const int64_t n = bits == 0 ? 0
                                : int64_t(in.read(l.anchor_at(anchor_index) + uint64_t(c * bits), bits)) -
                                      (int64_t(1) << (bits - 1));
    v[c] = double(n) * l.step;
  }
  return v;
}

// Puts `cursor` at the anchor `anchor_index` (built in place, as for rotations).
void start_at_anchor(const TrackView& view, size_t anchor_index, std::optional<VectorChainCursor>& cursor) {
  const grid::Layout l = grid::vector_layout(view.header);
  VectorChainCursor& c = cursor.emplace(view, l, anchor_index);
  c.key = view.anchors[anchor_index];
  c.next_anchor = anchor_index + 1;
  c.value = read_anchor_value(view, l, anchor_index);
  const Vector g = c.reader.next();
  c.displacement = grid::scaled(g, c.reader.step());
}

// The next key inside an anchor's span: its value is where the key before ends.
void step(VectorChainCursor& c) {
  c.value = c.value + c.displacement;
  ++c.key;
  const Vector g = c.reader.next();
  c.displacement = grid::scaled(g, c.reader.step());
}

// A cursor at the key of `s`, a decoded segment of this track (its block known).
void emplace_at_segment(const TrackView& view, const VectorSegment& s, size_t next_anchor,
                        std::optional<VectorChainCursor>& cursor) {
  VectorChainCursor& c = emplace_cursor_at(view, grid::vector_layout(view.header), s.key, s.block_bit - 1,
                                           s.displacement, next_anchor, cursor);
  c.value = s.value;
  c.displacement = s.displacement;
}

}  // namespace

VectorSegment chained_vector_segment(const TrackView& view, uint32_t key,
                                     std::optional<VectorChainCursor>& cursor) {
  walk_to(
      view, key, cursor, [&](size_t anchor) { start_at_anchor(view, anchor, cursor); }, step);
  const VectorChainCursor& c = *cursor;
  VectorSegment s;
  s.key = key;
  s.frame0 = view.frames[key];
  s.frame1 = view.frames[key + 1];
  s.value = c.value;
  s.displacement = c.displacement;
  s.block_bit = c.reader.block_at() + 1;
  s.velocity = s.displacement * (1.0 / double(s.frame1 - s.frame0));
  return s;
}

VectorSegment decode_chained_vector_key(const TrackView& view, uint32_t key, const VectorSegment* previous) {
  if (previous && grid::is_track_segment(view, *previous) && previous->key == key) return *previous;
  std::optional<VectorChainCursor> cursor;
  if (const std::optional<size_t> next_anchor = resumable(view, previous, key))
    emplace_at_segment(view, *previous, *next_anchor, cursor);
  return chained_vector_segment(view, key, cursor);
}

std::string chained_vector_problem(const TrackView& view) {
  return grid::check_track(view, grid::vector_layout(view.header), [](uint32_t key, const Vector& g, double) {
    for (const int64_t n : g.n)
      if (std::fabs(double(n)) >= 8 * kLargestCoordinate)
        return "key " + std::to_string(key) + " moves by " + std::to_string(double(n)) + " grid steps";
    return std::string();
  });
}

}  // namespace vela::codec
