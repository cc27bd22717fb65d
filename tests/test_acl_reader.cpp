// The ACL .acl.sjson reader: real files, every feature of the format on small
// hand-written clips, and hostile input (truncations, bad values, absurd sizes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "data_dir.h"
#include "text_edits.h"
#include "vela/error.h"
#include "vela/readers.h"

namespace vela {
namespace {

bool name_starts_with(const std::string& path, const std::string& prefix) {
  return std::filesystem::path(path).filename().string().rfind(prefix, 0) == 0;
}

using testing::with;

// The message of the vela::Error that parsing `text` throws ("" if none).
std::string parse_error(const std::string& text) {
  return testing::parse_error_of(parse_acl_sjson, text, "t.acl.sjson");
}

// A small clip using most of the format: comments of both kinds, keys out of
// order, a settings block, two roots, scale tracks, missing arrays and bones
// without tracks, optional commas, a track whose name comes last.
const std::string kSmallClip = R"(// a hand-written clip
version = 5
/* settings come before the clip here:
   top-level sections may be in any order */
settings = { algorithm_name = "uniformly_sampled" segmenting = { ideal_num_samples = 16 } }
clip = {
  sample_rate = 30   // Hz
  name = "small"
  num_samples = 3
}
bones = [
  { parent = "" name = "root" vertex_distance = 2.5
    bind_translation = [ 1, 2, 3 ] }
  { name = "child", parent = "root", bind_rotation = [ 0, 0, 0.7071067811865476, 0.7071067811865476 ],
    bind_scale = [ 2, 2, 2 ] }
  { name = "other_root" parent = "" }
]
tracks = [
  {
    rotations = [ [ 0, 0, 0, 1 ] [ 0, 0, 1, 0 ] [ 1, 0, 0, 0 ] ]
    scales = [ [ 1, 1, 1 ], [ 1, 2, 3 ], [ 0, -1, 4.5 ] ]
    name = "root"
  }
  { name = "child" translations = [ [ 0, 1, 0 ] [ 0, 2, 0 ] [ 0, 3.5e-1, -0 ] ] }
])";

TEST(AclReader, SmallClipReadsEveryField) {
  const RawClip c = parse_acl_sjson(kSmallClip, "small.acl.sjson");
  EXPECT_EQ(c.name, "small");
  EXPECT_EQ(c.num_samples, 3u);
  EXPECT_EQ(c.sample_rate, 30.0);
  ASSERT_EQ(c.num_joints(), 3u);
  EXPECT_EQ(c.skeleton.names, (std::vector<std::string>{"root", "child", "other_root"}));
  EXPECT_EQ(c.skeleton.parents, (std::vector<int32_t>{kNoParent, 0, kNoParent}));
  EXPECT_EQ(c.skeleton.num_roots(), 2u);
  EXPECT_EQ(c.skeleton.find("other_root"), 2);
  EXPECT_EQ(c.skeleton.find("nobody"), -1);
  EXPECT_EQ(c.skeleton.vertex_distance, (std::vector<double>{2.5, 3.0, 3.0}));  // 3 by default

  // root: animated rotation and scale, translation keeps its bind value.
  EXPECT_TRUE(c.has_rotation[0]);
  EXPECT_FALSE(c.has_translation[0]);
  EXPECT_TRUE(c.has_scale[0]);
  EXPECT_EQ(c.rotations[0][1].z, 1.0);
  EXPECT_EQ(c.rotations[0][2].x, 1.0);
  for (uint32_t s = 0; s < 3; ++s) EXPECT_EQ(c.translations[0][s].y, 2.0);
  EXPECT_EQ(c.scales[0][2].x, 0.0);
  EXPECT_EQ(c.scales[0][2].y, -1.0);
  EXPECT_EQ(c.scales[0][2].z, 4.5);

  // child: bind rotation and scale are kept, translation animated.
  EXPECT_FALSE(c.has_rotation[1]);
  EXPECT_TRUE(c.has_translation[1]);
  EXPECT_FALSE(c.has_scale[1]);
  EXPECT_NEAR(c.rotations[1][2].z, std::sqrt(0.5), 1e-15);
  EXPECT_EQ(c.scales[1][1].x, 2.0);
  EXPECT_EQ(c.translations[1][2].y, 0.35);

  // other_root: no track at all, so identity / zero / one, flags false.
  EXPECT_FALSE(c.has_rotation[2] || c.has_translation[2] || c.has_scale[2]);
  EXPECT_EQ(c.rotations[2][0].w, 1.0);
  EXPECT_EQ(c.translations[2][1].x, 0.0);
  EXPECT_EQ(c.scales[2][2].z, 1.0);

  const Transformd t = c.local(0, 2);
  EXPECT_EQ(t.rotation.x, 1.0);
  EXPECT_EQ(t.translation.z, 3.0);
  EXPECT_EQ(t.scale.z, 4.5);
  EXPECT_NEAR(c.duration(), 2.0 / 30.0, 1e-15);
  EXPECT_NO_THROW(c.validate("small"));
}

TEST(AclReader, SectionsInAnyOrder) {
  // tracks, then bones, then clip, then version.
  const std::string text = R"(
tracks = [ { name = "a" translations = [ [ 1, 2, 3 ] [ 4, 5, 6 ] ] } ]
bones = [ { name = "a" parent = "" } ]
clip = { num_samples = 2 sample_rate = 10 }
version = 1)";
  const RawClip c = parse_acl_sjson(text, "dir/order.acl.sjson");
  EXPECT_EQ(c.name, "order");  // no name: the file's stem
  EXPECT_EQ(c.translations[0][1].z, 6.0);
}

