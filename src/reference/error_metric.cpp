#include "vela/error_metric.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vela/error.h"
#include "vela/hierarchy.h"

namespace vela {

namespace {

// The three virtual vertices of a joint: translation + d * scale_i * (column i of
// the rotation matrix). Same as transform_point(x, d e_i), with the matrix built once.
struct Vertices {
  Vec3d v[3];
};

Vertices virtual_vertices(const Transformd& x, double d) {
  const Quatd& q = x.rotation;
  const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  const double dx = d * x.scale.x, dy = d * x.scale.y, dz = d * x.scale.z;
  Vertices r;
  r.v[0] = x.translation + Vec3d{1 - 2 * (yy + zz), 2 * (xy + wz), 2 * (xz - wy)} * dx;
  r.v[1] = x.translation + Vec3d{2 * (xy - wz), 1 - 2 * (xx + zz), 2 * (yz + wx)} * dy;
  r.v[2] = x.translation + Vec3d{2 * (xz + wy), 2 * (yz - wx), 1 - 2 * (xx + yy)} * dz;
  return r;
}

double largest_distance(const Vec3d* a, const Vertices& b) {
  double worst_squared = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3d delta = a[i] - b.v[i];
    const double e = dot(delta, delta);
    // A NaN must not hide behind max(): a broken decoder has infinite error.
    if (!(e <= worst_squared)) worst_squared = std::isnan(e) ? std::numeric_limits<double>::infinity() : e;
  }
  return std::sqrt(worst_squared);
}

}  // namespace

double vertex_error(const Transformd& source_object, const Transformd& lossy_object, double distance) {
  return largest_distance(virtual_vertices(source_object, distance).v,
                          virtual_vertices(lossy_object, distance));
}

namespace {

Transformd source_local(const RawClip& clip, size_t joint, uint32_t sample) {
  return Transformd(clip.rotations[joint][sample], clip.translations[joint][sample],
                    clip.scales[joint][sample]);
}

void check_shape(const RawClip& clip) {
  const size_t n = clip.num_joints();
  if (clip.skeleton.parents.size() != n || clip.rotations.size() != n || clip.translations.size() != n ||
      clip.scales.size() != n)
    throw Error(clip.name + ": error metric: track count does not match the skeleton");
  for (size_t j = 0; j < n; ++j) {
    if (clip.rotations[j].size() < clip.num_samples || clip.translations[j].size() < clip.num_samples ||
        clip.scales[j].size() < clip.num_samples)
      throw Error(clip.name + ": error metric: joint " + std::to_string(j) + " has fewer than " +
                  std::to_string(clip.num_samples) + " samples");
  }
}

}  // namespace

ErrorEvaluator::ErrorEvaluator(const RawClip& source, double shell) : source_(source) {
  check_shape(source);
  const size_t n = source.num_joints();
  distances_.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const bool has_own = j < source.skeleton.vertex_distance.size();
    distances_[j] = shell > 0.0 ? shell : (has_own ? source.skeleton.vertex_distance[j] : 0.0);
  }
  source_object_.resize(n * source.num_samples);
  lossy_local_.resize(n);
  lossy_object_.resize(n);
  sample_errors_.resize(n);
  std::vector<Transformd> local(n);
  source_vertices_.resize(3 * n * source.num_samples);
  for (uint32_t s = 0; s < source.num_samples; ++s) {
    for (size_t j = 0; j < n; ++j) local[j] = source_local(source, j, s);
    const std::span<Transformd> object = std::span(source_object_).subspan(s * n, n);
    local_to_object<double>(source.skeleton.parents, local, object);
    for (size_t j = 0; j < n; ++j) {
      const Vertices v = virtual_vertices(object[j], distances_[j]);
      std::copy(v.v, v.v + 3, source_vertices_.begin() + ptrdiff_t(3 * (s * n + j)));
    }
  }
}

std::span<const Transformd> ErrorEvaluator::source_object(uint32_t sample) const {
  const size_t n = source_.num_joints();
  return std::span(source_object_).subspan(size_t(sample) * n, n);
}

void ErrorEvaluator::measure_sample(uint32_t sample, std::span<const Transformd> lossy_local,
                                    std::span<double> per_joint) {
  local_to_object<double>(source_.skeleton.parents, lossy_local, lossy_object_);
  const size_t n = source_.num_joints();
  const Vec3d* reference = source_vertices_.data() + 3 * size_t(sample) * n;
  for (size_t j = 0; j < n; ++j)
    per_joint[j] = largest_distance(reference + 3 * j, virtual_vertices(lossy_object_[j], distances_[j]));
}

ErrorReport ErrorEvaluator::measure(const PoseSampler& lossy) {
  const size_t n = source_.num_joints();
  ErrorReport report;
  report.per_joint_max.assign(n, 0.0);
  double sum = 0.0;
  for (uint32_t s = 0; s < source_.num_samples; ++s) {
    const double time = double(s) / source_.sample_rate;
    lossy(time, lossy_local_);
    measure_sample(s, lossy_local_, sample_errors_);
    for (size_t j = 0; j < n; ++j) {
      const double e = sample_errors_[j];
      sum += e;
      report.per_joint_max[j] = std::max(report.per_joint_max[j], e);
      if (report.worst_joint < 0 || e > report.max_error) {
        report.max_error = e;
        report.worst_joint = int32_t(j);
        report.worst_sample = s;
        report.worst_time = time;
      }
    }
  }
  const double count = double(n) * double(source_.num_samples);
  report.mean_error = count > 0.0 ? sum / count : 0.0;
  return report;
}

ErrorReport measure_error(const RawClip& source, const PoseSampler& lossy, double shell) {
  ErrorEvaluator evaluator(source, shell);
  return evaluator.measure(lossy);
}

}  // namespace vela
