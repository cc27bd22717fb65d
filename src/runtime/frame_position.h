// Where a time falls in a clip, in frames: computed once per sampling call, in
// double, and shared by the kernels and the reference so both see the same u.
#pragma once

#include <cmath>
#include <cstdint>

#include "vela/compressed_clip.h"

namespace vela::runtime {

struct FramePosition {
  uint32_t frame = 0;  // the segment lookup frame, at most num_samples − 2
  double frac = 0;     // in [0, 1]: 1 only at the very end of the clip
};

// f = clamp(t·rate, 0, n − 1); frame = floor(f) clamped to n − 2 (n ≥ 2); frac = f − frame.
// NaN and negative times play the first sample.
inline FramePosition frame_position(const CompressedClip& clip, double time) {
  if (clip.num_samples < 2 || !(time > 0)) return {};
  const double last = double(clip.num_samples - 1);
  const double f = std::fmin(time * clip.sample_rate, last);
  uint32_t frame = uint32_t(std::floor(f));
  if (frame > clip.num_samples - 2) frame = clip.num_samples - 2;
  return {frame, f - double(frame)};
}

}  // namespace vela::runtime
