// Degenerate motion through compress → save → load → sample: every case meets
// the bound (measured here through the run-time sampler on the loaded file) or
// fails with a message saying why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "vela/compress.h"
#include "vela/decode.h"
#include "vela/error.h"
#include "vela/error_metric.h"
#include "vela/runtime.h"
#include "vela/vela_file.h"

namespace vela {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool quick() {
  const char* v = std::getenv("VELA_TEST_QUICK");
  return v && std::string(v) != "0";
}

struct Motion {
  std::function<Quatd(uint32_t joint, uint32_t sample)> rotation = [](uint32_t, uint32_t) { return Quatd(); };
  std::function<Vec3d(uint32_t joint, uint32_t sample)> translation = [](uint32_t j, uint32_t) {
    return j == 0 ? Vec3d{0, 0, 0} : Vec3d{0, 10, 0};
  };
  std::function<Vec3d(uint32_t joint, uint32_t sample)> scale = [](uint32_t, uint32_t) {
    return Vec3d{1, 1, 1};
  };
};

// A chain of `joints` joints, 10 units apart.
RawClip make_clip(const std::string& name, uint32_t joints, uint32_t samples, double rate, const Motion& m) {
  RawClip c;
  c.name = name;
  c.sample_rate = rate;
  c.num_samples = samples;
  for (uint32_t j = 0; j < joints; ++j) {
    c.skeleton.names.push_back("j" + std::to_string(j));
    c.skeleton.parents.push_back(int32_t(j) - 1);
    c.skeleton.bind_pose.push_back(Transformd(Quatd(), j == 0 ? Vec3d{} : Vec3d{0, 10, 0}, Vec3d{1, 1, 1}));
    c.skeleton.vertex_distance.push_back(3.0);
    std::vector<Quatd> r(samples);
    std::vector<Vec3d> t(samples), s(samples);
    for (uint32_t i = 0; i < samples; ++i)
      r[i] = m.rotation(j, i), t[i] = m.translation(j, i), s[i] = m.scale(j, i);
    c.rotations.push_back(std::move(r));
    c.translations.push_back(std::move(t));
    c.scales.push_back(std::move(s));
  }
  c.has_rotation.assign(joints, true);
  c.has_translation.assign(joints, true);
  c.has_scale.assign(joints, true);
  return c;
}

// compress → save → load; the loaded clip must meet the bound through the runtime.
void check_round_trip(const RawClip& source, Codec codec) {
  CompressSettings settings;
  settings.codec = codec;
  settings.variant = default_variant(codec);
  CompressResult result;
  ASSERT_NO_THROW(result = compress(source, settings)) << source.name << " " << codec_name(codec);
  EXPECT_LE(result.error.max_error, settings.error) << source.name << " " << codec_name(codec);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("vela_degenerate_" + source.name + "_" + codec_name(codec) + ".vela"))
                               .string();
  save_vela(path, result.clip);
  const CompressedClip loaded = load_vela(path);
  std::filesystem::remove(path);
  Context context(loaded);
  std::vector<Transformf> pose(loaded.num_joints());
  const ErrorReport check = measure_error(
      source,
      [&](double time, std::span<Transformd> out) {
        sample(context, time, std::span<Transformf>(pose));
        for (size_t j = 0; j < out.size(); ++j) out[j] = Transformd(pose[j]);
      },
      settings.shell);
  EXPECT_LE(check.max_error, settings.error) << source.name << " " << codec_name(codec);
}

void check_all_codecs(const RawClip& source) {
  for (const Codec codec : {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe})
    check_round_trip(source, codec);
}

TEST(CompressDegenerate, HalfTurnBetweenTwoSamples) {
  Motion m;
  m.rotation = [](uint32_t j, uint32_t s) {
    return j == 1 && s >= 10 ? from_axis_angle(Vec3d{0, 1, 0}, kPi) : Quatd();
  };
  check_all_codecs(make_clip("half_turn", 3, 30, 30, m));
}

TEST(CompressDegenerate, SignFlipsBetweenSamples) {
  Motion m;
  m.rotation = [](uint32_t j, uint32_t s) {
    const Quatd q = from_axis_angle(normalize(Vec3d{1, 2, 3}), 0.05 * s + 0.1 * j);
    return s % 2 ? -q : q;
  };
  check_all_codecs(make_clip("sign_flips", 3, 60, 30, m));
}

TEST(CompressDegenerate, ExactlyZeroRotationAndConstantTracks) {
  Motion m;
  m.rotation = [](uint32_t j, uint32_t) {
    return j == 2 ? from_axis_angle(Vec3d{0, 0, 1}, 0.7) : Quatd(0, 0, 0, 1);
  };
  m.translation = [](uint32_t j, uint32_t) { return Vec3d{0, j == 0 ? 5.0 : 10.0, 0}; };
  const RawClip clip = make_clip("still", 3, 40, 30, m);
  check_all_codecs(clip);
  const CompressResult r = compress(clip, CompressSettings{});
  EXPECT_EQ(r.clip.total_keys(), 0u);  // nothing moves: no keys at all
  EXPECT_EQ(r.clip.rotations[0].kind, TrackKind::bind);
  EXPECT_EQ(r.clip.rotations[2].kind, TrackKind::constant);
  EXPECT_EQ(r.clip.translations[0].kind, TrackKind::constant);
}

