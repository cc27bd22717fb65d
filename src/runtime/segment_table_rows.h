// Internal: what a SegmentTable holds, as a Context copies it into its lanes.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/track_view.h"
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

inline std::array<float*, kRotationLaneStreams> lane_streams(const RotationStore& r) {
  return {r.a[0], r.a[1], r.a[2], r.a[3], r.b[0], r.b[1], r.b[2], r.b[3],
          r.c[0], r.c[1], r.c[2], r.d[0], r.d[1], r.d[2], r.rate};
}
inline std::array<float*, kVectorLaneStreams> lane_streams(const VectorStore& v) {
  return {v.value[0], v.value[1], v.value[2], v.velocity[0], v.velocity[1], v.velocity[2]};
}

// One channel (rotations, translations or scales) of a clip: each track's segments,
// one row each. A row is `slots.size()` floats, the lane values of the streams
// `slots` names: those the table's decoder variant reads. A segment's frames are its
// track's key frames (key, key + 1), or 0 and never for a constant or bind track.
//
// The rows are laid out in the order forward playback enters them: first every
// track's first segment (row j: joint j's), then the segments entered at each key
// frame after 0, frame after frame, joint after joint (step_frames), so that stepping
// from one key frame to the next reads the rows, the joints and the frames it copies
// one after the other, as a stream, with no key looked up. key_rows gives the row of
// any (track, key) for the other accesses.
//
// An animated track with a key every few frames also has the key of each frame it
// can be sampled at (0 … the clip's samples − 2: runtime/frame_position.h), so that
// finding a segment is one load, not a search; one with sparser keys (whose frames
// would outnumber its segments kMaxFramesPerRow times) is searched, so that the
// table's memory stays proportional to the clip's keys.
struct TableChannel {
  static constexpr uint32_t kSearch = UINT32_MAX;  // search the track's frames
  static constexpr uint32_t kMaxFramesPerRow = 4;
  struct Track {
    uint32_t first_key = 0;            // its rows by key start here in key_rows
    uint32_t frame_keys = kSearch;     // its keys by frame start here in key_at_frame
    std::span<const uint32_t> frames;  // its key frames (constant and bind tracks: kOneSegment)
  };
  // The frames of a constant or bind track's one segment, as its lane holds them: 0 and
  // never (kNeverFrame). (An animated track's frames are below 2^24: a lane holds
  // them as they are.)
  static constexpr uint32_t kOneSegment[2] = {0, uint32_t(kNeverFrame)};
  // Playing forward onto or a few frames past the frame where a Context's window of
  // fresh frames ends (the next frame where some segment begins), the stale lanes are
  // exactly the tracks with a segment begun from that frame to the one played. step_frames lists
  // the frames after 0 where some segment begins (a track's last key begins none), in
  // increasing order, each with the segments begun there in step_rows[first, the next
  // entry's first); an end entry at the clip's last frame (where every animated
  // track's last segment ends: SegmentTable checks the key frames) follows. Step row k is row
  // first_step_row() + k.
  struct StepFrame {
    int32_t frame = 0;
    uint32_t first = 0;  // in step_rows
  };
  struct StepRow {
    uint32_t joint = 0;
    int32_t frame1 = 0;  // where the segment ends (it begins at its StepFrame's frame)
  };
  std::vector<uint8_t> slots;          // the stream of each value of a row
  std::vector<float> values;           // the rows, slots.size() values each
  std::vector<uint32_t> key_rows;      // each track's rows, key after key (Track::first_key)
  std::vector<uint32_t> key_at_frame;  // dense animated tracks': the key of each frame
  std::vector<Track> tracks;           // one per joint
  std::vector<StepFrame> step_frames;  // (empty if no segment begins after frame 0)
  std::vector<StepRow> step_rows;
  size_t width() const { return slots.size(); }
  size_t rows() const { return values.size() / slots.size(); }
  // Rows before the step rows: one per track, its first segment.
  size_t first_step_row() const { return tracks.size(); }
  // The key of track t's segment holding `frame` (at most the clip's samples − 2).
  uint32_t key(const Track& t, uint32_t frame) const {
    if (t.frame_keys != kSearch) return key_at_frame[size_t(t.frame_keys) + frame];
    return t.frames.size() == 2 ? 0 : codec::segment_key(t.frames, frame);
  }
  // The entry of step_frames at `frame` (or the first after it; the end entry if none).
  uint32_t step_frame_index(int32_t frame) const {
    const auto it = std::lower_bound(step_frames.begin(), step_frames.end(), frame,
                                     [](const StepFrame& k, int32_t f) { return k.frame < f; });
    return uint32_t(it - step_frames.begin());
  }
  const float* row(size_t index) const { return values.data() + index * slots.size(); }
  const float* row(const Track& t, uint32_t key) const { return row(key_rows[size_t(t.first_key) + key]); }
};

}  // namespace runtime

struct SegmentTable::Rows {
  const CompressedClip* clip = nullptr;
  Variant variant = Variant::slerp180_poly7;
  runtime::TableChannel rotation, translation, scale;
};

}  // namespace vela
