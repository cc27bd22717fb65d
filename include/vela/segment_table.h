// vela/segment_table.h — optional, per clip: every key segment decoded once, so
// that playback copies constants instead of decoding keys.
#pragma once

#include <cstddef>
#include <memory>

#include "vela/compressed_clip.h"

namespace vela {

// When a joint's time leaves its key segment, a Context decodes the next key: reads
// its bits, dequantizes it, computes the segment's constants in double (for
// velocity_chained, steps the chain: replays it from an anchor after a jump). That
// is most of a pose's cost when playing forward (a 24 Hz clip played at 60 Hz
// crosses a key on ~6 of 44 joints per pose) and nearly all of it after a jump.
//
// A SegmentTable holds, for every segment of every track of one clip, the constants
// a Context's lanes hold for it (velocity codecs: the key pose, q ⊗ axis, the axis
// and the rate, 56 bytes a rotation segment; expmap 32, keyframe 44; translations
// and scales 32), computed once by the same code. A Context given the table copies
// a row where it would decode a key: poses are bit for bit the same, with any
// decoder variant on any ISA. The price is memory: bytes(), several times the
// compressed clip's (the README's "Segment tables" has the figures of the shared
// clips), though still a fraction of the raw clip's.
//
// Build one per clip, once, and give it to that clip's Contexts: any number of
// them, on any threads (it is never written after construction). A SeekIndex adds
// nothing to a Context with a table (no chain is replayed). A moved-from table
// holds nothing: any use of it throws vela::Error.
class SegmentTable {
 public:
  // Decodes every track of `clip`, which must outlive the table and not change.
  // Throws vela::Error naming the clip and the joint if a track is corrupt.
  explicit SegmentTable(const CompressedClip& clip);
  ~SegmentTable();
  SegmentTable(SegmentTable&&) noexcept;
  SegmentTable& operator=(SegmentTable&&) noexcept;

  const CompressedClip& clip() const;
  size_t segments() const;  // rows, over all tracks (a constant track has one)
  size_t bytes() const;     // memory held

  struct Rows;  // (internal: runtime/segment_table_rows.h)
  const Rows& rows() const;

 private:
  std::unique_ptr<Rows> rows_;
};

}  // namespace vela
