// One joint's key segments, ready for the runtime: the codec's scalar decoder for
// constant and animated tracks, the skeleton's bind pose for bind tracks, with the
// fields a constant track leaves unset filled so that every formula of its codec
// reproduces the constant (speed 0, delta 0, q1 = q; the expmap codec's v0 = log q).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "codec/chain_cursors.h"
#include "codec/codecs.h"
#include "codec/track_view.h"
#include "runtime/seek_index_tracks.h"
#include "vela/compressed_clip.h"
#include "vela/segment.h"

namespace vela::runtime {

inline constexpr uint32_t kForever = UINT32_MAX;  // frame1 of constant and bind tracks

// Every track of a clip, each validated once by codec::track_view (which throws
// vela::Error if a header points outside the clip's arrays). A Context keeps these:
// the clip cannot change while a Context refers to it, so a key crossing reuses the
// view instead of building and checking it again.
struct TrackViews {
  std::vector<codec::TrackView> rotation, translation, scale;  // one per joint
};
TrackViews validated_track_views(const CompressedClip& clip);

// What a Context keeps of one animated track between calls: the last segment fetched and,
// for an animated velocity_chained track, the slot of the cursor its decoder
// continues from (the Context owns the slots, one per such track: most tracks are
// constant and need none). When the next frame lies in the very next segment its key
// is the next one (no search); a chained track's cursor then steps on from there
// (runtime/chain_crossings.h, with the other tracks crossing in the same refresh)
// instead of starting at an anchor. Without a slot a chained track is decoded from
// its anchor every time. For a track decoded in a batch (runtime/key_batch.h) only
// the segment's key, frame0 and frame1 are kept (what key_after reads; its constants
// go straight to the lanes): nothing else of it is read. (While its channel steps from
// segments decoded ahead, runtime/ahead_steps.h, these are behind, and written back
// before any search reads them.)
// `batch_track`: the track's number in the Context's KeyBatch (KeyBatch::prepare), if
// one decodes it.
inline constexpr uint32_t kNotBatched = UINT32_MAX;
struct RotationCache {
  RotationSegment segment;
  std::optional<codec::RotationChainCursor>* chain = nullptr;
  const TrackSnapshots* snapshots = &kNoSnapshots;  // the track's in a SeekIndex
  uint32_t batch_track = kNotBatched;
};
struct VectorCache {
  VectorSegment segment;
  std::optional<codec::VectorChainCursor>* chain = nullptr;
  uint32_t batch_track = kNotBatched;
};

// The value of a bind or constant rotation track, as fetch_rotation's segment holds it
// (and codec::decode_rotation, through which the compressor measured the clip: the
// bind pose normalized).
inline Quatd constant_rotation_value(const codec::TrackView& view, const Quatd& bind) {
  return view.header.kind == TrackKind::bind ? normalize(bind) : codec::constant_rotation_value(view);
}

// The value of a bind or constant translation or scale track.
inline Vec3d constant_vector_value(const codec::TrackView& view, const Vec3d& bind) {
  if (view.header.kind == TrackKind::bind) return bind;
  return {double(view.params[0]), double(view.params[1]), double(view.params[2])};
}

// Sets cache.segment to the segment of `frame`.
void fetch_rotation(const codec::TrackView& view, const Quatd& bind, uint32_t frame, RotationCache& cache);
void fetch_vector(const codec::TrackView& view, const Vec3d& bind, uint32_t frame, VectorCache& cache);

// An animated velocity_chained rotation track, whose decoder the runtime drives
// directly (runtime/chain_crossings.h moves its cursor, in cache.chain).
inline bool chained_animated(const codec::TrackView& view) {
  return view.codec == Codec::velocity_chained && view.header.kind == TrackKind::animated;
}

// The key of the animated segment holding `frame`, `last` the key fetched before (if
// any). Playing forward, a crossing lands in the segment after it: no search.
// (Inline: every key crossing asks.)
inline uint32_t key_holding(const codec::TrackView& view, uint32_t frame, std::optional<uint32_t> last) {
  const bool in_next = last && frame >= view.frames[*last + 1] && size_t(*last) + 2 < view.frames.size() &&
                       frame < view.frames[*last + 2];
  return in_next ? *last + 1 : codec::segment_key(view.frames, frame);
}

// The same, after the segment a track's cache holds (none if it is blank or constant).
template <class Segment>
inline uint32_t key_after(const codec::TrackView& view, uint32_t frame, const Segment& cached) {
  const bool animated = cached.frame1 != kForever && cached.frame1 > cached.frame0 &&
                        size_t(cached.key) + 1 < view.frames.size();
  return key_holding(view, frame, animated ? std::optional<uint32_t>(cached.key) : std::nullopt);
}

// The same on a clip, validating the track on every call (the reference sampler).
RotationSegment fetch_rotation(const CompressedClip& clip, uint32_t joint, uint32_t frame);
VectorSegment fetch_translation(const CompressedClip& clip, uint32_t joint, uint32_t frame);
VectorSegment fetch_scale(const CompressedClip& clip, uint32_t joint, uint32_t frame);

// Throws vela::Error if the clip's track tables do not match its skeleton.
void check_clip_shape(const CompressedClip& clip);

}  // namespace vela::runtime
