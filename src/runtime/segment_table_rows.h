// Internal: what a SegmentTable holds, as a Context copies it into its lanes.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <tuple>
#include <type_traits>
#include <vector>

#include "runtime/context_state.h"
#include "vela/segment_table.h"

namespace vela {
namespace runtime {

// The rotation streams of a Context in one order (RotationStore: a0–3 b0–3 c0–2
// d0–2 rate) and the vector ones (VectorStore: value0–2 velocity0–2), so that a
// row's slot can name the stream it goes to. (The frames come from the track.)
inline constexpr size_t kRotationLaneStreams = 15;
inline constexpr size_t kVectorLaneStreams = 6;
enum RotationSlot : uint8_t { kSlotA = 0, kSlotB = 4, kSlotC = 8, kSlotD = 11, kSlotRate = 14 };

// Where a Store keeps each stream's pointer, in that order (the one list of it) …
inline std::array<float**, kRotationLaneStreams> lane_stream_slots(RotationStore& r) {
  return {&r.a[0], &r.a[1], &r.a[2], &r.a[3], &r.b[0], &r.b[1], &r.b[2], &r.b[3],
          &r.c[0], &r.c[1], &r.c[2], &r.d[0], &r.d[1], &r.d[2], &r.rate};
}
inline std::array<float**, kVectorLaneStreams> lane_stream_slots(VectorStore& v) {
  return {&v.value[0], &v.value[1], &v.value[2], &v.velocity[0], &v.velocity[1], &v.velocity[2]};
}
// … and the streams themselves.
template <class Store>
auto lane_streams(const Store& store) {
  Store copy = store;
  const auto slots = lane_stream_slots(copy);
  std::array<float*, std::tuple_size_v<std::remove_const_t<decltype(slots)>>> streams;
  for (size_t k = 0; k < slots.size(); ++k) streams[k] = *slots[k];
  return streams;
}

// One channel (rotations, translations or scales) of a clip: each track's segments,
// one row each. A row is `slots.size()` floats, the lane values of the streams
// `slots` names (those the table's decoder variant reads), then its segment's frames
// (frames(): its track's key frames key and key + 1, or 0 and never for a constant or
// bind track), as the bits of two more floats: one read brings a row and its frames.
//
// The rows are laid out in the order forward playback enters them: first every
// track's first segment (row j: joint j's), then the segments entered at each key
// frame after 0, frame after frame, joint after joint (step_frames), so that stepping
// from one key frame to the next reads the rows and their joints as streams,
// with no key looked up, and the rows a frame needs lie near each other.
//
// An animated track with a key every few frames also has the row of each frame it can
// be sampled at (0 … the clip's samples − 2: runtime/frame_position.h), frame after
// frame (all such tracks' rows of a frame side by side, so that a jump to a frame reads
// a few cache lines, not one per track), so that finding a segment is one load, not a
// search. One with sparser keys (whose frames would outnumber its segments
// kMaxFramesPerRow times) has, instead, the key at every 2^cell_shift-th frame, at most
// one per segment, so that the table's memory stays proportional to the clip's keys: a
// frame's key is searched between those of its cell's ends, among the few keys there,
// and key_rows gives its row (as for a track of one segment).
struct TableChannel {
  static constexpr uint32_t kSearch = UINT32_MAX;  // search the track's frames
  static constexpr uint32_t kMaxFramesPerRow = 4;
  static constexpr uint32_t kOneCell = 31;  // cell_shift of a track of one segment: key 0
  struct Track {
    uint32_t first_key = kSearch;      // not dense: its rows by key start here in key_rows
    uint32_t column = kSearch;         // its column in rows_by_frame (or searched)
    uint32_t first_cell = 0;           // searched: its keys by cell start here in cell_keys
    uint32_t cell_shift = kOneCell;    // searched: cell c holds frames [c, c + 1) · 2^cell_shift
    std::span<const uint32_t> frames;  // its key frames (constant and bind tracks: kOneSegment)
  };
  // The frames of a constant or bind track's one segment, as its lane holds them: 0 and
  // never (kNeverFrame). (An animated track's frames are below 2^24: a lane holds
  // them as they are.)
  static constexpr uint32_t kOneSegment[2] = {0, uint32_t(kNeverFrame)};
  struct Frames {
    int32_t frame0 = 0, frame1 = 0;  // where a row's segment begins and ends
  };
  static constexpr size_t kFrameFloats = 2;  // a row's Frames, after its values
  // Playing forward onto or a few frames past the frame where a Context's window of
  // fresh frames ends (the next frame where some segment begins), the stale lanes are
  // exactly the tracks with a segment begun from that frame to the one played. step_frames lists
  // the frames after 0 where some segment begins (a track's last key begins none), in
  // increasing order, each with the segments begun there: step rows [first, the next
  // entry's first); an end entry at the clip's last frame (where every animated
  // track's last segment ends: SegmentTable checks the key frames) follows. Step row k is row
  // first_step_row() + k, of joint step_joints[k].
  struct StepFrame {
    int32_t frame = 0;
    uint32_t first = 0;  // the first step row begun there
  };
  std::vector<uint8_t> slots;           // the stream of each value of a row
  std::vector<float> values;            // the rows, stride() floats each
  std::vector<uint32_t> key_rows;       // the rows of the tracks not dense, key after key
  std::vector<uint32_t> rows_by_frame;  // dense tracks': [frame · columns + column], the row holding frame
  uint32_t columns = 0;                 // tracks with rows by frame
  std::vector<uint32_t> cell_keys;  // searched tracks': the key holding each cell's first frame, and an end
  std::vector<Track> tracks;        // one per joint
  std::vector<StepFrame> step_frames;  // (empty if no segment begins after frame 0)
  std::vector<uint32_t> step_joints;
  size_t width() const { return slots.size(); }                  // values a row holds
  size_t stride() const { return slots.size() + kFrameFloats; }  // floats a row takes
  size_t rows() const { return values.size() / stride(); }
  // Rows before the step rows: one per track, its first segment.
  size_t first_step_row() const { return tracks.size(); }
  // The row of track t's segment holding `frame` (at most the clip's samples − 2).
  uint32_t row_at(const Track& t, uint32_t frame) const {
    if (t.column != kSearch) return rows_by_frame[size_t(frame) * columns + t.column];
    return key_rows[size_t(t.first_key) + (t.cell_shift == kOneCell ? 0 : searched_key(t, frame))];
  }
  // The last key at or before `frame` from its cell's first key to the next cell's.
  uint32_t searched_key(const Track& t, uint32_t frame) const {
    const uint32_t* cell = cell_keys.data() + t.first_cell + (frame >> t.cell_shift);
    const uint32_t* after_first = t.frames.data() + cell[0] + 1;  // the keys after the cell's first key …
    const uint32_t* after_last = t.frames.data() + cell[1] + 1;   // … to the next cell's first key, with it
    const uint32_t* past = std::upper_bound(after_first, after_last, frame);
    return uint32_t(past - t.frames.data()) - 1;
  }
  // The entry of step_frames at `frame` (or the first after it; the end entry if none).
  uint32_t step_frame_index(int32_t frame) const {
    const auto it = std::lower_bound(step_frames.begin(), step_frames.end(), frame,
                                     [](const StepFrame& k, int32_t f) { return k.frame < f; });
    return uint32_t(it - step_frames.begin());
  }
  const float* row(size_t index) const { return values.data() + index * stride(); }
  // The frames after the `width` values of a row.
  static Frames frames_after(const float* row, size_t width) {
    return {std::bit_cast<int32_t>(row[width]), std::bit_cast<int32_t>(row[width + 1])};
  }
  Frames frames(size_t index) const { return frames_after(row(index), width()); }
  // The row of track t's segment `key` (below its key count − 1).
  uint32_t row_of_key(const Track& t, uint32_t key) const {
    return t.column != kSearch ? row_at(t, t.frames[key]) : key_rows[size_t(t.first_key) + key];
  }
};

}  // namespace runtime

struct SegmentTable::Rows {
  const CompressedClip* clip = nullptr;
  Variant variant = Variant::slerp180_poly7;
  runtime::TableChannel rotation, translation, scale;
};

}  // namespace vela
