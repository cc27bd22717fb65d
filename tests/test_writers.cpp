// Export writers: ACL sjson round-trips exactly through the reader, BVH within
// rounding of its decimal degrees; `vela export` writes what the runtime decodes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>

#include "vela/compress.h"
#include "vela/error.h"
#include "vela/readers.h"
#include "vela/runtime.h"
#include "vela/synthetic.h"
#include "vela/vela_file.h"
#include "vela/writers.h"

namespace vela {
namespace {

namespace fs = std::filesystem;

RawClip small_clip() {
  SyntheticClipSettings settings;
  settings.joints = 7;
  settings.samples = 12;
  settings.sample_rate = 24.0;
  RawClip clip = make_synthetic_clip(settings);
  clip.name = "small";
  return clip;
}

RawClip with_scale(RawClip clip) {
  clip.has_scale[2] = true;
  for (uint32_t i = 0; i < clip.num_samples; ++i) clip.scales[2][i] = {1.0 + 0.01 * i, -0.5, 0.0};
  return clip;
}

bool same_bits(double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); }

void expect_identical(const RawClip& a, const RawClip& b) {
  ASSERT_EQ(a.num_joints(), b.num_joints());
  ASSERT_EQ(a.num_samples, b.num_samples);
  EXPECT_EQ(a.sample_rate, b.sample_rate);
  EXPECT_EQ(a.skeleton.names, b.skeleton.names);
  EXPECT_EQ(a.skeleton.parents, b.skeleton.parents);
  EXPECT_EQ(a.has_rotation, b.has_rotation);
  EXPECT_EQ(a.has_translation, b.has_translation);
  EXPECT_EQ(a.has_scale, b.has_scale);
  for (size_t j = 0; j < a.num_joints(); ++j) {
    EXPECT_EQ(a.skeleton.vertex_distance[j], b.skeleton.vertex_distance[j]);
    // The reader renormalizes every quaternion, which may move its last bit: rotations
    // come back within an ulp or two, everything else bit for bit.
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(a.skeleton.bind_pose[j].rotation[c], b.skeleton.bind_pose[j].rotation[c], 1e-15);
    for (uint32_t i = 0; i < a.num_samples; ++i) {
      for (int c = 0; c < 4; ++c)
        ASSERT_NEAR(a.rotations[j][i][c], b.rotations[j][i][c], 1e-15) << j << " " << i;
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(same_bits(a.translations[j][i][c], b.translations[j][i][c])) << j << " " << i;
        ASSERT_TRUE(same_bits(a.scales[j][i][c], b.scales[j][i][c])) << j << " " << i;
      }
    }
  }
}

fs::path temp_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  return folder;
}

TEST(AclWriter, RoundTripsBitExactlyThroughTheReader) {
  const RawClip clip = with_scale(small_clip());
  expect_identical(clip, parse_acl_sjson(format_acl_sjson(clip), "memory.acl.sjson"));
}

TEST(AclWriter, RoundTripsThroughAFile) {
  const fs::path folder = temp_folder("vela_acl_writer");
  const std::string path = (folder / "small.acl.sjson").string();
  const RawClip clip = small_clip();
  write_acl_sjson(clip, path);
  expect_identical(clip, read_clip(path));
  fs::remove_all(folder);
}

TEST(AclWriter, EscapesNames) {
  RawClip clip = small_clip();
  clip.skeleton.names[1] = "a \"quoted\" \\ name";
  const RawClip back = parse_acl_sjson(format_acl_sjson(clip), "memory.acl.sjson");
  EXPECT_EQ(back.skeleton.names[1], clip.skeleton.names[1]);
}

// Angle between two rotations, radians (about 2·|a ∓ b| when small; acos would lose
// half the digits near 1).
double angle_between(Quatd a, Quatd b) { return 2.0 * std::min(length(a - b), length(a + b)); }

void expect_close_by_name(const RawClip& original, const RawClip& back, double tolerance) {
  ASSERT_EQ(original.num_joints(), back.num_joints());
  ASSERT_EQ(original.num_samples, back.num_samples);
  EXPECT_NEAR(back.sample_rate, original.sample_rate, 1e-9);
  for (size_t j = 0; j < original.num_joints(); ++j) {
    const int32_t k = back.skeleton.find(original.skeleton.names[j]);
    ASSERT_GE(k, 0) << original.skeleton.names[j];
    const int32_t p = original.skeleton.parents[j];
    const int32_t q = back.skeleton.parents[size_t(k)];
    EXPECT_EQ(p == kNoParent ? "" : original.skeleton.names[size_t(p)],
              q == kNoParent ? "" : back.skeleton.names[size_t(q)]);
    for (uint32_t i = 0; i < original.num_samples; ++i) {
      EXPECT_LT(angle_between(original.rotations[j][i], back.rotations[size_t(k)][i]), tolerance)
          << j << " " << i;
      EXPECT_LT(distance(original.translations[j][i], back.translations[size_t(k)][i]), tolerance)
          << j << " " << i;
    }
  }
}

