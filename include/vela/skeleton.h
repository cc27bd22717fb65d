// vela/skeleton.h — joint hierarchy and bind pose.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vela/math.h"

namespace vela {

inline constexpr int32_t kNoParent = -1;

struct Skeleton {
  std::vector<std::string> names;
  // parents[i] < i, or kNoParent for a root. Several roots are allowed.
  std::vector<int32_t> parents;
  // Bind (rest) pose, local to the parent. A track missing from a clip keeps it.
  std::vector<Transformd> bind_pose;
  // Virtual-vertex distance of the error metric, per joint, in clip units.
  std::vector<double> vertex_distance;

  size_t num_joints() const { return names.size(); }
  size_t num_roots() const;
  // Throws vela::Error naming `source` if sizes differ, a parent is not before
  // its child, names repeat, or a bind value is not finite / not a unit quaternion.
  void validate(const std::string& source) const;
  // Index of the joint named `name`, or -1.
  int32_t find(const std::string& name) const;
};

}  // namespace vela
