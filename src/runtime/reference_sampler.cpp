// sample_reference: the exact motion model of each codec in double precision, with
// the runtime's own time → frame mapping and segment lookup, and nothing else.
#include <string>

#include "runtime/frame_position.h"
#include "runtime/segment_fetch.h"
#include "vela/error.h"
#include "vela/runtime.h"
#include "vela/segment.h"

namespace vela {
namespace {

using runtime::kForever;

double local_u(const runtime::FramePosition& pos, uint32_t frame0) {
  return double(int64_t(pos.frame) - int64_t(frame0)) + pos.frac;
}

Quatd exact_rotation(Codec codec, const RotationSegment& s, double u) {
  return s.frame1 == kForever ? s.q : evaluate_rotation(codec, s, u);
}

}  // namespace

void sample_reference(const CompressedClip& clip, double time, std::span<Transformd> out) {
  runtime::check_clip_shape(clip);
  const size_t n = clip.num_joints();
  if (out.size() < n)
    throw Error("sample_reference: the output span holds " + std::to_string(out.size()) + " joints, clip '" +
                clip.name + "' has " + std::to_string(n));
  const runtime::FramePosition pos = runtime::frame_position(clip, time);
  for (uint32_t j = 0; j < n; ++j) {
    const RotationSegment r = runtime::fetch_rotation(clip, j, pos.frame);
    const VectorSegment t = runtime::fetch_translation(clip, j, pos.frame);
    const VectorSegment s = runtime::fetch_scale(clip, j, pos.frame);
    out[j].rotation = exact_rotation(clip.codec, r, local_u(pos, r.frame0));
    out[j].translation = t.frame1 == kForever ? t.value : evaluate_vector(t, local_u(pos, t.frame0));
    out[j].scale = s.frame1 == kForever ? s.value : evaluate_vector(s, local_u(pos, s.frame0));
  }
}

}  // namespace vela
