#include "runtime/segment_fetch.h"

#include <string>

#include "vela/decode.h"
#include "vela/error.h"

namespace vela::runtime {
namespace {

RotationSegment constant_rotation(const Quatd& q) {
  RotationSegment s;
  s.frame0 = 0;
  s.frame1 = kForever;
  s.q = q;
  s.q1 = q;
  s.speed = 0;
  s.v0 = quat_log(q);
  s.delta = {};
  return s;
}

VectorSegment constant_vector(const Vec3d& v) {
  VectorSegment s;
  s.frame0 = 0;
  s.frame1 = kForever;
  s.value = v;
  s.velocity = {};
  return s;
}

// Whether `frame` lies in the segment right after `cached` on this track.
bool in_next_segment(const CompressedClip& clip, const TrackHeader& track, const RotationSegment& cached,
                     uint32_t frame) {
  if (cached.frame1 == kForever || cached.frame1 <= cached.frame0 || frame < cached.frame1) return false;
  const uint64_t next_end = uint64_t(track.first_key) + cached.key + 2;
  if (cached.key + 2 >= track.num_keys || next_end >= clip.key_frames.size()) return false;
  return frame < clip.key_frames[next_end];
}

}  // namespace

RotationSegment fetch_rotation(const CompressedClip& clip, uint32_t joint, uint32_t frame,
                               const RotationSegment* cached) {
  const TrackHeader& track = clip.rotations[joint];
  if (track.kind == TrackKind::bind) return constant_rotation(clip.skeleton.bind_pose[joint].rotation);
  const RotationSegment* previous =
      cached && track.kind == TrackKind::animated && in_next_segment(clip, track, *cached, frame) ? cached
                                                                                                  : nullptr;
  RotationSegment s = decode_rotation_segment(clip, joint, frame, previous);
  if (track.kind == TrackKind::constant || s.frame1 == kForever) {
    const uint32_t key = s.key;
    s = constant_rotation(s.q);
    s.key = key;
  }
  return s;
}

VectorSegment fetch_translation(const CompressedClip& clip, uint32_t joint, uint32_t frame) {
  const TrackHeader& track = clip.translations[joint];
  if (track.kind == TrackKind::bind) return constant_vector(clip.skeleton.bind_pose[joint].translation);
  VectorSegment s = decode_translation_segment(clip, joint, frame);
  if (track.kind == TrackKind::constant || s.frame1 == kForever) s = constant_vector(s.value);
  return s;
}

VectorSegment fetch_scale(const CompressedClip& clip, uint32_t joint, uint32_t frame) {
  const TrackHeader& track = clip.scales[joint];
  if (track.kind == TrackKind::bind) return constant_vector(clip.skeleton.bind_pose[joint].scale);
  VectorSegment s = decode_scale_segment(clip, joint, frame);
  if (track.kind == TrackKind::constant || s.frame1 == kForever) s = constant_vector(s.value);
  return s;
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