TEST(AclReader, BinaryExactValues) {
  // ACL writes the 64-bit pattern in hex; C99 hex floats are accepted too.
  const std::string text = R"(version = 4
clip = { name = "hex" num_samples = 2 sample_rate = "4038000000000000" is_binary_exact = true }
bones = [ { name = "a" parent = "" vertex_distance = "4008000000000000"
            bind_translation = [ "3FF0000000000000", "0x1.8p+1", "-0x1p-2" ] } ]
tracks = [ { name = "a"
  rotations = [ [ "0", "0", "0", "3FF0000000000000" ] [ "3FE6A09E667F3BCD", "0", "0", "3FE6A09E667F3BCD" ] ]
  scales = [ [ 1.5, 2, "C000000000000000" ] [ 1, 1, 1 ] ] } ]
)";
  const RawClip c = parse_acl_sjson(text, "hex");
  EXPECT_EQ(c.sample_rate, 24.0);
  EXPECT_EQ(c.skeleton.vertex_distance[0], 3.0);
  EXPECT_EQ(c.skeleton.bind_pose[0].translation.x, 1.0);
  EXPECT_EQ(c.skeleton.bind_pose[0].translation.y, 3.0);
  EXPECT_EQ(c.skeleton.bind_pose[0].translation.z, -0.25);
  EXPECT_EQ(c.translations[0][1].y, 3.0);
  EXPECT_EQ(c.rotations[0][0].w, 1.0);
  EXPECT_NEAR(c.rotations[0][1].x, std::sqrt(0.5), 1e-16);
  EXPECT_EQ(c.scales[0][0].z, -2.0);
  EXPECT_EQ(c.scales[0][0].x, 1.5);  // decimal numbers stay valid

  // Hex strings are only values when the clip says so.
  EXPECT_NE(parse_error(with(text, "is_binary_exact = true", "")).find("expected a number"),
            std::string::npos);
  // A NaN bit pattern is rejected like any non-finite value.
  EXPECT_NE(parse_error(with(text, "\"C000000000000000\"", "\"7FF8000000000000\"")).find("not finite"),
            std::string::npos);
  EXPECT_NE(parse_error(with(text, "\"C000000000000000\"", "\"C00000000000000000\"")).find("binary-exact"),
            std::string::npos);
}

