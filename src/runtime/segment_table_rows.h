// Internal: what a SegmentTable holds, as a Context copies it into its lanes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/track_view.h"
#include "vela/segment_table.h"

namespace vela {
namespace runtime {

// The rotation streams of a Context in one order (RotationStore: a0–3 b0–3 c0–2
// d0–2 rate frame0 frame1) and the vector ones (VectorStore: value0–2 velocity0–2
// frame0 frame1), so that a row's slot can name the stream it goes to.
inline constexpr size_t kRotationLaneStreams = 17;
inline constexpr size_t kVectorLaneStreams = 8;

// One channel (rotations, translations or scales) of a clip: each track's segments,
// one row each, joint after joint. A row is `slots.size()` 32-bit values, the lane
// values of the streams `slots` names (as bits: floats, and the frames as int32).
// An animated track with a key every few frames also has the row of each frame it
// can be sampled at (0 … the clip's samples − 2: runtime/frame_position.h), so that
// finding a segment is one load, not a search; one with sparser keys (whose frames
// would outnumber its rows kMaxFramesPerRow times) is searched, so that the table's
// memory stays proportional to the clip's keys.
struct TableChannel {
  static constexpr uint32_t kSearch = UINT32_MAX;  // search the track's frames (none: one row)
  static constexpr uint32_t kMaxFramesPerRow = 4;
  struct Track {
    uint32_t first_row = 0;            // its rows start here
    uint32_t frame_rows = kSearch;     // its rows by frame start here in row_at_frame
    std::span<const uint32_t> frames;  // kSearch: its key frames (empty: a single row)
  };
  std::vector<uint8_t> slots;          // the stream of each value of a row
  std::vector<uint32_t> values;        // the rows, slots.size() values each
  std::vector<uint32_t> row_at_frame;  // dense animated tracks': the row of each frame
  std::vector<Track> tracks;           // one per joint
  size_t width() const { return slots.size(); }
  size_t rows() const { return values.size() / slots.size(); }
  // The row of joint j's segment holding `frame` (at most the clip's samples − 2).
  const uint32_t* row(size_t joint, uint32_t frame) const {
    const Track& t = tracks[joint];
    // (A single row: segment_key of no frames is 0.)
    const uint32_t r = t.frame_rows != kSearch ? row_at_frame[size_t(t.frame_rows) + frame]
                                               : t.first_row + codec::segment_key(t.frames, frame);
    return values.data() + size_t(r) * slots.size();
  }
};

}  // namespace runtime

struct SegmentTable::Rows {
  const CompressedClip* clip = nullptr;
  runtime::TableChannel rotation, translation, scale;
};

}  // namespace vela
