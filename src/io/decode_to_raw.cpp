// A compressed clip decoded at every source sample, for export.
#include <vector>

#include "vela/runtime.h"
#include "vela/writers.h"

namespace vela {

RawClip decode_to_raw(const CompressedClip& clip) {
  RawClip raw;
  raw.name = clip.name;
  raw.skeleton = clip.skeleton;
  raw.sample_rate = clip.sample_rate;
  raw.num_samples = clip.num_samples;
  const size_t n = clip.num_joints();
  raw.rotations.assign(n, std::vector<Quatd>(clip.num_samples));
  raw.translations.assign(n, std::vector<Vec3d>(clip.num_samples));
  raw.scales.assign(n, std::vector<Vec3d>(clip.num_samples));
  for (size_t j = 0; j < n; ++j) {
    raw.has_rotation.push_back(clip.rotations[j].kind != TrackKind::bind);
    raw.has_translation.push_back(clip.translations[j].kind != TrackKind::bind);
    raw.has_scale.push_back(clip.scales[j].kind != TrackKind::bind);
  }
  std::vector<Transformd> pose(n);
  for (uint32_t i = 0; i < clip.num_samples; ++i) {
    sample_reference(clip, double(i) / clip.sample_rate, pose);
    for (size_t j = 0; j < n; ++j) {
      raw.rotations[j][i] = pose[j].rotation;
      raw.translations[j][i] = pose[j].translation;
      raw.scales[j][i] = pose[j].scale;
    }
  }
  return raw;
}

}  // namespace vela