TEST(AclReader, NearUnitQuaternionsAreNormalized) {
  const std::string text = R"(version = 1
clip = { num_samples = 1 sample_rate = 30 }
bones = [ { name = "a" parent = "" bind_rotation = [ 0, 0, 0, 1.0009 ] } ]
tracks = [ { name = "a" rotations = [ [ 0.6, 0, 0, 0.8004 ] ] } ]
)";
  const RawClip c = parse_acl_sjson(text, "q");
  EXPECT_NEAR(length(c.skeleton.bind_pose[0].rotation), 1.0, 1e-15);
  EXPECT_NEAR(length(c.rotations[0][0]), 1.0, 1e-15);
  EXPECT_NEAR(c.rotations[0][0].x, 0.6 / std::hypot(0.6, 0.8004), 1e-15);
  const std::string bad = parse_error(with(text, "0.8004", "0.9"));
  EXPECT_NE(bad.find("t.acl.sjson:4: bone 'a' rotation sample 0 is not a unit quaternion"), std::string::npos)
      << bad;
  const std::string bad_bind = parse_error(with(text, "1.0009", "1.1"));
  EXPECT_NE(bad_bind.find("t.acl.sjson:3: bone 'a': bind_rotation is not a unit quaternion"),
            std::string::npos)
      << bad_bind;
}

// Each malformed variant of kSmallClip, the message it must give and the line.
TEST(AclReader, MalformedVariantsNameFileLineAndProblem) {
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"parent = \"root\"", "parent = \"rooot\"", "t.acl.sjson:14: unknown parent 'rooot' of bone 'child'"},
      {"{ name = \"other_root\" parent = \"\" }", "{ name = \"other_root\" parent = \"child\" }",
       ""},  // valid
      {"{ parent = \"\" name = \"root\"", "{ parent = \"other_root\" name = \"root\"",
       "t.acl.sjson:12: parent 'other_root' of bone 'root' is listed after it"},
      {"name = \"other_root\" parent = \"\"", "name = \"child\" parent = \"\"",
       "t.acl.sjson:16: duplicate bone name 'child' (first on line 14)"},
      {"[ 1, 2, 3 ], [ 0, -1, 4.5 ]", "[ 1, 2, 3 ]",
       "t.acl.sjson:21: the array opened on line 21 has 2 scales, the clip has 3"},
      {"[ 0, 3.5e-1, -0 ] ]", "[ 0, 3.5e-1, -0 ] [ 1, 1, 1 ] ]",
       "t.acl.sjson:24: more translations than the clip's num_samples (3)"},
      {"[ 0, 3.5e-1, -0 ]", "[ 0, 3.5e-1 ]", "t.acl.sjson:24: expected 3 values, found 2"},
      {"[ 0, 3.5e-1, -0 ]", "[ 0, 3.5e-1, -0, 1 ]",
       "t.acl.sjson:24: expected 3 values in the array opened on line 24, found more"},
      {"num_samples = 3", "num_samples = 4000000000",
       "t.acl.sjson:9: num_samples = 4000000000 exceeds the limit"},
      {"num_samples = 3", "num_samples = 0", "t.acl.sjson:9: num_samples must be at least 1"},
      {"num_samples = 3", "num_samples = 2.5", "t.acl.sjson:9: num_samples = '2.5' is not a whole number"},
      {"num_samples = 3", "num_samples = -3", "is not a whole number"},
      {"num_samples = 3", "", "t.acl.sjson:6: clip has no num_samples"},
      {"sample_rate = 30", "sample_rate = 0", "t.acl.sjson:7: sample_rate must be in (0, 100000"},
      {"sample_rate = 30", "sample_rate = 1e9", "t.acl.sjson:7: sample_rate must be in"},
      {"sample_rate = 30", "sample_rate = nan", "t.acl.sjson:7: expected a number, found a word 'nan'"},
      {"sample_rate = 30", "sample_rate = -inf", "t.acl.sjson:7: value '-inf' is not finite"},
      {"[ 1, 2, 3 ] }", "[ 1, 1e999, 3 ] }", "t.acl.sjson:13: '1e999' is not a number"},
      {"[ 1, 2, 3 ] }", "[ 1, 2x, 3 ] }", "t.acl.sjson:13: '2x' is not a number"},
      {"[ 0, 0, 1, 0 ]", "[ 0, 0, 2, 0 ]",
       "t.acl.sjson:20: bone 'root' rotation sample 1 is not a unit quaternion"},
      {"name = \"child\" translations", "name = \"ghost\" translations",
       "t.acl.sjson:24: track 'ghost' names no bone"},
      {"name = \"child\" translations", "name = \"root\" translations",
       "t.acl.sjson:24: second track for bone 'root'"},
      {"version = 5", "version = 6", "t.acl.sjson:2: unsupported ACL file version 6"},
      {"version = 5", "", "no 'version'"},
      {"name = \"small\"", "name = \"small\" name = \"again\"", "t.acl.sjson:8: duplicate key 'name'"},
      {"name = \"small\"", "name = \"small", "t.acl.sjson:8: unterminated string"},
      {"/* settings", "/ settings", "t.acl.sjson:3: unexpected character '/'"},
      {"name = \"small\"", "name = \"small\" additive_format = \"relative\"",
       "t.acl.sjson:8: additive clips (additive_format = \"relative\") are not supported"},
      {"clip = {", "clip = [", "t.acl.sjson:6: expected '{', found '[' '['"},
      {"name = \"root\"\n", "name = \"root\" = \n", "t.acl.sjson:22: expected a key or '}', found '=' '='"},
      {"{ name = \"other_root\" parent = \"\" }", "{ parent = \"\" }", "t.acl.sjson:16: bone has no name"},
      {"{ name = \"other_root\" parent = \"\" }", "{ name = \"other_root\" }",
       "bone 'other_root' has no parent"},
  };
  for (const Case& c : cases) {
    const std::string message = parse_error(with(kSmallClip, c.from, c.to));
    if (c.message.empty()) {
      EXPECT_EQ(message, "") << c.to;
    } else {
      EXPECT_NE(message.find(c.message), std::string::npos) << "variant: " << c.to << "\n got: " << message;
    }
  }
}

