// Internal: what a SeekIndex holds, as the runtime's crossings read it.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "codec/chain_cursors.h"
#include "vela/seek_index.h"

namespace vela {
namespace runtime {

// One track's snapshots in a SeekIndex, the i-th taken at key i · every_keys (none:
// empty, and the largest values, so that no step count reaches them).
struct TrackSnapshots {
  std::span<const codec::RotationChainSnapshot> at;
  uint32_t every_keys = std::numeric_limits<uint32_t>::max();
  // A cursor walks forward when it is fewer keys than this before its key, else it
  // restarts at a snapshot: every_keys, but at least 2, so that playing forward
  // (one key on) always walks.
  uint32_t walk_below = std::numeric_limits<uint32_t>::max();
};

// What a track without snapshots refers to (no index, or not a chained track).
inline constexpr TrackSnapshots kNoSnapshots{};

}  // namespace runtime

struct SeekIndex::Tracks {
  const CompressedClip* clip = nullptr;
  uint32_t every_keys = 0;
  std::vector<codec::RotationChainSnapshot> snapshots;  // every track's, joint after joint
  std::vector<runtime::TrackSnapshots> joints;          // each joint's part of `snapshots`
};

}  // namespace vela
