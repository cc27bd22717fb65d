// vela/synthetic.h — generated clips for tests, benchmarks and the demo when no
// real data is at hand. Deterministic for a given seed.
#pragma once

#include <cstdint>

#include "vela/raw_clip.h"

namespace vela {

struct SyntheticClipSettings {
  uint32_t joints = 44;
  uint32_t samples = 240;
  double sample_rate = 30.0;
  uint32_t seed = 1;
  double bone_length = 10.0;  // units between a joint and its children
  double max_speed = 3.0;     // radians per second, per rotation component
  bool animate_root_translation = true;
};

// A branching hierarchy (chains of up to 5 joints hanging off earlier joints),
// each joint rotating by a sum of a few sinusoids about a drifting axis: smooth,
// mocap-like motion with varied frequencies.
RawClip make_synthetic_clip(const SyntheticClipSettings& settings);

}  // namespace vela
