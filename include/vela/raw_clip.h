// vela/raw_clip.h — uncompressed, uniformly sampled animation: the source of truth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vela/math.h"
#include "vela/skeleton.h"

namespace vela {

struct RawClip {
  std::string name;
  Skeleton skeleton;
  double sample_rate = 30.0;  // samples per second, > 0
  uint32_t num_samples = 0;   // >= 1; one sample is a static pose

  // Per joint, num_samples local values. A track that the source file did not
  // animate holds num_samples copies of the bind value, and its flag is false.
  std::vector<std::vector<Quatd>> rotations;
  std::vector<std::vector<Vec3d>> translations;
  std::vector<std::vector<Vec3d>> scales;
  std::vector<bool> has_rotation, has_translation, has_scale;

  double duration() const { return num_samples > 1 ? double(num_samples - 1) / sample_rate : 0.0; }
  size_t num_joints() const { return skeleton.num_joints(); }
  // Local transform of `joint` at sample `index`.
  Transformd local(size_t joint, uint32_t index) const;
  // Throws vela::Error naming `source` for inconsistent sizes, non-finite values,
  // non-unit quaternions (beyond 1e-3 in length; smaller deviations are normalized
  // by the readers), or a bad sample rate.
  void validate(const std::string& source) const;
  // Raw size as ACL reports it: joints × samples × 40 bytes.
  uint64_t raw_bytes() const { return uint64_t(num_joints()) * num_samples * 40u; }
};

}  // namespace vela