TEST(AclReader, CyclesAreReportedAsCycles) {
  const std::string text = R"(version = 1
clip = { num_samples = 1 sample_rate = 30 }
bones = [ { name = "r" parent = "" } { name = "a" parent = "b" } { name = "b" parent = "a" } ]
tracks = [ ]
)";
  const std::string message = parse_error(text);
  EXPECT_NE(message.find("t.acl.sjson:3: bone hierarchy has a cycle: 'a' -> 'b' -> 'a'"), std::string::npos)
      << message;
  const std::string self = parse_error(with(text, "parent = \"b\" }", "parent = \"a\" }"));
  EXPECT_NE(self.find("cycle: 'a' -> 'a'"), std::string::npos) << self;
}

TEST(AclReader, EveryTruncationThrowsVelaError) {
  // kSmallClip ends with its last ']', so every proper prefix is incomplete.
  ASSERT_EQ(kSmallClip.back(), ']');
  for (size_t n = 0; n < kSmallClip.size(); ++n) {
    try {
      parse_acl_sjson(std::string_view(kSmallClip).substr(0, n), "cut");
      ADD_FAILURE() << "prefix of " << n << " bytes was accepted";
    } catch (const Error&) {
    }
  }
}

TEST(AclReader, SizesAreCheckedBeforeAllocating) {
  // 44 bones x 16M samples is over kMaxValues; 1 bone x 8M samples is over the
  // values a 200-byte file could describe. Neither may allocate.
  std::string bones = "bones = [ { name = \"b0\" parent = \"\" }";
  for (int i = 1; i < 44; ++i) {
    bones += " { name = \"b";
    bones += std::to_string(i);
    bones += "\" parent = \"b0\" }";
  }
  bones += " ]\n";
  const std::string many =
      "version = 1\nclip = { num_samples = 16000000 sample_rate = 30 }\n" + bones + "tracks = [ ]\n";
  EXPECT_NE(parse_error(many).find("exceed the limit of 536870912 values"), std::string::npos)
      << parse_error(many);
  const std::string one = R"(version = 1
clip = { num_samples = 8000000 sample_rate = 30 }
bones = [ { name = "a" parent = "" } ]
tracks = [ ])";
  EXPECT_NE(parse_error(one).find("more values than the file's"), std::string::npos) << parse_error(one);
  // A long but honest track is fine: its reservation follows the text.
  std::string rows;
  for (int i = 0; i < 1000; ++i) {
    rows += '[';
    rows += std::to_string(i);
    rows += " 0 0]";
  }
  const RawClip c = parse_acl_sjson(
      "version = 1 clip = { num_samples = 1000 sample_rate = 30 } bones = [ { name = \"a\" parent = \"\" } ] "
      "tracks = [ { name = \"a\" translations = [" +
          rows + "] } ]",
      "long");
  EXPECT_EQ(c.translations[0][999].x, 999.0);
}

