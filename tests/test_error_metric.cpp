// ACL's virtual-vertex error on hand-built clips with known perturbations.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "data_dir.h"
#include "vela/error.h"
#include "vela/error_metric.h"
#include "vela/raw_sampling.h"
#include "vela/readers.h"

namespace vela {
namespace {

Quatd about_z(double angle) { return from_axis_angle(Vec3d{0, 0, 1}, angle); }

// A clip from per-joint parents and per-sample local transforms (pose[sample][joint]).
RawClip make_clip(const std::vector<int32_t>& parents, const std::vector<std::vector<Transformd>>& pose,
                  double rate, double vertex_distance) {
  RawClip clip;
  clip.name = "hand";
  clip.sample_rate = rate;
  clip.num_samples = uint32_t(pose.size());
  const size_t n = parents.size();
  clip.skeleton.parents = parents;
  clip.skeleton.bind_pose.resize(n);
  clip.skeleton.vertex_distance.assign(n, vertex_distance);
  clip.rotations.resize(n);
  clip.translations.resize(n);
  clip.scales.resize(n);
  for (size_t j = 0; j < n; ++j) {
    clip.skeleton.names.push_back(std::to_string(j));
    for (const auto& sample : pose) {
      clip.rotations[j].push_back(sample[j].rotation);
      clip.translations[j].push_back(sample[j].translation);
      clip.scales[j].push_back(sample[j].scale);
    }
  }
  clip.has_rotation.assign(n, true);
  clip.has_translation.assign(n, true);
  clip.has_scale.assign(n, true);
  return clip;
}

// A random multi-root skeleton with random motion.
RawClip random_clip(size_t joints, uint32_t samples, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n;
  std::vector<int32_t> parents(joints);
  for (size_t j = 0; j < joints; ++j) parents[j] = (j == 0 || j == 5) ? kNoParent : int32_t(rng() % j);
  std::vector<std::vector<Transformd>> pose(samples, std::vector<Transformd>(joints));
  for (auto& sample : pose)
    for (auto& t : sample)
      t = Transformd(normalize(Quatd{n(rng), n(rng), n(rng), n(rng)}), Vec3d{n(rng), n(rng), n(rng)} * 10.0,
                     Vec3d{1, 1, 1});
  return make_clip(parents, pose, 30.0, 3.0);
}

// The source itself, as a PoseSampler, with an optional edit of the local pose.
PoseSampler source_with(const RawClip& clip, std::function<void(double, std::span<Transformd>)> edit = {}) {
  return [&clip, edit](double time, std::span<Transformd> out) {
    sample_raw(clip, time, out);
    if (edit) edit(time, out);
  };
}

uint32_t sample_of(const RawClip& clip, double time) {
  return uint32_t(std::lround(time * clip.sample_rate));
}

TEST(VertexError, KnownCases) {
  const Transformd a(about_z(0.4), Vec3d{1, 2, 3}, Vec3d{1, 1, 1});
  EXPECT_EQ(vertex_error(a, a, 3.0), 0.0);
  // A pure translation moves every vertex by the offset.
  Transformd b = a;
  b.translation = b.translation + Vec3d{0.3, 0.4, 0};
  EXPECT_NEAR(vertex_error(a, b, 3.0), 0.5, 1e-15);
  // A turn θ about the joint's own z moves the x and y vertices by 2 d sin(θ/2), z not at all.
  const double theta = 0.01;
  b = a;
  b.rotation = a.rotation * about_z(theta);
  EXPECT_NEAR(vertex_error(a, b, 3.0), 2 * 3.0 * std::sin(theta / 2), 1e-14);
  // Scale moves vertices with it: uniform scale 1.1 moves each by 0.1 d.
  b = a;
  b.scale = Vec3d{1.1, 1.1, 1.1};
  EXPECT_NEAR(vertex_error(a, b, 3.0), 0.3, 1e-14);
  // Scale on one axis: only that vertex moves, by d |Δs|.
  b.scale = Vec3d{1, 1, 0.5};
  EXPECT_NEAR(vertex_error(a, b, 2.0), 1.0, 1e-14);
  // A broken (NaN) lossy transform is an infinite error, not a zero one.
  b.translation.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(vertex_error(a, b, 3.0), std::numeric_limits<double>::infinity());
}

TEST(ErrorMetric, ZeroForTheSourceItself) {
  const RawClip clip = random_clip(12, 25, 1);
  const ErrorReport report = measure_error(clip, source_with(clip));
  EXPECT_EQ(report.max_error, 0.0);
  EXPECT_EQ(report.mean_error, 0.0);
  ASSERT_EQ(report.per_joint_max.size(), 12u);
  for (double e : report.per_joint_max) EXPECT_EQ(e, 0.0);
}

// Chain 0 -> 1 -> 2 along x, 10 apart, vertex distance 3; joint 1 turned by θ about
// z at sample 4 only. Joint 1's vertices move 2·3·sin(θ/2); joint 2 sits 10 further
// along x, so its far x vertex (13 from the pivot) moves 2·13·sin(θ/2).
TEST(ErrorMetric, KnownPerturbationThroughTheHierarchy) {
  const std::vector<int32_t> parents{-1, 0, 1};
  const Transformd offset(Quatd::identity(), Vec3d{10, 0, 0}, Vec3d{1, 1, 1});
  std::vector<std::vector<Transformd>> pose(
      9, {Transformd(about_z(0.2), Vec3d{1, 2, 3}, {1, 1, 1}), offset, offset});
  const RawClip clip = make_clip(parents, pose, 24.0, 3.0);
  const double theta = 0.02;
  const auto lossy = source_with(clip, [&](double time, std::span<Transformd> out) {
    if (sample_of(clip, time) == 4) out[1].rotation = out[1].rotation * about_z(theta);
  });
  const ErrorReport report = measure_error(clip, lossy);
  const double chord = 2 * std::sin(theta / 2);
  EXPECT_EQ(report.per_joint_max[0], 0.0);
  EXPECT_NEAR(report.per_joint_max[1], 3 * chord, 1e-12);
  EXPECT_NEAR(report.per_joint_max[2], 13 * chord, 1e-12);
  EXPECT_NEAR(report.max_error, 13 * chord, 1e-12);
  EXPECT_EQ(report.worst_joint, 2);
  EXPECT_EQ(report.worst_sample, 4u);
  EXPECT_DOUBLE_EQ(report.worst_time, 4 / 24.0);
  EXPECT_NEAR(report.mean_error, (3 + 13) * chord / (3 * 9), 1e-13);

  // The shell overrides every joint's distance: 5 instead of 3.
  const ErrorReport shell = measure_error(clip, lossy, 5.0);
  EXPECT_NEAR(shell.per_joint_max[1], 5 * chord, 1e-12);
  EXPECT_NEAR(shell.per_joint_max[2], 15 * chord, 1e-12);
}

// The same, on random skeletons and poses: turning joint k's local rotation by θ
// about its local z moves a vertex w (in k's frame) by 2 sin(θ/2) |w_xy|.
TEST(ErrorMetric, PerturbationMatchesHandComputationOnRandomClips) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const RawClip clip = random_clip(10, 6, 100 + seed);
    const int32_t k = int32_t(seed % 10);
    const uint32_t at = uint32_t(seed % 6);
    const double theta = 1e-3 * double(seed + 1);
    const ErrorReport report =
        measure_error(clip, source_with(clip, [&](double time, std::span<Transformd> out) {
                        if (sample_of(clip, time) == at)
                          out[size_t(k)].rotation = out[size_t(k)].rotation * about_z(theta);
                      }));
    // Hand computation: each joint under k, expressed in k's frame at sample `at`.
    std::vector<bool> under(clip.num_joints(), false);
    std::vector<Transformd> relative(clip.num_joints());
    double expected_max = 0;
    for (size_t j = 0; j < clip.num_joints(); ++j) {
      const int32_t parent = clip.skeleton.parents[j];
      under[j] = int32_t(j) == k || (parent >= 0 && under[size_t(parent)]);
      if (!under[j]) {
        EXPECT_EQ(report.per_joint_max[j], 0.0) << "joint " << j << " is not under " << k;
        continue;
      }
      if (int32_t(j) != k)
        relative[j] = relative[size_t(parent)] *
                      Transformd(clip.rotations[j][at], clip.translations[j][at], clip.scales[j][at]);
      double joint_error = 0;
      for (int axis = 0; axis < 3; ++axis) {
        Vec3d vertex;
        vertex[axis] = 3.0;
        const Vec3d w = transform_point(relative[j], vertex);
        joint_error = std::max(joint_error, 2 * std::sin(theta / 2) * std::hypot(w.x, w.y));
      }
      EXPECT_NEAR(report.per_joint_max[j], joint_error, 1e-11) << "seed " << seed << " joint " << j;
      expected_max = std::max(expected_max, joint_error);
    }
    EXPECT_NEAR(report.max_error, expected_max, 1e-11);
    EXPECT_EQ(report.worst_sample, at);
  }
}

