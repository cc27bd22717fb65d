#include "vela/raw_sampling.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "vela/error.h"

namespace vela {

namespace {

// The two samples around `time` and the blend weight between them.
struct SamplePair {
  uint32_t first = 0;
  uint32_t second = 0;
  double alpha = 0.0;
};

SamplePair locate(const RawClip& clip, double time) {
  SamplePair p;
  if (clip.num_samples <= 1 || !(time > 0.0)) return p;  // also catches NaN
  double position = std::min(time * clip.sample_rate, double(clip.num_samples - 1));
  // i / rate * rate may miss i by an ulp: a sample time must give the sample itself.
  const double nearest = std::round(position);
  if (std::fabs(position - nearest) <= 1e-9) position = nearest;
  p.first = uint32_t(position);
  if (p.first >= clip.num_samples - 1) {
    p.first = clip.num_samples - 1;  // the last sample, exactly
    return p;
  }
  p.second = p.first + 1;
  p.alpha = position - double(p.first);
  return p;
}

}  // namespace

void sample_raw(const RawClip& clip, double time, std::span<Transformd> out) {
  if (out.size() != clip.num_joints() || clip.rotations.size() != out.size() ||
      clip.translations.size() != out.size() || clip.scales.size() != out.size())
    throw Error(clip.name + ": sample_raw: pose buffer or track count does not match the " +
                std::to_string(clip.num_joints()) + " joints");
  if (clip.num_samples == 0) throw Error(clip.name + ": sample_raw: clip has no samples");
  const SamplePair p = locate(clip, time);
  for (size_t j = 0; j < out.size(); ++j) {
    const Quatd& r0 = clip.rotations[j][p.first];
    const Vec3d& t0 = clip.translations[j][p.first];
    const Vec3d& s0 = clip.scales[j][p.first];
    if (p.alpha == 0.0) {
      // Exactly on a sample: return it untouched (no renormalization).
      out[j] = Transformd(r0, t0, s0);
      continue;
    }
    out[j] = Transformd(slerp(r0, clip.rotations[j][p.second], p.alpha),
                        lerp(t0, clip.translations[j][p.second], p.alpha),
                        lerp(s0, clip.scales[j][p.second], p.alpha));
  }
}

}  // namespace vela
