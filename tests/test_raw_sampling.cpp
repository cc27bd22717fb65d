// sample_raw on hand-built clips: exact at sample times, slerp/lerp in between, clamped outside.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "vela/error.h"
#include "vela/raw_sampling.h"

namespace vela {
namespace {

double rotation_distance(Quatd a, Quatd b) { return std::min(length(a - b), length(a + b)); }

// A clip of `joints` chained joints with random rotations, translations and scales.
RawClip random_clip(size_t joints, uint32_t samples, double rate, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n;
  RawClip clip;
  clip.name = "random";
  clip.sample_rate = rate;
  clip.num_samples = samples;
  for (size_t j = 0; j < joints; ++j) {
    clip.skeleton.names.push_back(std::to_string(j));  // ("j" + ... trips g++ 12's -Wrestrict)
    clip.skeleton.parents.push_back(int32_t(j) - 1);
    clip.skeleton.bind_pose.emplace_back();
    clip.skeleton.vertex_distance.push_back(3.0);
    clip.rotations.emplace_back();
    clip.translations.emplace_back();
    clip.scales.emplace_back();
    for (uint32_t s = 0; s < samples; ++s) {
      Quatd q = normalize(Quatd{n(rng), n(rng), n(rng), n(rng)});
      // Every other sample on the far side of the double cover.
      if (s % 2) q = -q;
      clip.rotations[j].push_back(q);
      clip.translations[j].push_back({n(rng), n(rng), n(rng)});
      clip.scales[j].push_back({1 + 0.1 * n(rng), 1 + 0.1 * n(rng), 1 + 0.1 * n(rng)});
    }
  }
  clip.has_rotation.assign(joints, true);
  clip.has_translation.assign(joints, true);
  clip.has_scale.assign(joints, true);
  return clip;
}

TEST(RawSampling, SampleTimesReturnTheSamplesExactly) {
  for (double rate : {24.0, 30.0, 120.0, 29.97, 1.0 / 3.0}) {
    const RawClip clip = random_clip(5, 37, rate, 1);
    std::vector<Transformd> out(clip.num_joints());
    for (uint32_t s = 0; s < clip.num_samples; ++s) {
      sample_raw(clip, double(s) / rate, out);
      for (size_t j = 0; j < out.size(); ++j) {
        // Bit-exact, sign included: no slerp with a zero or unit weight.
        ASSERT_EQ(out[j].rotation.x, clip.rotations[j][s].x) << "rate " << rate << " sample " << s;
        ASSERT_EQ(out[j].rotation.w, clip.rotations[j][s].w) << "rate " << rate << " sample " << s;
        ASSERT_EQ(out[j].translation.y, clip.translations[j][s].y);
        ASSERT_EQ(out[j].scale.z, clip.scales[j][s].z);
      }
    }
  }
}

TEST(RawSampling, InterpolatesBetweenSamples) {
  const double rate = 30.0;
  const RawClip clip = random_clip(4, 20, rate, 2);
  std::vector<Transformd> out(clip.num_joints());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const uint32_t s = uint32_t(rng() % (clip.num_samples - 1));
    const double alpha = u(rng);
    sample_raw(clip, (s + alpha) / rate, out);
    for (size_t j = 0; j < out.size(); ++j) {
      const Quatd expected = slerp(clip.rotations[j][s], clip.rotations[j][s + 1], alpha);
      EXPECT_LT(rotation_distance(out[j].rotation, expected), 1e-9);
      EXPECT_NEAR(length(out[j].rotation), 1.0, 1e-14);
      EXPECT_LT(
          distance(out[j].translation, lerp(clip.translations[j][s], clip.translations[j][s + 1], alpha)),
          1e-9);
      EXPECT_LT(distance(out[j].scale, lerp(clip.scales[j][s], clip.scales[j][s + 1], alpha)), 1e-9);
      // Along the shortest arc: the angle to each neighbour splits the gap in proportion.
      const double gap = angle_between(clip.rotations[j][s], clip.rotations[j][s + 1]);
      EXPECT_NEAR(angle_between(clip.rotations[j][s], out[j].rotation), alpha * gap, 1e-7);
    }
  }
}

TEST(RawSampling, MidpointOfAKnownRotation) {
  RawClip clip = random_clip(1, 2, 10.0, 4);
  clip.rotations[0] = {Quatd::identity(), from_axis_angle(Vec3d{0, 1, 0}, 1.0)};
  clip.translations[0] = {Vec3d{0, 0, 0}, Vec3d{2, 4, 6}};
  std::vector<Transformd> out(1);
  sample_raw(clip, 0.05, out);
  EXPECT_LT(rotation_distance(out[0].rotation, from_axis_angle(Vec3d{0, 1, 0}, 0.5)), 1e-12);
  EXPECT_LT(distance(out[0].translation, Vec3d{1, 2, 3}), 1e-12);
  sample_raw(clip, 0.025, out);
  EXPECT_LT(rotation_distance(out[0].rotation, from_axis_angle(Vec3d{0, 1, 0}, 0.25)), 1e-12);
}

TEST(RawSampling, ClampsOutsideTheClipAndHandlesStaticPoses) {
  const RawClip clip = random_clip(3, 10, 24.0, 5);
  std::vector<Transformd> out(clip.num_joints());
  for (double t : {-1.0, -1e-300, double(NAN), 0.0}) {
    sample_raw(clip, t, out);
    EXPECT_EQ(out[1].rotation.x, clip.rotations[1][0].x) << t;
    EXPECT_EQ(out[1].translation.x, clip.translations[1][0].x) << t;
  }
  for (double t : {clip.duration(), clip.duration() + 1e-12, 100.0, double(INFINITY)}) {
    sample_raw(clip, t, out);
    EXPECT_EQ(out[2].rotation.w, clip.rotations[2][9].w) << t;
    EXPECT_EQ(out[2].scale.y, clip.scales[2][9].y) << t;
  }
  EXPECT_THROW(sample_raw(random_clip(2, 5, 30.0, 6), 0.0, out), Error) << "3 outputs for 2 joints";
  const RawClip pose = random_clip(2, 1, 30.0, 6);
  out.resize(2);
  for (double t : {0.0, 0.5, 10.0}) {
    sample_raw(pose, t, out);
    EXPECT_EQ(out[0].rotation.y, pose.rotations[0][0].y);
    EXPECT_EQ(out[1].translation.z, pose.translations[1][0].z);
  }
}

}  // namespace
}  // namespace vela