TEST(AclReader, DeepNestingIsRejectedNotOverflowed) {
  const std::string deep = "version = 1\nsettings = " + std::string(100000, '[') + std::string(100000, ']');
  EXPECT_NE(parse_error(deep).find("nesting deeper than"), std::string::npos);
}

TEST(AclReader, GarbageNeverCrashes) {
  // Overwrite bytes of a valid clip with characters that matter to the lexer.
  const char kNasty[] = {'{', '}', '[', ']', '=', '"', '/', '*', '-', '.', 'e', 'x', '\n', '\0', char(0xff)};
  uint32_t state = 12345;
  for (int round = 0; round < 3000; ++round) {
    std::string text = kSmallClip;
    for (int k = 0; k < 3; ++k) {
      state = state * 1664525u + 1013904223u;
      const size_t at = (state >> 8) % text.size();
      text[at] = kNasty[(state >> 4) % sizeof kNasty];
    }
    try {
      const RawClip c = parse_acl_sjson(text, "fuzz");
      c.validate("fuzz");
    } catch (const Error&) {
    }
  }
}

// ---- the shared data ------------------------------------------------------

TEST(AclReader, EverySharedSkeletalClipLoads) {
  VELA_REQUIRE_DATA();
  const std::map<std::string, uint32_t> samples = {
      {"104_30", 273}, {"13_07", 291}, {"49_09", 384}, {"49_15", 190}, {"81_18", 230}, {"81_18_looping", 230},
      {"09_02", 26},   {"121_10", 1},  {"90_10", 1},   {"81_16", 2},   {"82_01", 2},   {"82_18", 2}};
  size_t loaded = 0;
  for (const std::string& path : testing::data_files("acl", ".acl.sjson")) {
    const std::string stem = std::filesystem::path(path).filename().string();
    if (name_starts_with(path, "track_list") || name_starts_with(path, "no_output") ||
        name_starts_with(path, "format_reference"))
      continue;
    SCOPED_TRACE(path);
    const RawClip c = read_acl_sjson(path);
    EXPECT_EQ(c.num_joints(), 44u);
    EXPECT_EQ(c.sample_rate, 24.0);
    EXPECT_GE(c.num_samples, 1u);
    const auto it = samples.find(stem.substr(0, stem.size() - std::string(".acl.sjson").size()));
    if (it != samples.end()) {
      EXPECT_EQ(c.num_samples, it->second);
    }
    EXPECT_NO_THROW(c.validate(path));
    EXPECT_EQ(c.skeleton.num_roots(), name_starts_with(path, "09_02_multi_root") ? 3u : 1u);
    ++loaded;
  }
  EXPECT_EQ(loaded, 22u);
}