TEST(ErrorMetric, WorstJointAndTimeAndSeveralRoots) {
  RawClip clip = random_clip(15, 40, 7);
  // Three roots: 0 (joints 0-4), 5 (joints 5-13) and a lone 14.
  clip.skeleton.parents = {-1, 0, 1, 2, 3, -1, 5, 6, 7, 8, 5, 10, 11, 12, -1};
  const auto lossy = source_with(clip, [&](double time, std::span<Transformd> out) {
    const uint32_t s = sample_of(clip, time);
    out[5].translation = out[5].translation + Vec3d{0, 0, 0.001 * s};  // grows along the clip
    if (s == 17) out[14].translation = out[14].translation + Vec3d{0.3, 0.4, 0};
  });
  const ErrorReport report = measure_error(clip, lossy);
  EXPECT_EQ(report.worst_joint, 14);
  EXPECT_EQ(report.worst_sample, 17u);
  EXPECT_DOUBLE_EQ(report.worst_time, 17 / 30.0);
  EXPECT_NEAR(report.max_error, 0.5, 1e-12);
  // Root 5's error carries to its whole subtree, at the last sample; root 0's is clean.
  for (size_t j = 5; j < 14; ++j) EXPECT_NEAR(report.per_joint_max[j], 0.039, 1e-9) << j;
  for (size_t j = 0; j < 5; ++j) EXPECT_EQ(report.per_joint_max[j], 0.0) << j;
  // Mean over joints x samples: 9 joints with 0.001 s for s in [0, 39], plus 0.5 once.
  EXPECT_NEAR(report.mean_error, (9 * 0.001 * 39 * 40 / 2 + 0.5) / (15 * 40), 1e-9);
}

