// Every codec meets the error bound on every shared clip, measured again here
// through the run-time sampler (vela::Context), independently of the compressor's
// own report. Prints the table codec × clip: ratio, max error, keys, seconds.
//
// VELA_TEST_QUICK=1 keeps the short clips and one long clip (for sanitizer runs).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "data_dir.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/error_metric.h"
#include "vela/readers.h"
#include "vela/runtime.h"

namespace vela {
namespace {

bool quick() {
  const char* v = std::getenv("VELA_TEST_QUICK");
  return v && std::string(v) != "0";
}

std::string base_name(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

// Skeletal clips of the shared data (the ACL scalar-track lists are not).
std::vector<std::string> clip_paths() {
  std::vector<std::string> paths;
  for (const std::string& p : testing::data_files("acl", ".acl.sjson")) {
    const std::string name = base_name(p);
    if (name.rfind("track_list", 0) == 0 || name.rfind("no_output", 0) == 0 ||
        name.rfind("format_reference", 0) == 0)
      continue;
    paths.push_back(p);
  }
  for (const std::string& p : testing::data_files("bvh", ".bvh")) paths.push_back(p);
  if (!quick()) return paths;
  std::vector<std::string> kept;
  for (const std::string& p : paths) {
    const std::string name = base_name(p);
    const bool long_clip = name.rfind("104_30", 0) == 0 || name.rfind("13_07", 0) == 0 ||
                           name.rfind("49_09", 0) == 0 || name.rfind("49_15", 0) == 0 ||
                           name.rfind("81_18", 0) == 0 || name.find(".bvh") != std::string::npos;
    if (!long_clip || name == "104_30.acl.sjson") kept.push_back(p);
  }
  return kept;
}

ErrorReport measure_with_runtime(const RawClip& source, const CompressedClip& clip, double shell) {
  Context context(clip);
  std::vector<Transformf> pose(clip.num_joints());
  return measure_error(
      source,
      [&](double time, std::span<Transformd> out) {
        sample(context, time, std::span<Transformf>(pose));
        for (size_t j = 0; j < out.size(); ++j) out[j] = Transformd(pose[j]);
      },
      shell);
}

TEST(CompressClips, EveryCodecMeetsTheBoundOnEveryClip) {
  VELA_REQUIRE_DATA();
  const std::vector<std::string> paths = clip_paths();
  ASSERT_FALSE(paths.empty());
  std::printf("%-34s %-17s %8s %10s %7s %8s\n", "clip", "codec", "ratio", "max_error", "keys", "seconds");
  for (const std::string& path : paths) {
    RawClip source;
    try {
      source = read_clip(path);
    } catch (const Error& e) {
      // 09_02_with_inf_error and the like: the reader rejects them, with a message.
      std::printf("%-34s rejected by the reader: %s\n", base_name(path).c_str(), e.what());
      continue;
    }
    for (const Codec codec : {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe}) {
      CompressSettings settings;
      settings.codec = codec;
      settings.variant = default_variant(codec);
      CompressResult result;
      if (base_name(path) == "09_02_with_inf_error.acl.sjson") {
        // One translation is 1e25: no fixed point range resolves 0.01 next to it.
        EXPECT_THROW(compress(source, settings), Error) << codec_name(codec);
        continue;
      }
      ASSERT_NO_THROW(result = compress(source, settings)) << path << " " << codec_name(codec);
      const ErrorReport check = measure_with_runtime(source, result.clip, settings.shell);
      EXPECT_LE(result.error.max_error, settings.error) << path << " " << codec_name(codec);
      EXPECT_LE(check.max_error, settings.error) << path << " " << codec_name(codec);
      std::printf("%-34s %-17s %8.2f %10.6f %7llu %8.3f\n", base_name(path).c_str(), codec_name(codec),
                  double(result.raw_bytes) / double(result.compressed_bytes), check.max_error,
                  (unsigned long long)result.clip.total_keys(), result.seconds);
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace vela
