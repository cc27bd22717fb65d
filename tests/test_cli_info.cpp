// `vela info`: runs the built tool, checks its exit status, JSON keys and values.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "data_dir.h"

namespace {

struct ToolRun {
  int status = -1;  // exit code
  std::string output;
};

// Runs `vela ARGS` through the shell, capturing stdout (and stderr if asked).
ToolRun run_vela(const std::string& args, bool with_stderr = false) {
  const std::string command =
      std::string("'") + VELA_CLI_PATH + "' " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  ToolRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The number after "key": in a flat JSON object, or NaN if the key is absent.
double json_number(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + key.size() + 4, nullptr);
}

std::string temp_file(const std::string& name, const std::string& contents) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("vela_cli_info_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << contents;
  return path.string();
}

TEST(CliInfo, JsonForARealAclClip) {
  VELA_REQUIRE_DATA();
  const ToolRun r = run_vela("info --json '" + vela::testing::data_dir() + "/acl/49_09.acl.sjson'");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string& j = r.output;
  EXPECT_EQ(j.front(), '{');
  EXPECT_EQ(j.substr(j.size() - 2), "}\n");
  EXPECT_NE(j.find("\"name\": \"49_09\""), std::string::npos) << j;
  EXPECT_EQ(json_number(j, "joints"), 44);
  EXPECT_EQ(json_number(j, "roots"), 1);
  EXPECT_EQ(json_number(j, "samples"), 384);
  EXPECT_EQ(json_number(j, "sample_rate"), 24);
  EXPECT_NEAR(json_number(j, "duration"), 383.0 / 24.0, 1e-12);
  // Every joint has each kind of track, counted once as animated or constant.
  for (const char* kind : {"rotations", "translations", "scales"})
    EXPECT_EQ(
        json_number(j, std::string("animated_") + kind) + json_number(j, std::string("constant_") + kind), 44)
        << kind;
  EXPECT_GT(json_number(j, "animated_rotations"), 0);
  EXPECT_EQ(json_number(j, "animated_scales"), 0);  // this clip has no scale tracks
}

TEST(CliInfo, JsonForABvhFileAndScaledClip) {
  VELA_REQUIRE_DATA();
  const ToolRun bvh = run_vela("info --json '" + vela::testing::data_dir() + "/bvh/131_01.bvh'");
  ASSERT_EQ(bvh.status, 0) << bvh.output;
  EXPECT_EQ(json_number(bvh.output, "joints"), 31);
  EXPECT_EQ(json_number(bvh.output, "samples"), 994);
  EXPECT_EQ(json_number(bvh.output, "sample_rate"), 120);
  EXPECT_EQ(json_number(bvh.output, "animated_translations"), 1);  // only the root moves
  const ToolRun scaled =
      run_vela("info --json '" + vela::testing::data_dir() + "/acl/09_02_with_scale.acl.sjson'");
  ASSERT_EQ(scaled.status, 0);
  EXPECT_GE(json_number(scaled.output, "animated_scales"), 1);
  EXPECT_EQ(json_number(scaled.output, "roots"), 1);
}

TEST(CliInfo, TextOutputOnAHandWrittenClip) {
  const std::string path = temp_file("two_roots.acl.sjson", R"(version = 1
clip = { name = "tiny" num_samples = 3 sample_rate = 10 }
bones = [ { name = "a" parent = "" } { name = "b" parent = "" } ]
tracks = [ { name = "a" rotations = [ [0 0 0 1] [0 0 0 -1] [0 0 0 1] ] translations = [ [0 0 0] [1 0 0] [0 0 0] ] } ]
)");
  const ToolRun r = run_vela("info '" + path + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("clip 'tiny'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("joints       2 (2 roots)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("samples      3 at 10 Hz, 0.2 s"), std::string::npos) << r.output;
  // q and -q are the same rotation: constant. The translation moves.
  EXPECT_NE(r.output.find("rotation     0 / 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("translation  1 / 1"), std::string::npos) << r.output;
  const ToolRun j = run_vela("info '" + path + "' --json");
  EXPECT_EQ(json_number(j.output, "constant_rotations"), 2);
  std::filesystem::remove(path);
}

TEST(CliInfo, BadInputFailsWithAMessageOnStderr) {
  const std::string bad =
      temp_file("bad.acl.sjson", "version = 1\nclip = { num_samples = 4000000000 sample_rate = 30 }\n");
  const ToolRun r = run_vela("info --json '" + bad + "'", true);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("vela info: error: " + bad + ":2: num_samples = 4000000000 exceeds the limit"),
            std::string::npos)
      << r.output;
  // Nothing on stdout: a script reading the JSON sees no half answer.
  EXPECT_EQ(run_vela("info --json '" + bad + "'").output, "");
  std::filesystem::remove(bad);

  const ToolRun missing = run_vela("info /nonexistent/clip.bvh", true);
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("no such file"), std::string::npos) << missing.output;
  const ToolRun no_file = run_vela("info", true);
  EXPECT_NE(no_file.status, 0);
  EXPECT_NE(no_file.output.find("missing FILE"), std::string::npos) << no_file.output;
  const ToolRun extra = run_vela("info a.bvh --frobnicate", true);
  EXPECT_NE(extra.status, 0);
}

// A compressed clip: what the compressor stored, its size against the raw clip's (as
// `vela compress` reports them), and the tracks it kept.
TEST(CliInfo, JsonForACompressedClip) {
  VELA_REQUIRE_DATA();
  const std::string out = temp_file("81_18.vela", "");
  const ToolRun compressed = run_vela("compress --json '" + vela::testing::data_dir() +
                                      "/acl/81_18.acl.sjson' -o '" + out + "' --codec expmap");
  ASSERT_EQ(compressed.status, 0) << compressed.output;
  const ToolRun r = run_vela("info --json '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string& j = r.output;
  EXPECT_NE(j.find("\"codec\": \"expmap\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"variant\": \"expmap-poly\""), std::string::npos) << j;
  EXPECT_EQ(json_number(j, "joints"), 44);
  EXPECT_EQ(json_number(j, "raw_bytes"), 44 * 40 * json_number(j, "samples"));  // (ACL's raw size)
  EXPECT_EQ(json_number(j, "compressed_bytes"), json_number(compressed.output, "compressed_bytes"));
  EXPECT_EQ(json_number(j, "raw_bytes"), json_number(compressed.output, "raw_bytes"));
  EXPECT_NEAR(json_number(j, "ratio"), json_number(j, "raw_bytes") / json_number(j, "compressed_bytes"),
              1e-9);
  EXPECT_EQ(json_number(j, "error_tolerance"), 0.01);
  EXPECT_GT(json_number(j, "keys"), 44);
  for (const char* kind : {"rotations", "translations", "scales"})
    EXPECT_EQ(json_number(j, std::string("animated_") + kind) +
                  json_number(j, std::string("constant_") + kind) +
                  json_number(j, std::string("bind_") + kind),
              44)
        << kind;
  EXPECT_GT(json_number(j, "animated_rotations"), 0);
  const ToolRun text = run_vela("info '" + out + "'");
  ASSERT_EQ(text.status, 0);
  EXPECT_NE(text.output.find("codec        expmap, decoder expmap-poly"), std::string::npos) << text.output;
  std::filesystem::remove(out);

  // A file that is not a .vela clip: refused, naming it.
  const std::string bad = temp_file("bad.vela", "not a clip");
  const ToolRun refused = run_vela("info '" + bad + "'", true);
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.output.find("vela info: error: " + bad), std::string::npos) << refused.output;
  std::filesystem::remove(bad);
}

TEST(CliInfo, TrackListIsRejected) {
  VELA_REQUIRE_DATA();
  const ToolRun r =
      run_vela("info '" + vela::testing::data_dir() + "/acl/track_list_float3f.acl.sjson'", true);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("ACL scalar track lists are not skeletal clips"), std::string::npos) << r.output;
}

}  // namespace
