// vela/error_metric.h — ACL's object-space virtual-vertex error.
//
// For a joint at a time, three virtual vertices at distance d along the joint's
// local x, y and z axes are transformed to object space with the source pose and
// with the lossy pose; the joint's error is the largest distance between
// matching vertices. d is the joint's vertex_distance, or a shell distance that
// overrides it. A clip's error is the maximum over all joints and all source
// samples. Units are the clip's (centimetres for the ACL/CMU clips).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "vela/raw_clip.h"

namespace vela {

// Error of one joint given both object-space transforms.
double vertex_error(const Transformd& source_object, const Transformd& lossy_object, double distance);

struct ErrorReport {
  double max_error = 0.0;
  double mean_error = 0.0;  // mean over joints × samples
  int32_t worst_joint = -1;
  uint32_t worst_sample = 0;
  double worst_time = 0.0;
  std::vector<double> per_joint_max;  // one per joint
};

// A lossy decoder: writes the local pose of every joint at `time`.
using PoseSampler = std::function<void(double time, std::span<Transformd> local_out)>;

// Measures `lossy` against `source` at every source sample. `shell` > 0
// overrides every joint's vertex_distance.
ErrorReport measure_error(const RawClip& source, const PoseSampler& lossy, double shell = 0.0);

// The same measurement, for callers that measure one source many times (the
// compressor's search): source object poses and distances are computed once, and
// the lossy pose buffers are reused, so measure() allocates only its report.
// Keeps a reference to `source`, which must outlive it.
class ErrorEvaluator {
 public:
  explicit ErrorEvaluator(const RawClip& source, double shell = 0.0);
  ErrorReport measure(const PoseSampler& lossy);
  // Error of every joint at source sample `sample` for the lossy local pose
  // `lossy_local` (num_joints values); writes num_joints errors to `per_joint`.
  void measure_sample(uint32_t sample, std::span<const Transformd> lossy_local, std::span<double> per_joint);

  const RawClip& source() const { return source_; }
  // Object-space source pose at `sample`.
  std::span<const Transformd> source_object(uint32_t sample) const;

 private:
  const RawClip& source_;
  std::vector<double> distances_;          // per joint
  std::vector<Transformd> source_object_;  // samples × joints
  std::vector<Transformd> lossy_local_, lossy_object_;
  std::vector<double> sample_errors_;
  std::vector<Vec3d> source_vertices_;  // samples × joints × 3 virtual vertices
};

}  // namespace vela