TEST(CompressDegenerate, SpinFasterThanHalfATurnPerSample) {
  // 0.6 turns per sample: the shortest path between samples turns 0.4 turns the other
  // way, and two samples apart it would turn 0.8 turns (more than half a turn) again.
  Motion m;
  m.rotation = [](uint32_t j, uint32_t s) {
    return j == 1 ? from_axis_angle(Vec3d{0, 0, 1}, 0.6 * 2 * kPi * s) : Quatd();
  };
  const RawClip clip = make_clip("fast_spin", 3, 40, 30, m);
  check_all_codecs(clip);
  CompressSettings settings;
  settings.codec = Codec::velocity;
  settings.variant = default_variant(settings.codec);
  const CompressResult r = compress(clip, settings);
  EXPECT_EQ(r.clip.rotations[1].num_keys, clip.num_samples);  // a key at every sample
}

TEST(CompressDegenerate, ZeroAndNegativeScale) {
  Motion m;
  m.rotation = [](uint32_t j, uint32_t s) { return from_axis_angle(Vec3d{1, 0, 0}, 0.02 * s * (j + 1)); };
  m.scale = [](uint32_t j, uint32_t s) {
    return j == 1 ? Vec3d{1.0 - s / 20.0, 1.0, s == 20 ? 0.0 : 1.0} : Vec3d{1, 1, 1};
  };
  check_all_codecs(make_clip("signed_scale", 3, 41, 30, m));
}

TEST(CompressDegenerate, OneAndTwoSampleClips) {
  Motion m;
  m.rotation = [](uint32_t j, uint32_t s) { return from_axis_angle(Vec3d{0, 1, 0}, 1.3 * s + 0.2 * j); };
  check_all_codecs(make_clip("one_sample", 3, 1, 30, m));
  check_all_codecs(make_clip("two_samples", 3, 2, 30, m));
}

TEST(CompressDegenerate, AnHourAt120HzForThreeJoints) {
  const uint32_t samples = quick() ? 120 * 600 : 120 * 3600;
  Motion m;
  m.rotation = [](uint32_t j, uint32_t s) {
    const double t = s / 120.0;
    return quat_exp(Vec3d{0.5 * std::sin(0.7 * t + j), 0.3 * std::cos(0.31 * t), 0.2 * std::sin(1.3 * t)});
  };
  m.translation = [](uint32_t j, uint32_t s) {
    return j == 0 ? Vec3d{std::fmod(s / 120.0, 100.0), 0, 0} : Vec3d{0, 10, 0};
  };
  const RawClip clip = make_clip("hour", 3, samples, 120, m);
  check_round_trip(clip, Codec::velocity_chained);
}

TEST(CompressDegenerate, UnreachableBoundFailsWithAMessage) {
  Motion m;
  m.translation = [](uint32_t j, uint32_t s) {
    return j == 0 && s == 0 ? Vec3d{1e25, 0, 0} : Vec3d{0, 10, 0};
  };
  const RawClip clip = make_clip("huge", 2, 10, 30, m);
  try {
    compress(clip, CompressSettings{});
    FAIL() << "expected vela::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("huge"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("j0"), std::string::npos) << e.what();
  }
}

TEST(CompressDegenerate, BadSettingsAreRejected) {
  const RawClip clip = make_clip("settings", 2, 10, 30, Motion{});
  CompressSettings s;
  s.error = 0;
  EXPECT_THROW(compress(clip, s), Error);
  s = {};
  s.codec = Codec::keyframe;
  s.variant = Variant::slerp180_poly7;
  EXPECT_THROW(compress(clip, s), Error);
  s = {};
  s.anchor_keys = 0;
  EXPECT_THROW(compress(clip, s), Error);
}

TEST(CompressDegenerate, ChainedSeekEqualsSequentialDecode) {
  Motion m;
  m.rotation = [](uint32_t j, uint32_t s) {
    return quat_exp(
        Vec3d{0.9 * std::sin(0.21 * s + j), 0.4 * std::cos(0.13 * s), 0.3 * std::sin(0.05 * s * s)});
  };
  CompressSettings settings;
  settings.codec = Codec::velocity_chained;
  settings.anchor_keys = 4;
  const CompressResult r = compress(make_clip("seek", 4, 300, 30, m), settings);
  for (uint32_t j = 0; j < r.clip.num_joints(); ++j) {
    RotationSegment previous;
    bool have = false;
    for (uint32_t f = 0; f < r.clip.num_samples; ++f) {
      const RotationSegment seek = decode_rotation_segment(r.clip, j, f);
      const RotationSegment next = decode_rotation_segment(r.clip, j, f, have ? &previous : nullptr);
      ASSERT_EQ(std::memcmp(&seek.q, &next.q, sizeof seek.q), 0) << j << " " << f;
      ASSERT_EQ(seek.speed, next.speed);
      previous = next;
      have = true;
    }
  }
}

}  // namespace
}  // namespace vela