TEST(AclReader, SharedClipValuesMatchTheText) {
  VELA_REQUIRE_DATA();
  const RawClip c = read_acl_sjson(testing::data_dir() + "/acl/09_02.acl.sjson");
  EXPECT_EQ(c.name, "09_02");
  EXPECT_EQ(c.skeleton.names[1], "hip");
  EXPECT_EQ(c.skeleton.parents[2], 1);
  // bind_rotation = [ -0.7071067811865475, -0.0, 0.0, 0.7071067811865476 ] (normalized: 1 ulp-level change).
  EXPECT_NEAR(c.skeleton.bind_pose[0].rotation.x, -0.7071067811865475, 1e-15);
  // abdomen: bind_translation = [ 0.0, 20.688100814819336, -0.731516122817993 ]
  EXPECT_EQ(c.skeleton.bind_pose[2].translation.y, 20.688100814819336);
  EXPECT_EQ(c.skeleton.vertex_distance[3], 3.0);
}

TEST(AclReader, ScaleVariantsCarryScaleTracks) {
  VELA_REQUIRE_DATA();
  for (const char* name : {"09_02_with_scale", "09_02_with_zero_scale", "09_02_with_rising_scale"}) {
    const RawClip c = read_acl_sjson(testing::data_dir() + "/acl/" + name + ".acl.sjson");
    size_t with_scale = 0;
    for (size_t j = 0; j < c.num_joints(); ++j) with_scale += c.has_scale[j];
    EXPECT_GE(with_scale, 1u) << name;
  }
  EXPECT_FALSE(read_acl_sjson(testing::data_dir() + "/acl/09_02.acl.sjson").has_scale[0]);
}

TEST(AclReader, TrackListsAreRejectedWithAClearMessage) {
  VELA_REQUIRE_DATA();
  size_t rejected = 0;
  for (const std::string& path : testing::data_files("acl", ".acl.sjson")) {
    if (!name_starts_with(path, "track_list") && !name_starts_with(path, "no_output")) continue;
    SCOPED_TRACE(path);
    try {
      read_acl_sjson(path);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(path + ":", 0), 0u) << m;
      if (name_starts_with(path, "no_output_transform")) {
        EXPECT_NE(m.find("clip has no bones"), std::string::npos) << m;
      } else {
        EXPECT_NE(m.find("ACL scalar track lists are not skeletal clips"), std::string::npos) << m;
      }
    }
    ++rejected;
  }
  EXPECT_EQ(rejected, 9u);
  // The format reference documents both kinds in one file; its clip part is inconsistent.
  EXPECT_THROW(read_acl_sjson(testing::data_dir() + "/acl/format_reference.acl.sjson"), Error);
}

// ---- files ---------------------------------------------------------------

TEST(ReadClip, DispatchesByExtensionAndBoundsFileSize) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vela_readers_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string clip = (dir / "x.ACL.SJSON").string();
  std::ofstream(clip) << kSmallClip;
  EXPECT_EQ(read_clip(clip).num_joints(), 3u);
  EXPECT_NE(std::string(read_text_file(clip)).size(), 0u);
  try {
    read_text_file(clip, 10);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the limit of 10 bytes"), std::string::npos) << e.what();
  }
  // A sparse file just over kMaxFileBytes is refused from its size, without reading.
  const std::string huge = (dir / "huge.acl.sjson").string();
  std::ofstream(huge).close();
  std::filesystem::resize_file(huge, kMaxFileBytes + 1);
  EXPECT_THROW(read_clip(huge), Error);
  EXPECT_THROW(read_clip((dir / "missing.bvh").string()), Error);
  EXPECT_THROW(read_clip(dir.string() + "/x.txt"), Error);
  EXPECT_THROW(read_acl_sjson(dir.string()), Error);  // a directory
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vela
