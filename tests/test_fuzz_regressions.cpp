// Replays every saved fuzzer input (tests/fuzz_regressions/<target>/) through the
// checks the fuzz targets run (fuzz/fuzz_readers.h): each reader must throw
// vela::Error or return a clip that validates and samples, never crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_readers.h"
#include "fuzz/fuzz_vela.h"

namespace vela {
namespace {

namespace fs = std::filesystem;

fs::path regressions_dir() { return fs::path(__FILE__).parent_path() / "fuzz_regressions"; }

// Inputs of one target, sorted; notes and READMEs are not inputs.
std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = regressions_dir() / target;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && ext != ".note" && ext != ".md") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void replay(const std::string& target, const std::function<std::string(std::string_view)>& check) {
  const std::vector<fs::path> files = inputs_of(target);
  ASSERT_FALSE(files.empty()) << "no inputs in " << (regressions_dir() / target);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    try {
      const std::string problem = check(read_bytes(file));
      EXPECT_TRUE(problem.empty()) << problem;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw something other than vela::Error: " << e.what();
    }
  }
}

TEST(FuzzRegressions, AclSjson) { replay("fuzz_acl_sjson", fuzz::check_acl_sjson); }

TEST(FuzzRegressions, Bvh) { replay("fuzz_bvh", fuzz::check_bvh); }

TEST(FuzzRegressions, VelaLoader) {
  replay("fuzz_vela_loader", [](std::string_view bytes) {
    return fuzz::check_vela(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  });
}

// The hand-made valid inputs must be accepted, so the replay also covers the
// success path (sampling and hierarchy) and not only rejections.
TEST(FuzzRegressions, ValidHandMadeInputsAreAccepted) {
  const RawClip acl = parse_acl_sjson(
      read_bytes(regressions_dir() / "fuzz_acl_sjson/hand_good_two_roots.acl.sjson"), "hand_good_two_roots");
  EXPECT_EQ(acl.num_joints(), 3u);
  EXPECT_EQ(acl.skeleton.num_roots(), 2u);
  EXPECT_EQ(acl.num_samples, 2u);
  const RawClip bvh =
      parse_bvh(read_bytes(regressions_dir() / "fuzz_bvh/hand_good_small.bvh"), "hand_good_small");
  EXPECT_EQ(bvh.num_joints(), 2u);
  EXPECT_EQ(bvh.num_samples, 2u);
  // One saved clip per codec, in the current format (the fuzzer's seeds for the loader).
  for (const char* codec : {"velocity", "velocity_chained", "expmap", "keyframe"}) {
    const std::string name = std::string("hand_good_") + codec + ".vela";
    const std::string bytes = read_bytes(regressions_dir() / "fuzz_vela_loader" / name);
    const CompressedClip clip =
        deserialize_vela(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), name);
    EXPECT_EQ(clip.codec, parse_codec(codec)) << name;
    EXPECT_GT(clip.total_keys(), 0u) << name;
  }
}

}  // namespace
}  // namespace vela
