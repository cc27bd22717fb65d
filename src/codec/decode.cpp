// decode_*_segment: the runtime's entry points, on a CompressedClip.
#include "vela/decode.h"

#include <string>

#include "codec/codecs.h"
#include "vela/error.h"

namespace vela {
namespace {

const Transformd& bind_of(const CompressedClip& clip, uint32_t joint) {
  if (joint >= clip.skeleton.bind_pose.size())
    throw Error(clip.name + ": decode: joint " + std::to_string(joint) + " has no bind pose");
  return clip.skeleton.bind_pose[joint];
}

}  // namespace

RotationSegment decode_rotation_segment(const CompressedClip& clip, uint32_t joint, uint32_t frame,
                                        const RotationSegment* previous) {
  const codec::TrackView view = codec::track_view(clip, codec::TrackType::rotation, joint);
  return codec::decode_rotation(view, frame, bind_of(clip, joint).rotation, previous);
}

VectorSegment decode_translation_segment(const CompressedClip& clip, uint32_t joint, uint32_t frame) {
  const codec::TrackView view = codec::track_view(clip, codec::TrackType::translation, joint);
  return codec::decode_vector(view, frame, bind_of(clip, joint).translation);
}

VectorSegment decode_scale_segment(const CompressedClip& clip, uint32_t joint, uint32_t frame) {
  const codec::TrackView view = codec::track_view(clip, codec::TrackType::scale, joint);
  return codec::decode_vector(view, frame, bind_of(clip, joint).scale);
}

}  // namespace vela
