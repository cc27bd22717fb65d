#include "runtime/segment_fetch.h"

#include <new>
#include <optional>
#include <span>
#include <string>

#include "codec/codecs.h"
#include "vela/error.h"

namespace vela::runtime {
namespace {

RotationSegment decode_key(const codec::TrackView& view, uint32_t key, RotationCache& cache) {
  switch (view.codec) {
    case Codec::velocity:
      return codec::decode_velocity_key(view, key);
    case Codec::velocity_chained: {
      std::optional<codec::RotationChainCursor> from_anchor;
      return codec::chained_rotation_segment(view, key, cache.chain ? *cache.chain : from_anchor);
    }
    case Codec::expmap:  // (the lanes take no pose)
      return codec::decode_expmap_key_vectors(view, key);
    case Codec::keyframe:
      return codec::decode_keyframe_key(view, key);
  }
  throw Error("decode: unknown codec " + std::to_string(int(view.codec)));
}

// Decodes into the cache's segment itself (the decoder's result object: a result
// copied from a temporary was read back with wider loads than the decoder's stores,
// and such a load waits until they reach the cache). decode_key reads no segment; if
// it throws, the cache holds a blank segment (which no key is resumed from).
void animated_rotation(const codec::TrackView& view, uint32_t frame, RotationCache& cache) {
  RotationSegment& s = cache.segment;
  const uint32_t key = key_after(view, frame, s);
  try {
    ::new (static_cast<void*>(&s)) RotationSegment(decode_key(view, key, cache));
  } catch (...) {
    ::new (static_cast<void*>(&s)) RotationSegment{};
    throw;
  }
  if (s.frame1 == kForever) {  // (no validated clip's key: its frames are below 2^24)
    const uint32_t k = s.key;
    // (As the codecs build constant values; expmap: no pose decoded.)
    s = codec::constant_rotation_segment(view.codec == Codec::expmap ? quat_exp(s.v0) : s.q, view.codec);
    s.key = k;
  }
}

// An animated velocity_chained track's segment, from its cursor (or, without a slot,
// from the anchor).
VectorSegment chained_vector(const codec::TrackView& view, uint32_t frame, VectorCache& cache) {
  std::optional<codec::VectorChainCursor> from_anchor;
  return codec::chained_vector_segment(view, key_after(view, frame, cache.segment),
                                       cache.chain ? *cache.chain : from_anchor);
}

// An animated track's key frames increase from 0 to the clip's last frame, as a loaded
// file's do (io/vela_file.cpp): the segment searches (codec::segment_key, and from the
// key before, key_holding), the batched decoders (a segment of frames below 2^24, never
// kForever) and a SegmentTable's layout rely on it; a clip built otherwise is refused.
void check_key_frames(const CompressedClip& clip, const codec::TrackView& view, uint32_t joint,
                      const char* kind) {
  if (view.header.kind != TrackKind::animated) return;
  const std::span<const uint32_t> f = view.frames;  // (at least 2: codec::track_view)
  const auto fail = [&](const std::string& what) {
    throw Error("clip '" + clip.name + "': joint " + std::to_string(joint) + " " + kind + ": " + what);
  };
  if (f.front() != 0 || f.back() + 1 != clip.num_samples)
    fail("key frames run from " + std::to_string(f.front()) + " to " + std::to_string(f.back()) +
         ", not from 0 to the last frame, " + std::to_string(clip.num_samples - 1));
  for (size_t k = 1; k < f.size(); ++k)
    if (f[k] <= f[k - 1])
      fail("key " + std::to_string(k) + " at frame " + std::to_string(f[k]) + " does not follow key " +
           std::to_string(k - 1) + " at frame " + std::to_string(f[k - 1]));
}

}  // namespace

TrackViews validated_track_views(const CompressedClip& clip) {
  check_clip_shape(clip);
  TrackViews views;
  const uint32_t n = uint32_t(clip.num_joints());
  views.rotation.reserve(n);
  views.translation.reserve(n);
  views.scale.reserve(n);
  for (uint32_t j = 0; j < n; ++j) {
    views.rotation.push_back(codec::track_view(clip, codec::TrackType::rotation, j));
    views.translation.push_back(codec::track_view(clip, codec::TrackType::translation, j));
    views.scale.push_back(codec::track_view(clip, codec::TrackType::scale, j));
    check_key_frames(clip, views.rotation.back(), j, "rotation");
    check_key_frames(clip, views.translation.back(), j, "translation");
    check_key_frames(clip, views.scale.back(), j, "scale");
  }
  return views;
}

void fetch_rotation(const codec::TrackView& view, const Quatd& bind, uint32_t frame, RotationCache& cache) {
  switch (view.header.kind) {
    case TrackKind::bind:  // (as the codec's decoder plays it: normalized)
    case TrackKind::constant:
      cache.segment = codec::decode_rotation(view, frame, bind, nullptr);  // (a constant segment already)
      return;
    case TrackKind::animated:
      return animated_rotation(view, frame, cache);
  }
}

void fetch_vector(const codec::TrackView& view, const Vec3d& bind, uint32_t frame, VectorCache& cache) {
  switch (view.header.kind) {
    case TrackKind::bind:
      cache.segment = codec::constant_vector_segment(bind);
      return;
    case TrackKind::constant:
      cache.segment = codec::decode_vector(view, frame, bind);  // (a constant segment already)
      return;
    case TrackKind::animated:
      break;
  }
  VectorSegment s = view.codec == Codec::velocity_chained ? chained_vector(view, frame, cache)
                                                          : codec::decode_vector(view, frame, bind);
  if (s.frame1 == kForever) s = codec::constant_vector_segment(s.value);
  cache.segment = s;
}

RotationSegment fetch_rotation(const CompressedClip& clip, uint32_t joint, uint32_t frame) {
  const codec::TrackView view = codec::track_view(clip, codec::TrackType::rotation, joint);
  RotationCache cache;
  fetch_rotation(view, clip.skeleton.bind_pose.at(joint).rotation, frame, cache);
  return cache.segment;
}

VectorSegment fetch_translation(const CompressedClip& clip, uint32_t joint, uint32_t frame) {
  const codec::TrackView view = codec::track_view(clip, codec::TrackType::translation, joint);
  VectorCache cache;
  fetch_vector(view, clip.skeleton.bind_pose.at(joint).translation, frame, cache);
  return cache.segment;
}

VectorSegment fetch_scale(const CompressedClip& clip, uint32_t joint, uint32_t frame) {
  const codec::TrackView view = codec::track_view(clip, codec::TrackType::scale, joint);
  VectorCache cache;
  fetch_vector(view, clip.skeleton.bind_pose.at(joint).scale, frame, cache);
  return cache.segment;
}

void check_clip_shape(const CompressedClip& clip) {
  const size_t n = clip.num_joints();
  const auto fail = [&](const std::string& what) {
    throw Error("clip '" + clip.name + "': " + what + " (runtime needs one track of each kind per joint)");
  };
  if (clip.skeleton.bind_pose.size() != n)
    fail("bind pose has " + std::to_string(clip.skeleton.bind_pose.size()) + " values for " +
         std::to_string(n) + " joints");
  if (clip.rotations.size() != n) fail(std::to_string(clip.rotations.size()) + " rotation tracks");
  if (clip.translations.size() != n) fail(std::to_string(clip.translations.size()) + " translation tracks");
  if (clip.scales.size() != n) fail(std::to_string(clip.scales.size()) + " scale tracks");
  if (clip.num_samples == 0) fail("no samples");
  if (clip.num_samples > (1u << 24)) fail("more than 2^24 samples");
  if (!(clip.sample_rate > 0)) fail("sample rate is not positive");
}

}  // namespace vela::runtime
