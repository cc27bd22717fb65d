#include <cmath>
#include <random>
#include <string>

#include "vela/synthetic.h"

namespace vela {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Wave {
  double amplitude, frequency, phase;
  double at(double t) const { return amplitude * std::sin(2 * kPi * frequency * t + phase); }
};

// Three waves per rotation component, so motion is smooth but not periodic.
struct JointMotion {
  Wave waves[3][3];
  Quatd rest;
};

JointMotion random_motion(std::mt19937& rng, double max_speed) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  JointMotion m;
  for (auto& component : m.waves) {
    for (auto& w : component) {
      w.frequency = 0.1 + 1.4 * unit(rng);
      // Peak angular speed of a wave is 2π f A: keep the sum under max_speed.
      w.amplitude = unit(rng) * max_speed / (3 * 2 * kPi * w.frequency);
      w.phase = 2 * kPi * unit(rng);
    }
  }
  const Vec3d axis = normalize(Vec3d{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5});
  m.rest = from_axis_angle(axis, (unit(rng) - 0.5) * 1.0);
  return m;
}

Quatd rotation_at(const JointMotion& m, double t) {
  Vec3d v;
  for (int c = 0; c < 3; ++c) v[c] = m.waves[c][0].at(t) + m.waves[c][1].at(t) + m.waves[c][2].at(t);
  return m.rest * quat_exp(v);
}

void build_skeleton(const SyntheticClipSettings& s, std::mt19937& rng, Skeleton& skeleton) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (uint32_t j = 0; j < s.joints; ++j) {
    skeleton.names.push_back("joint_" + std::to_string(j));
    // Chains of five; each chain hangs off a random earlier joint.
    int32_t parent = kNoParent;
    if (j > 0) parent = (j % 5 != 0) ? int32_t(j - 1) : int32_t(rng() % j);
    skeleton.parents.push_back(parent);
    Transformd bind;
    if (parent != kNoParent) {
      bind.translation = normalize(Vec3d{unit(rng) - 0.5, 1.0, unit(rng) - 0.5}) * s.bone_length;
    }
    skeleton.bind_pose.push_back(bind);
    skeleton.vertex_distance.push_back(3.0);
  }
}

}  // namespace

RawClip make_synthetic_clip(const SyntheticClipSettings& s) {
  std::mt19937 rng(s.seed);
  RawClip clip;
  clip.name = "synthetic_" + std::to_string(s.joints) + "x" + std::to_string(s.samples);
  clip.sample_rate = s.sample_rate;
  clip.num_samples = s.samples;
  build_skeleton(s, rng, clip.skeleton);
  const size_t n = s.joints;
  clip.rotations.assign(n, {});
  clip.translations.assign(n, {});
  clip.scales.assign(n, {});
  clip.has_rotation.assign(n, true);
  clip.has_translation.assign(n, false);
  clip.has_scale.assign(n, false);
  for (size_t j = 0; j < n; ++j) {
    const JointMotion motion = random_motion(rng, s.max_speed);
    const bool moves_root = j == 0 && s.animate_root_translation;
    clip.has_translation[j] = moves_root;
    for (uint32_t i = 0; i < s.samples; ++i) {
      const double t = i / s.sample_rate;
      clip.rotations[j].push_back(rotation_at(motion, t));
      Vec3d translation = clip.skeleton.bind_pose[j].translation;
      if (moves_root) translation = translation + Vec3d{50.0 * t, 2.0 * std::sin(4.0 * t), 0.0};
      clip.translations[j].push_back(translation);
      clip.scales[j].push_back(clip.skeleton.bind_pose[j].scale);
    }
  }
  return clip;
}

}  // namespace vela
