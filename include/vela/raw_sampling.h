// vela/raw_sampling.h — sampling a RawClip at any time, in double precision.
#pragma once

#include <span>

#include "vela/raw_clip.h"

namespace vela {

// Local pose of every joint at `time` seconds (clamped to [0, duration]):
// slerp of rotations and lerp of translations and scales between the two
// neighbouring samples. `out` must have clip.num_joints() elements.
void sample_raw(const RawClip& clip, double time, std::span<Transformd> out);

}  // namespace vela
