// time_playback and `vela bench`: they run, cover every mode and layout, return
// positive finite figures that agree with each other, and reject bad requests.
// (No timing is asserted: that belongs to bench/, never to a test.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "vela/compress.h"
#include "vela/error.h"
#include "vela/playback_timing.h"
#include "vela/seek_index.h"
#include "vela/segment_table.h"
#include "vela/synthetic.h"
#include "vela/vela_file.h"

namespace vela {
namespace {

const CompressedClip& small_clip() {
  static const CompressedClip clip = [] {
    SyntheticClipSettings synthetic;
    synthetic.joints = 17;  // not a multiple of any vector width
    synthetic.samples = 40;
    CompressSettings settings;  // velocity_chained, its default decoder
    return compress(make_synthetic_clip(synthetic), settings).clip;
  }();
  return clip;
}

// Small batches: the test checks behaviour, not speed.
PlaybackTimingSettings quick_settings(PlaybackMode mode) {
  PlaybackTimingSettings s;
  s.mode = mode;
  s.variant = small_clip().variant;
  s.isa = best_isa();
  s.repetitions = 3;
  s.min_batch_poses = 8;
  s.min_batch_seconds = 0;
  s.warmup_seconds = 0;
  return s;
}

void expect_sane(const PlaybackTiming& t, const PlaybackTimingSettings& s) {
  EXPECT_EQ(t.mode, s.mode);
  EXPECT_EQ(t.variant, s.variant);
  EXPECT_EQ(t.isa, s.isa);
  EXPECT_EQ(t.layout, s.layout);
  EXPECT_EQ(t.joints, small_clip().num_joints());
  EXPECT_EQ(t.repetitions, s.repetitions);
  EXPECT_GE(t.poses_per_repetition, s.min_batch_poses);
  EXPECT_GE(t.warmup_poses, 1u);
  EXPECT_TRUE(std::isfinite(t.ns_per_pose));
  EXPECT_GT(t.ns_per_pose, 0);
  EXPECT_GT(t.ns_per_pose_min, 0);
  EXPECT_LE(t.ns_per_pose_min, t.ns_per_pose);
  EXPECT_LE(t.ns_per_pose, t.ns_per_pose_max);
  EXPECT_TRUE(std::isfinite(t.ns_per_pose_max));
  EXPECT_NEAR(t.ns_per_joint * double(t.joints), t.ns_per_pose, 1e-9 * t.ns_per_pose);
  EXPECT_GE(t.spread, 0);
  EXPECT_TRUE(std::isfinite(t.spread));
}

TEST(PlaybackTiming, EveryModeAndLayoutGivesPositiveFiniteFigures) {
  for (const PlaybackMode mode : {PlaybackMode::sequential, PlaybackMode::random, PlaybackMode::cold})
    for (const PoseLayout layout : {PoseLayout::transforms, PoseLayout::soa}) {
      SCOPED_TRACE(std::string(playback_mode_name(mode)) +
                   (layout == PoseLayout::soa ? " soa" : " transforms"));
      PlaybackTimingSettings s = quick_settings(mode);
      s.layout = layout;
      const PlaybackTiming t = time_playback(small_clip(), s);
      expect_sane(t, s);
      EXPECT_EQ(t.note.empty(), mode != PlaybackMode::cold) << "cold mode says what its time includes";
    }
}

TEST(PlaybackTiming, EverySupportedIsaAndVariantRuns) {
  for (const Isa isa : {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512}) {
    PlaybackTimingSettings s = quick_settings(PlaybackMode::sequential);
    s.isa = isa;
    s.repetitions = 1;
    if (!isa_supported(isa)) {
      EXPECT_THROW(time_playback(small_clip(), s), Error) << isa_name(isa);
      continue;
    }
    for (int v = int(Variant::straightforward); v <= int(Variant::nlerp); ++v) {
      s.variant = Variant(v);
      SCOPED_TRACE(std::string(isa_name(isa)) + " " + variant_name(s.variant));
      if (variant_supports(small_clip().codec, s.variant))
        expect_sane(time_playback(small_clip(), s), s);
      else
        EXPECT_THROW(time_playback(small_clip(), s), Error);
    }
  }
}

TEST(PlaybackTiming, CalibrationReachesTheMinimumBatchDuration) {
  PlaybackTimingSettings s = quick_settings(PlaybackMode::random);
  s.min_batch_seconds = 0.001;
  s.warmup_seconds = 0.001;
  const PlaybackTiming t = time_playback(small_clip(), s);
  expect_sane(t, s);
  // A batch of poses_per_repetition lasted at least ~1 ms at the warm-up's speed;
  // the measured median is within orders of magnitude of it (not a timing assertion:
  // it only checks that batch size and per-pose figure are consistent units).
  EXPECT_GT(double(t.poses_per_repetition) * t.ns_per_pose, 1e4);
}

TEST(PlaybackTiming, RejectsBadSettings) {
  PlaybackTimingSettings s = quick_settings(PlaybackMode::sequential);
  s.repetitions = 0;
  EXPECT_THROW(time_playback(small_clip(), s), Error);
  s = quick_settings(PlaybackMode::sequential);
  s.min_batch_poses = 0;
  EXPECT_THROW(time_playback(small_clip(), s), Error);
  s = quick_settings(PlaybackMode::sequential);
  s.playback_rate = 0;
  EXPECT_THROW(time_playback(small_clip(), s), Error);
  s = quick_settings(PlaybackMode::sequential);
  s.warmup_seconds = -1;
  EXPECT_THROW(time_playback(small_clip(), s), Error);
  s = quick_settings(PlaybackMode::sequential);
  s.variant = Variant::nlerp;  // the keyframe codec's decoder cannot play velocity data
  EXPECT_THROW(time_playback(small_clip(), s), Error);
}

TEST(PlaybackTiming, ModeNamesRoundTrip) {
  for (const PlaybackMode mode : {PlaybackMode::sequential, PlaybackMode::random, PlaybackMode::cold})
    EXPECT_EQ(parse_playback_mode(playback_mode_name(mode)), mode);
  EXPECT_THROW(parse_playback_mode("warm"), Error);
}

// ---- vela bench --------------------------------------------------------------

std::string run_tool(const std::string& arguments, int& status) {
  const std::string command = std::string(VELA_CLI_PATH) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  if (!pipe) return out;
  char buffer[4096];
  while (const size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  status = pclose(pipe);
  return out;
}

class BenchCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("vela_test_bench_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".vela"))
                .string();
    save_vela(path_, small_clip());
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_;
};

TEST_F(BenchCommand, JsonListsEveryModeWithTheRequiredFields) {
  int status = -1;
  const std::string out = run_tool("bench " + path_ + " --poses 16 --json", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("\"results\": ["), std::string::npos) << out;
  EXPECT_NE(out.find("\"dispatch\": "), std::string::npos) << out;
  for (const char* mode : {"sequential", "random", "cold"})
    EXPECT_NE(out.find(std::string("\"mode\": \"") + mode + "\""), std::string::npos) << mode << "\n" << out;
  for (const char* field : {"\"isa\": ", "\"variant\": ", "\"ns_per_pose\": ", "\"ns_per_joint\": ",
                            "\"joints\": 17", "\"spread\": "})
    EXPECT_NE(out.find(field), std::string::npos) << field << "\n" << out;
  EXPECT_EQ(out.find("null"), std::string::npos) << "every figure is finite\n" << out;
}

TEST_F(BenchCommand, AllIsasAndVariantsGiveOneRowEach) {
  int status = -1;
  const std::string out =
      run_tool("bench " + path_ + " --isa all --variant all --mode sequential --poses 4", status);
  ASSERT_EQ(status, 0) << out;
  size_t rows = 0;
  for (size_t at = out.find(" sequential "); at != std::string::npos; at = out.find(" sequential ", at + 1))
    ++rows;
  size_t isas = 0, variants = 0;
  for (const Isa isa : {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512})
    isas += isa_supported(isa);
  for (int v = int(Variant::straightforward); v <= int(Variant::nlerp); ++v)
    variants += variant_supports(small_clip().codec, Variant(v));
  EXPECT_EQ(rows, isas * variants) << out;
}

TEST_F(BenchCommand, ASeekIndexIsReportedWithItsSpacingAndSize) {
  int status = -1;
  const std::string out =
      run_tool("bench " + path_ + " --mode random --poses 8 --seek-index 4 --json", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("\"seek_index_keys\": 4,"), std::string::npos) << out;  // top level
  EXPECT_NE(out.find("\"seek_index_keys\": 4, \"segment_table\": false, \"segment_table_bytes\": 0}"),
            std::string::npos)
      << out;                             // the result's
  const SeekIndex same(small_clip(), 4);  // the file holds this clip
  ASSERT_GT(same.snapshots(), 0u);
  EXPECT_NE(out.find("\"seek_index_bytes\": " + std::to_string(same.bytes()) + ","), std::string::npos)
      << same.bytes() << "\n"
      << out;
  const std::string plain = run_tool("bench " + path_ + " --mode random --poses 8 --json", status);
  ASSERT_EQ(status, 0) << plain;
  EXPECT_NE(plain.find("\"seek_index_keys\": 0, \"segment_table\": false, \"segment_table_bytes\": 0}"),
            std::string::npos)
      << plain;
  const std::string zero = run_tool("bench " + path_ + " --seek-index 0", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(zero.find("--seek-index"), std::string::npos) << zero;
}

TEST_F(BenchCommand, ASegmentTableIsReportedWithItsSize) {
  int status = -1;
  const std::string out =
      run_tool("bench " + path_ + " --mode sequential --poses 8 --segment-table --json", status);
  ASSERT_EQ(status, 0) << out;
  const SegmentTable same(small_clip());  // the file holds this clip (and its variant)
  const std::string bytes = std::to_string(same.bytes());
  EXPECT_NE(out.find("\"segment_table\": true, \"segment_table_bytes\": " + bytes + "}"), std::string::npos)
      << bytes << "\n"
      << out;
  const std::string text = run_tool("bench " + path_ + " --mode random --segment-table", status);
  ASSERT_EQ(status, 0) << text;
  const std::string line = "segment table for " + std::string(variant_name(same.variant())) + ": " +
                           std::to_string(same.segments()) + " segments, " + bytes + " bytes";
  EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  const std::string both = run_tool("bench " + path_ + " --seek-index 4 --segment-table", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(both.find("--seek-index and --segment-table"), std::string::npos) << both;
}

TEST_F(BenchCommand, RejectsBadArgumentsWithAMessage) {
  int status = -1;
  std::string out = run_tool("bench " + path_ + " --variant nlerp", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("nlerp"), std::string::npos) << out;
  out = run_tool("bench " + path_ + " --mode warm", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("warm"), std::string::npos) << out;
  out = run_tool("bench " + path_ + " --poses 0", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("--poses"), std::string::npos) << out;
  out = run_tool("bench /nonexistent/file.vela", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("/nonexistent/file.vela"), std::string::npos) << out;
}

}  // namespace
}  // namespace vela
