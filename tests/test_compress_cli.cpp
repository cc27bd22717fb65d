// `vela compress`: writes a loadable .vela within the bound, reports JSON, and
// never overwrites its input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "data_dir.h"
#include "vela/vela_file.h"

namespace {

struct CliRun {
  int status = -1;
  std::string out;
};

CliRun run_cli(const std::string& arguments) {
  CliRun r;
  const std::string command = std::string(VELA_CLI_PATH) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  r.status = pclose(pipe);
  return r;
}

TEST(CompressCli, WritesAFileAndReportsJson) {
  VELA_REQUIRE_DATA();
  const std::string input = vela::testing::data_dir() + "/acl/09_02.acl.sjson";
  const std::string output = (std::filesystem::temp_directory_path() / "vela_cli_09_02.vela").string();
  std::filesystem::remove(output);
  const CliRun r = run_cli("compress " + input + " -o " + output + " --codec expmap --error 0.02 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"\"codec\": \"expmap\"", "\"raw_bytes\"", "\"compressed_bytes\"", "\"file_bytes\"",
                          "\"ratio\"", "\"max_error\"", "\"mean_error\"", "\"worst_joint\"", "\"worst_time\"",
                          "\"keys\"", "\"seconds\"", "\"variant\": \"expmap-poly\"", "\"error\": 0.02"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
  const vela::CompressedClip clip = vela::load_vela(output);
  EXPECT_EQ(clip.codec, vela::Codec::expmap);
  EXPECT_EQ(clip.error_tolerance, 0.02);
  std::filesystem::remove(output);
}

TEST(CompressCli, RefusesToOverwriteItsInput) {
  VELA_REQUIRE_DATA();
  const std::string copy = (std::filesystem::temp_directory_path() / "vela_cli_input.acl.sjson").string();
  std::filesystem::copy_file(vela::testing::data_dir() + "/acl/09_02.acl.sjson", copy,
                             std::filesystem::copy_options::overwrite_existing);
  const auto size = std::filesystem::file_size(copy);
  const CliRun r = run_cli("compress " + copy + " -o " + copy);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("input"), std::string::npos) << r.out;
  EXPECT_EQ(std::filesystem::file_size(copy), size);
  std::filesystem::remove(copy);
}

// Denser anchors: more stored poses (a shorter seek), a larger file.
TEST(CompressCli, AnchorOptionsSetTheAnchorSpacing) {
  VELA_REQUIRE_DATA();
  const std::string input = vela::testing::data_dir() + "/acl/13_07.acl.sjson";
  const auto temp = std::filesystem::temp_directory_path();
  const std::string sparse = (temp / "vela_cli_anchors_64.vela").string();
  const std::string dense = (temp / "vela_cli_anchors_16.vela").string();
  CliRun r = run_cli("compress " + input + " -o " + sparse + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"anchor_keys\": 64"), std::string::npos) << r.out;
  r = run_cli("compress " + input + " -o " + dense + " --anchor-keys 16 --anchor-seconds 1 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"anchor_keys\": 16"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"anchor_seconds\": 1"), std::string::npos) << r.out;
  const vela::CompressedClip a = vela::load_vela(sparse), b = vela::load_vela(dense);
  EXPECT_GT(b.anchor_keys.size(), a.anchor_keys.size() * 2);
  EXPECT_GT(std::filesystem::file_size(dense), std::filesystem::file_size(sparse));
  for (const char* bad : {"--anchor-keys 2.5", "--anchor-keys 0", "--anchor-seconds 0"}) {
    r = run_cli("compress " + input + " -o " + dense + " " + bad);
    EXPECT_NE(r.status, 0) << bad;
    EXPECT_NE(r.out.find(std::string(bad).substr(2, 10)), std::string::npos) << bad << ": " << r.out;
  }
  std::filesystem::remove(sparse);
  std::filesystem::remove(dense);
}

TEST(CompressCli, RejectsUnknownCodecAndMissingOutput) {
  VELA_REQUIRE_DATA();
  const std::string input = vela::testing::data_dir() + "/acl/09_02.acl.sjson";
  CliRun r = run_cli("compress " + input + " -o /tmp/x.vela --codec zip");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("velocity-chained"), std::string::npos) << r.out;  // lists the valid names
  r = run_cli("compress " + input);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("-o"), std::string::npos) << r.out;
}

}  // namespace
