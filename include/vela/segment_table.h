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
// a Context's lanes hold for it that one decoder variant reads (slerp180, onlerp:
// the key pose and q ⊗ axis, and the rate, 36 bytes a rotation segment;
// straightforward: the pose, the axis and the rate, 32; expmap 24; keyframe 36;
// translations and scales 24), computed once by the Context's own code; the
// segments' frames are the track's key frames. It also lists, for each frame after 0
// where some track's segment begins, the joints whose segments begin there, and keeps
// those rows in that order, so that playing forward finds the lanes to refresh
// without searching them and reads their rows one after the other. A Context given
// the table copies a row where it would decode a key: poses are bit for bit the
// same, on any ISA. The price is memory: bytes(), several times the compressed clip
// (about 55 bytes a key with a slerp180 variant, 43–44 with expmap, on the shared
// clips; the README's "Segment tables" has their figures), though still a fraction
// of the raw clip.
//
// Build one per clip (and variant), once, and give it to that clip's Contexts: any
// number of them, on any threads (it is never written after construction). A
// SeekIndex adds nothing to a Context with a table (no chain is replayed). A
// moved-from table holds nothing: any use of it throws vela::Error.
class SegmentTable {
 public:
  // Decodes every track of `clip`, which must outlive the table and not change, for
  // `variant` (default: the clip's). Throws vela::Error if the variant cannot play the
  // clip's codec, or naming the clip and the joint if a track is corrupt or its key
  // frames do not increase from 0 to the clip's last frame (as every loaded file's do).
  explicit SegmentTable(const CompressedClip& clip);
  SegmentTable(const CompressedClip& clip, Variant variant);
  // (A table refers to its clip: not to a temporary.)
  explicit SegmentTable(CompressedClip&&) = delete;
  SegmentTable(CompressedClip&&, Variant) = delete;

  // What a table of `clip` for `variant` would hold, in bytes (what bytes() then says),
  // counted without decoding: to decide whether to build one. Throws vela::Error if
  // the clip is malformed.
  static size_t bytes_for(const CompressedClip& clip, Variant variant);
  ~SegmentTable();
  SegmentTable(SegmentTable&&) noexcept;
  SegmentTable& operator=(SegmentTable&&) noexcept;

  const CompressedClip& clip() const;
  Variant variant() const;
  size_t segments() const;  // rows, over all tracks (a constant track has one)
  size_t bytes() const;     // memory held

  struct Rows;  // (internal: runtime/segment_table_rows.h)
  const Rows& rows() const;

 private:
  std::unique_ptr<Rows> rows_;
};

}  // namespace vela
