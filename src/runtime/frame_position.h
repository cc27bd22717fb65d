// Where a time falls in a clip, in frames: computed once per sampling call, in
// double, and shared by the kernels and the reference so both see the same u.
#pragma once

#include <cstdint>

#include "vela/compressed_clip.h"

namespace vela::runtime {

struct FramePosition {
  uint32_t frame = 0;  // the segment lookup frame, at most num_samples − 2
  double frac = 0;     // in [0, 1]: 1 only at the very end of the clip
};

// f = clamp(t·rate, 0, n − 1); frame = floor(f) clamped to n − 2 (n ≥ 2); frac = f − frame.
// NaN and negative times play the first sample (as does any time with a rate that is
// not positive: the loader refuses one). Once per pose, before the kernel: no libm
// call; f > 0 there, so truncation is floor.
inline FramePosition frame_position(uint32_t num_samples, double sample_rate, double time) {
  const double scaled = time * sample_rate;
  if (num_samples < 2 || !(time > 0) || !(scaled > 0)) return {};  // (a rate ≤ 0 or NaN: the first too)
  const double last = double(num_samples - 1);
  const double f = scaled < last ? scaled : last;
  uint32_t frame = uint32_t(f);
  if (frame > num_samples - 2) frame = num_samples - 2;
  return {frame, f - double(frame)};
}
inline FramePosition frame_position(const CompressedClip& clip, double time) {
  return frame_position(clip.num_samples, clip.sample_rate, time);
}

}  // namespace vela::runtime
