// SeekIndex: each animated velocity_chained rotation track walked once, its cursor
// kept every `every_keys` keys.
#include "vela/seek_index.h"

#include <algorithm>
#include <optional>
#include <string>

#include "codec/chain_cursors.h"
#include "runtime/seek_index_tracks.h"
#include "runtime/segment_fetch.h"
#include "vela/error.h"

namespace vela {
namespace {

// The track's cursor at keys 0, every, 2·every, … (each key that starts a segment),
// walked as a Context walks: from the anchor before each key.
void add_snapshots(const codec::TrackView& view, uint32_t every,
                   std::vector<codec::RotationChainSnapshot>& out) {
  std::optional<codec::RotationChainCursor> cursor;
  for (uint64_t key = 0; key + 1 < view.frames.size(); key += every) {
    codec::move_cursor(view, uint32_t(key), cursor);
    out.push_back(codec::snapshot_of(*cursor));
  }
}

}  // namespace

SeekIndex::SeekIndex(const CompressedClip& clip, uint32_t every_keys) : tracks_(std::make_unique<Tracks>()) {
  if (every_keys == 0) throw Error("seek index of clip '" + clip.name + "': every_keys must be >= 1");
  const runtime::TrackViews views = runtime::validated_track_views(clip);  // throws on a malformed clip
  Tracks& t = *tracks_;
  t.clip = &clip;
  t.every_keys = every_keys;
  std::vector<size_t> first;  // joint j's snapshots start at first[j]; then the end
  for (size_t j = 0; j < views.rotation.size(); ++j) {
    first.push_back(t.snapshots.size());
    if (!runtime::chained_animated(views.rotation[j])) continue;
    try {
      add_snapshots(views.rotation[j], every_keys, t.snapshots);
    } catch (const Error& e) {
      throw Error("seek index of clip '" + clip.name + "', joint " + std::to_string(j) +
                  " rotation: " + e.what());
    }
  }
  first.push_back(t.snapshots.size());
  t.snapshots.shrink_to_fit();
  // (Spans into `snapshots` once it no longer moves.)
  t.joints.resize(views.rotation.size());
  for (size_t j = 0; j < t.joints.size(); ++j)
    if (first[j + 1] > first[j])
      t.joints[j] = {std::span(t.snapshots).subspan(first[j], first[j + 1] - first[j]), every_keys,
                     std::max(every_keys, 2u)};
}

SeekIndex::~SeekIndex() = default;
SeekIndex::SeekIndex(SeekIndex&&) noexcept = default;
SeekIndex& SeekIndex::operator=(SeekIndex&&) noexcept = default;

const SeekIndex::Tracks& SeekIndex::tracks() const {
  if (!tracks_) throw Error("SeekIndex: used after it was moved from");
  return *tracks_;
}
const CompressedClip& SeekIndex::clip() const { return *tracks().clip; }
uint32_t SeekIndex::every_keys() const { return tracks().every_keys; }
size_t SeekIndex::snapshots() const { return tracks().snapshots.size(); }
size_t SeekIndex::bytes() const {
  return sizeof(Tracks) + tracks().snapshots.capacity() * sizeof(codec::RotationChainSnapshot) +
         tracks().joints.capacity() * sizeof(runtime::TrackSnapshots);
}

}  // namespace vela
