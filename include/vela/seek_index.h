// vela/seek_index.h — optional, per clip: faster seeks in velocity_chained clips.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "vela/compressed_clip.h"

namespace vela {

// A velocity_chained key's pose is not stored: it is where the segment before it
// ends. So a Context that jumps to a time (random access, a cold start, a seek)
// replays each animated rotation track from the anchor before its key: up to
// anchor_keys − 1 chain steps (CompressSettings: 64 by default; anchors start blocks
// of 16 keys, so the spacing is rounded up to a multiple of 16). A SeekIndex keeps
// each such track's decoder state every `every_keys` keys, so that a jump replays
// fewer than every_keys steps. Sequential playback does not need it: a cursor one
// key before its key walks on (a pose that crosses every_keys keys or more restores
// from the snapshot instead, which is fewer steps).
//
// Build one per clip, once, and give it to that clip's Contexts: any number of
// them, on any threads (it is never written after construction). Poses are bit for
// bit the same with or without it. Memory: bytes(), 72 bytes per every_keys keys of
// each animated velocity_chained rotation track, plus 24 bytes per joint and 64 for
// the index. (Chained translation and scale tracks replay from their anchor too, but
// a step there is three additions, not a quaternion product: they are not indexed.)
// Other codecs decode any key directly: their index holds no snapshots.
//
// A moved-from index holds nothing either: any use of it throws vela::Error.
class SeekIndex {
 public:
  // Walks every animated velocity_chained rotation track of `clip`, which must
  // outlive the index and not change. Throws vela::Error if every_keys is 0, or
  // naming the clip and joint if a track is corrupt.
  explicit SeekIndex(const CompressedClip& clip, uint32_t every_keys = kDefaultEveryKeys);
  ~SeekIndex();
  SeekIndex(SeekIndex&&) noexcept;
  SeekIndex& operator=(SeekIndex&&) noexcept;

  static constexpr uint32_t kDefaultEveryKeys = 8;

  const CompressedClip& clip() const;
  uint32_t every_keys() const;
  size_t snapshots() const;  // decoder states kept, over all tracks
  size_t bytes() const;      // memory held

  struct Tracks;  // (internal: runtime/seek_index_tracks.h)
  const Tracks& tracks() const;

 private:
  std::unique_ptr<Tracks> tracks_;
};

}  // namespace vela