TEST(ErrorMetric, EvaluatorIsReusableAndMatchesMeasureError) {
  const RawClip clip = random_clip(8, 12, 9);
  ErrorEvaluator evaluator(clip, 2.0);
  const auto lossy = source_with(clip, [](double time, std::span<Transformd> out) {
    out[3].rotation = normalize(out[3].rotation + Quatd{0.001 * time, 0, 0, 0});
  });
  const ErrorReport a = evaluator.measure(lossy), b = evaluator.measure(lossy),
                    c = measure_error(clip, lossy, 2.0);
  EXPECT_GT(a.max_error, 0.0);
  EXPECT_EQ(a.max_error, b.max_error);
  EXPECT_EQ(a.max_error, c.max_error);
  EXPECT_EQ(a.mean_error, c.mean_error);
  EXPECT_EQ(a.worst_sample, c.worst_sample);
  EXPECT_EQ(evaluator.measure(source_with(clip)).max_error, 0.0);
  // measure_sample on one sample agrees with the report's per-joint maximum at the worst sample.
  std::vector<Transformd> local(clip.num_joints());
  std::vector<double> errors(clip.num_joints());
  lossy(a.worst_time, local);
  evaluator.measure_sample(a.worst_sample, local, errors);
  EXPECT_EQ(errors[size_t(a.worst_joint)], a.max_error);
}

TEST(ErrorMetric, NonFiniteDecoderAndBadShapes) {
  const RawClip clip = random_clip(4, 5, 11);
  const ErrorReport report = measure_error(clip, source_with(clip, [](double, std::span<Transformd> out) {
                                             out[2].rotation.x = std::numeric_limits<double>::quiet_NaN();
                                           }));
  EXPECT_EQ(report.max_error, std::numeric_limits<double>::infinity());
  EXPECT_EQ(report.worst_joint, 2);
  RawClip broken = clip;
  broken.translations[1].pop_back();
  EXPECT_THROW(measure_error(broken, source_with(clip)), Error);
  broken = clip;
  broken.scales.pop_back();
  EXPECT_THROW(measure_error(broken, source_with(clip)), Error);
}

// On real clips (44 joints, several roots in one variant): the source against
// itself is exactly zero, and moving every root by 0.01 cm moves every vertex by
// exactly that, whatever the pose.
TEST(ErrorMetric, RealClips) {
  VELA_REQUIRE_DATA();
  for (const char* name : {"09_02.acl.sjson", "09_02_multi_root.acl.sjson", "121_10.acl.sjson"}) {
    SCOPED_TRACE(name);
    const RawClip clip = read_acl_sjson(testing::data_dir() + "/acl/" + name);
    EXPECT_EQ(measure_error(clip, source_with(clip)).max_error, 0.0);
    const ErrorReport moved = measure_error(clip, source_with(clip, [&](double, std::span<Transformd> out) {
                                              for (size_t j = 0; j < out.size(); ++j)
                                                if (clip.skeleton.parents[j] == kNoParent)
                                                  out[j].translation = out[j].translation + Vec3d{0, 0.01, 0};
                                            }));
    EXPECT_NEAR(moved.max_error, 0.01, 1e-9);
    EXPECT_NEAR(moved.mean_error, 0.01, 1e-9);
    for (double e : moved.per_joint_max) EXPECT_NEAR(e, 0.01, 1e-9);
  }
}

}  // namespace
}  // namespace vela
