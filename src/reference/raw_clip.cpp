#include "vela/raw_clip.h"

#include <cmath>

#include "vela/error.h"
#include "vela/readers.h"

namespace vela {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw Error(source + ": " + what);
}

std::string at(const RawClip& clip, size_t joint, size_t sample) {
  return "joint " + std::to_string(joint) + " '" + clip.skeleton.names[joint] + "' sample " +
         std::to_string(sample);
}

template <class T>
void check_track_sizes(const std::vector<std::vector<T>>& tracks, const RawClip& clip, const char* what,
                       const std::string& source) {
  if (tracks.size() != clip.num_joints())
    fail(source, std::string(what) + " tracks: " + std::to_string(tracks.size()) + " for " +
                     std::to_string(clip.num_joints()) + " joints");
  for (size_t j = 0; j < tracks.size(); ++j)
    if (tracks[j].size() != clip.num_samples)
      fail(source, "joint '" + clip.skeleton.names[j] + "' has " + std::to_string(tracks[j].size()) + " " +
                       what + " samples, the clip has " + std::to_string(clip.num_samples));
}

}  // namespace

Transformd RawClip::local(size_t joint, uint32_t index) const {
  return {rotations[joint][index], translations[joint][index], scales[joint][index]};
}

void RawClip::validate(const std::string& source) const {
  skeleton.validate(source);
  if (!std::isfinite(sample_rate) || sample_rate <= 0.0 || sample_rate > kMaxSampleRate)
    fail(source, "sample rate " + std::to_string(sample_rate) + " is not in (0, " +
                     std::to_string(kMaxSampleRate) + "]");
  if (num_samples < 1 || num_samples > kMaxSamples)
    fail(source, std::to_string(num_samples) + " samples: expected 1 to " + std::to_string(kMaxSamples));
  if (uint64_t(num_joints()) * num_samples > kMaxValues)
    fail(source, "joints x samples exceeds the limit of " + std::to_string(kMaxValues) + " values");
  check_track_sizes(rotations, *this, "rotation", source);
  check_track_sizes(translations, *this, "translation", source);
  check_track_sizes(scales, *this, "scale", source);
  const size_t n = num_joints();
  if (has_rotation.size() != n || has_translation.size() != n || has_scale.size() != n)
    fail(source, "track flags do not have one entry per joint");
  for (size_t j = 0; j < n; ++j) {
    for (size_t s = 0; s < num_samples; ++s) {
      const Quatd q = rotations[j][s];
      if (!is_finite(q)) fail(source, at(*this, j, s) + ": rotation is not finite");
      const double len = length(q);
      if (!(std::fabs(len - 1.0) <= kUnitQuatTolerance))
        fail(source,
             at(*this, j, s) + ": rotation is not a unit quaternion (length " + std::to_string(len) + ")");
      if (!is_finite(translations[j][s])) fail(source, at(*this, j, s) + ": translation is not finite");
      if (!is_finite(scales[j][s])) fail(source, at(*this, j, s) + ": scale is not finite");
    }
  }
}

}  // namespace vela