TEST(BvhWriter, RoundTripsThroughTheReader) {
  const RawClip clip = small_clip();
  const RawClip back = parse_bvh(format_bvh(clip), "memory.bvh");
  expect_close_by_name(clip, back, 1e-9);
  for (size_t j = 0; j < back.num_joints(); ++j) {
    EXPECT_TRUE(back.has_rotation[j]);
    EXPECT_TRUE(back.has_translation[j]) << "every joint has 6 channels";
  }
}

TEST(BvhWriter, HandlesGimbalLockAndHalfTurns) {
  RawClip clip = small_clip();
  const double h = std::sqrt(0.5);
  const Quatd hard[] = {{0, h, 0, h},
                        {0, -h, 0, h},
                        {0.5, 0.5, 0.5, 0.5},
                        {1, 0, 0, 0},
                        {0, 0, 1, 0},
                        {0, 1, 0, 0},
                        normalize(Quatd(0.3, h, -0.3, h))};
  for (uint32_t i = 0; i < clip.num_samples; ++i) clip.rotations[1][i] = hard[i % std::size(hard)];
  expect_close_by_name(clip, parse_bvh(format_bvh(clip), "memory.bvh"), 1e-7);
}

TEST(BvhWriter, RefusesScaleUnlessDropped) {
  const RawClip clip = with_scale(small_clip());
  EXPECT_TRUE(has_non_unit_scale(clip));
  try {
    format_bvh(clip);
    ADD_FAILURE() << "wrote scale to BVH";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("BVH cannot store scale"), std::string::npos) << e.what();
  }
  const RawClip back = parse_bvh(format_bvh(clip, true), "memory.bvh");
  expect_close_by_name(clip, back, 1e-9);
}

TEST(BvhWriter, RefusesNamesThatAreNotWords) {
  RawClip clip = small_clip();
  clip.skeleton.names[3] = "left hand";
  EXPECT_THROW(format_bvh(clip), Error);
}

TEST(BvhWriter, WritesSeveralRoots) {
  RawClip clip = small_clip();
  clip.skeleton.parents[4] = kNoParent;
  clip.skeleton.parents[5] = 4;
  clip.skeleton.parents[6] = 4;
  const RawClip back = parse_bvh(format_bvh(clip), "memory.bvh");
  EXPECT_EQ(back.skeleton.num_roots(), 2u);
  expect_close_by_name(clip, back, 1e-9);
}

TEST(DecodeToRaw, SamplesTheReferenceAtEverySourceSample) {
  const RawClip source = small_clip();
  CompressSettings settings;
  settings.codec = Codec::velocity;
  settings.variant = default_variant(settings.codec);
  const CompressedClip clip = compress(source, settings).clip;
  const RawClip decoded = decode_to_raw(clip);
  std::vector<Transformd> pose(clip.num_joints());
  for (uint32_t i = 0; i < clip.num_samples; i += 5) {
    sample_reference(clip, double(i) / clip.sample_rate, pose);
    for (size_t j = 0; j < clip.num_joints(); ++j) {
      EXPECT_EQ(decoded.rotations[j][i].w, pose[j].rotation.w);
      EXPECT_EQ(decoded.translations[j][i].y, pose[j].translation.y);
    }
  }
  // Exported decoded motion reads back exactly.
  expect_identical(decoded, parse_acl_sjson(format_acl_sjson(decoded), "decoded.acl.sjson"));
}

int run(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()); }

TEST(ExportCommand, WritesTheDecodedClipAndNeverItsInput) {
  const fs::path folder = temp_folder("vela_export_cmd");
  const RawClip source = small_clip();
  CompressSettings settings;
  settings.codec = Codec::velocity_chained;
  settings.variant = default_variant(settings.codec);
  const CompressedClip clip = compress(source, settings).clip;
  const std::string in = (folder / "clip.vela").string();
  save_vela(in, clip);
  const std::string cli = VELA_CLI_PATH;
  const std::string acl = (folder / "out.acl.sjson").string();
  const std::string bvh = (folder / "out.bvh").string();
  ASSERT_EQ(run(cli + " export " + in + " -o " + acl), 0);
  ASSERT_EQ(run(cli + " export " + in + " -o " + bvh), 0);
  expect_identical(decode_to_raw(clip), read_clip(acl));
  expect_close_by_name(decode_to_raw(clip), read_clip(bvh), 1e-7);
  EXPECT_NE(run(cli + " export " + acl + " -o " + acl), 0) << "refuses to overwrite its input";
  EXPECT_NE(run(cli + " export " + in + " -o " + (folder / "x.txt").string()), 0);
  EXPECT_NO_THROW(read_clip(acl)) << "the input was not touched";
  fs::remove_all(folder);
}

}  // namespace
}  // namespace vela
