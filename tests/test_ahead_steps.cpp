// A decoding Context playing forward steps its lanes from segments decoded ahead
// (runtime/ahead_steps.h): it must write exactly what a context that searches every
// lane writes (poses, every stream a refresh writes, the window of fresh frames), on
// every ISA, forward, backward, over the loop, by jumps, on synthetic and real clips
// and with animated translations and scales; and when it leaves the queue (a jump),
// every lane's frame1 and every cache's segment must be the searched ones again.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "codec/track_view.h"
#include "data_dir.h"
#include "lane_windows.h"
#include "runtime/ahead_steps.h"
#include "runtime/context_state.h"
#include "runtime/segment_table_rows.h"
#include "runtime_test_clips.h"
#include "same_poses.h"
#include "vela/compress.h"
#include "vela/readers.h"
#include "vela/seek_index.h"

namespace vela {
namespace {

using testing::access_pattern;
using testing::same_bits;

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};

bool same_stream(const void* a, const void* b, size_t joints) { return std::memcmp(a, b, joints * 4) == 0; }

// Whether a channel's lanes and caches hold the same bits in contexts x and y: every
// value stream and frame0; frame1 and the caches' segments too unless x's channel is
// `stepping` (its frame1 is then left behind, at most frame0, and its caches too).
template <class Store, class Cache>
bool same_channel(const Store& x, const Store& y, const std::vector<codec::TrackView>& views,
                  const std::vector<Cache>& x_caches, const std::vector<Cache>& y_caches, bool stepping) {
  const size_t n = views.size();
  const auto vx = runtime::lane_streams(x), vy = runtime::lane_streams(y);
  bool all = same_stream(x.frame0, y.frame0, n);
  for (size_t k = 0; k < vx.size(); ++k) all = all && same_stream(vx[k], vy[k], n);
  for (size_t j = 0; j < n; ++j) {
    all = all && (x.frame1[j] == y.frame1[j] || (stepping && x.frame1[j] <= x.frame0[j]));
    const auto &a = x_caches[j].segment, &b = y_caches[j].segment;
    const bool same_segment = a.key == b.key && a.frame0 == b.frame0 && a.frame1 == b.frame1;
    all = all && (stepping || views[j].header.kind != TrackKind::animated || same_segment);
  }
  return all;
}

bool same_lanes(const Context::State& x, const Context::State& y) {
  return same_channel(x.rotation, y.rotation, x.views.rotation, x.rotation_caches, y.rotation_caches,
                      x.rotation_ahead->armed()) &&
         same_channel(x.translation, y.translation, x.views.translation, x.translation_caches,
                      y.translation_caches, x.translation_ahead->armed()) &&
         same_channel(x.scale, y.scale, x.views.scale, x.scale_caches, y.scale_caches,
                      x.scale_ahead->armed());
}

bool stepping(const Context::State& s) {
  return s.rotation_ahead->armed() || s.translation_ahead->armed() || s.scale_ahead->armed();
}
uint64_t steps_of(const Context::State& s) { return s.rotation_ahead->steps(); }  // (rotations')

// Adds to `steps` the frame steps taken from segments decoded ahead, over every
// supported ISA.
void expect_same_as_searching(const CompressedClip& clip, const std::string& what, uint64_t& steps) {
  const std::vector<double> times = access_pattern(clip, 7);
  std::vector<Transformf> stepped_pose(clip.num_joints()), searched_pose(clip.num_joints());
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    const std::string where = what + " " + isa_name(isa);
    Context forward(clip, clip.variant, isa), searched(clip, clip.variant, isa);
    for (const double t : times) {
      sample(forward, t, stepped_pose);
      testing::sample_searched_elsewhere(searched, t, searched_pose);
      ASSERT_TRUE(same_bits(stepped_pose, searched_pose)) << where << " t=" << t;
      ASSERT_TRUE(same_lanes(forward.state(), searched.state())) << where << " t=" << t;
      ASSERT_TRUE(testing::windows_match_lanes(forward.state(), searched.state())) << where << " t=" << t;
    }
    steps += steps_of(forward.state());
    // Leaving the queue writes back every stepped lane's frame1 and cache as a search
    // leaves them.
    double last = 0;
    for (double t = 0.5 * clip.duration(); t < 0.6 * clip.duration(); t += 1.0 / 60)
      sample(forward, last = t, stepped_pose);
    ASSERT_EQ(forward.state().rotation_ahead->armed(), steps_of(forward.state()) > 0) << where;
    testing::sample_searched_elsewhere(searched, last, searched_pose);
    Context::State& s = forward.state();
    s.rotation_ahead->disarm(s.rotation_caches, false);
    s.translation_ahead->disarm(s.translation_caches, false);
    s.scale_ahead->disarm(s.scale_caches, false);
    ASSERT_TRUE(same_lanes(s, searched.state())) << where << " written back";
    // So does a jump.
    for (double t = 0.5 * clip.duration(); t < 0.6 * clip.duration(); t += 1.0 / 60)
      sample(forward, t, stepped_pose);
    const double jump = 0.37 * clip.duration();
    sample(forward, jump, stepped_pose);
    testing::sample_searched_elsewhere(searched, jump, searched_pose);
    ASSERT_FALSE(stepping(forward.state())) << where;
    ASSERT_TRUE(same_bits(stepped_pose, searched_pose)) << where;
    ASSERT_TRUE(same_lanes(forward.state(), searched.state())) << where;
    // So does a reset: the next forward pose plays the searched one.
    for (double t = 0.5 * clip.duration(); t < 0.6 * clip.duration(); t += 1.0 / 60)
      sample(forward, t, stepped_pose);
    forward.reset();
    ASSERT_FALSE(stepping(forward.state())) << where;
    const double after = 0.6 * clip.duration();
    sample(forward, after, stepped_pose);
    testing::sample_searched_elsewhere(searched, after, searched_pose);
    ASSERT_TRUE(same_bits(stepped_pose, searched_pose)) << where;
    ASSERT_TRUE(same_lanes(forward.state(), searched.state())) << where;
  }
}

uint64_t steps_playing(const CompressedClip& clip, const std::string& what) {
  uint64_t steps = 0;
  expect_same_as_searching(clip, what, steps);
  return steps;
}

// The animated tracks' segments a frame of `clip` begins, on average.
double segments_per_frame(const CompressedClip& clip) {
  size_t segments = 0;
  for (const TrackHeader& h : clip.rotations) segments += h.kind == TrackKind::animated ? h.num_keys - 1 : 0;
  return double(segments) / double(clip.num_samples - 1);
}

TEST(AheadSteps, PlayTheBitsOfSearchedLanesWithEveryCodecAndIsa) {
  for (const Codec codec : {Codec::velocity, Codec::expmap, Codec::keyframe, Codec::velocity_chained}) {
    const std::string what = std::string("synthetic ") + codec_name(codec);
    EXPECT_GT(steps_playing(testing::compressed_synthetic(codec), what), 0u) << what;
    // A frame step of more segments than a batch and a half is refreshed as before (its
    // batches are full already): the same bits, nothing decoded ahead.
    const CompressedClip& dense = testing::compressed_synthetic(codec, 70, 240);
    ASSERT_GT(segments_per_frame(dense), 24.0) << what;
    EXPECT_EQ(steps_playing(dense, what + " 70 joints"), 0u) << what;
  }
}

// Forward playback with hitches (a few frames at once), short jumps back and another
// context sampled in between: a velocity_chained context leaves its queue with its
// cursors ahead of its lanes, and starts again only once each is back at its lane's key.
// The stepping context has `index`, if any (the searched one none: the same bits).
void expect_interrupted_playback_searched(const CompressedClip& clip, const std::string& what,
                                          const SeekIndex* index = nullptr) {
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    const std::string where = what + " " + isa_name(isa);
    Context forward(clip, clip.variant, isa, index), searched(clip, clip.variant, isa),
        other(clip, clip.variant, isa);
    std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
    double t = 0;
    for (int i = 0; t < clip.duration(); ++i) {
      t += i % 23 == 0 ? 3.3 / clip.sample_rate : i % 41 == 0 ? -5.0 / clip.sample_rate : 1.0 / 60;
      if (i % 17 == 0) sample(other, t, a);
      sample(forward, t, a);
      testing::sample_searched_elsewhere(searched, t, b);
      ASSERT_TRUE(same_bits(a, b)) << where << " t=" << t;
      ASSERT_TRUE(same_lanes(forward.state(), searched.state())) << where << " t=" << t;
      ASSERT_TRUE(testing::windows_match_lanes(forward.state(), searched.state())) << where << " t=" << t;
    }
    EXPECT_GT(steps_of(forward.state()), 0u) << where;
  }
}

TEST(AheadSteps, InterruptedChainedPlaybackPlaysTheSearchedBits) {
  expect_interrupted_playback_searched(testing::compressed_synthetic(Codec::velocity_chained, 17, 240),
                                       "synthetic");
}

TEST(AheadSteps, InterruptedChainedPlaybackPlaysTheSearchedBitsOnARealClip) {
  VELA_REQUIRE_DATA();
  CompressSettings settings;
  settings.codec = Codec::velocity_chained;
  settings.variant = default_variant(settings.codec);
  expect_interrupted_playback_searched(
      compress(read_clip(testing::data_dir() + "/acl/13_07.acl.sjson"), settings).clip, "13_07");
}

// A chain run meets an anchor every 16 keys (runs are ~8 keys: at their start and in
// their middle), where its cursor starts again, as a refresh's does; with a SeekIndex too.
TEST(AheadSteps, ChainedRunsEnterAnchorsAsARefreshDoes) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity_chained, 17, 240, 30, 16);
  size_t anchors = 0, keys = 0;
  for (const TrackHeader& h : clip.rotations)
    if (h.kind == TrackKind::animated) keys += h.num_keys;
  for (uint32_t j = 0; j < clip.num_joints(); ++j)
    anchors += codec::track_view(clip, codec::TrackType::rotation, j).anchors.size();
  ASSERT_GE(anchors * 20, keys);  // (an anchor at most every 20 keys)
  EXPECT_GT(steps_playing(clip, "anchors every 16 keys"), 0u);
  expect_interrupted_playback_searched(clip, "anchors every 16 keys");
  const SeekIndex index(clip, 4);
  expect_interrupted_playback_searched(clip, "anchors every 16 keys, a SeekIndex", &index);
}

// At 120 Hz played at 60 Hz a step enters two frames' segments.
TEST(AheadSteps, PlayTheBitsOfSearchedLanesAt120Hz) {
  for (const Codec codec : {Codec::keyframe, Codec::velocity_chained}) {
    const CompressedClip& clip = testing::compressed_synthetic(codec, 17, 960, 120);
    const std::string what = std::string("120 Hz ") + codec_name(codec);
    ASSERT_LE(2 * segments_per_frame(clip), 24.0) << what;  // (within the steps decoded ahead)
    EXPECT_GT(steps_playing(clip, what), 0u) << what;
  }
}

// A velocity_chained clip's animated root translation is stepped too (its cursor walked
// key after key into the queue), to the bits of a search.
TEST(AheadSteps, StepChainedTranslations) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity_chained, 17, 240);
  size_t animated = 0;
  for (const TrackHeader& h : clip.translations) animated += h.kind == TrackKind::animated ? 1 : 0;
  ASSERT_GT(animated, 0u);
  Context context(clip), searched(clip);
  std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
  for (double t = 0; t < clip.duration(); t += 1.0 / 60) {
    sample(context, t, a);
    testing::sample_searched_elsewhere(searched, t, b);
    ASSERT_TRUE(same_bits(a, b)) << "t=" << t;
    ASSERT_TRUE(same_lanes(context.state(), searched.state())) << "t=" << t;
  }
  EXPECT_GT(context.state().translation_ahead->steps(), 0u);
}

// A context stepping alone goes on stepping once another is sampled in between only if
// velocity_chained (leaving the queue would leave its cursors ahead); the others leave
// their queue, as a crowd's contexts never start one.
TEST(AheadSteps, AQueueGoesOnInACrowdOnlyForChainedClips) {
  for (const Codec codec : {Codec::keyframe, Codec::velocity_chained}) {
    const CompressedClip& clip = testing::compressed_synthetic(codec, 17, 240);
    Context alone(clip), other(clip);
    std::vector<Transformf> pose(clip.num_joints());
    double t = 0;
    for (; t < 0.4 * clip.duration(); t += 1.0 / 60) sample(alone, t, pose);
    const uint64_t before = steps_of(alone.state());
    ASSERT_GT(before, 0u) << codec_name(codec);
    for (; t < 0.8 * clip.duration(); t += 1.0 / 60) {
      sample(other, t, pose);
      sample(alone, t, pose);
    }
    if (codec == Codec::velocity_chained)
      EXPECT_GT(steps_of(alone.state()), before + 10) << codec_name(codec);
    else
      EXPECT_EQ(steps_of(alone.state()), before) << codec_name(codec);
  }
}

// Contexts sampled in turn on one thread (a crowd) decode nothing ahead: each one's
// queue would be out of the cache by its next step. A context sampled alone does.
TEST(AheadSteps, ContextsSampledInTurnDoNotDecodeAhead) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::keyframe);
  Context a(clip), b(clip), alone(clip);
  std::vector<Transformf> pose(clip.num_joints());
  for (double t = 0; t < clip.duration(); t += 1.0 / 60) {
    sample(a, t, pose);
    sample(b, t, pose);
  }
  EXPECT_EQ(steps_of(a.state()) + steps_of(b.state()), 0u);
  for (double t = 0; t < clip.duration(); t += 1.0 / 60) sample(alone, t, pose);
  EXPECT_GT(steps_of(alone.state()), 0u);
}

TEST(AheadSteps, PlayTheBitsOfSearchedLanesOnRealClips) {
  VELA_REQUIRE_DATA();
  // (09_02_with_rising_scale: animated scales and translations.)
  for (const char* name : {"13_07", "09_02_with_rising_scale"}) {
    const std::string path = testing::data_dir() + "/acl/" + name + ".acl.sjson";
    const RawClip raw = read_clip(path);
    for (const Codec codec : {Codec::velocity, Codec::keyframe, Codec::expmap, Codec::velocity_chained}) {
      CompressSettings settings;
      settings.codec = codec;
      settings.variant = default_variant(codec);
      const CompressedClip clip = compress(raw, settings).clip;
      EXPECT_GT(steps_playing(clip, path + " " + codec_name(codec)), 0u) << path;
    }
  }
}

// A seek that lands just past the fresh window (one frame on) is refreshed as before:
// only a second forward step in a row decodes ahead.
TEST(AheadSteps, ASeekJustPastTheWindowDecodesNothingAhead) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::keyframe, 17, 240);
  Context context(clip);
  std::vector<Transformf> pose(clip.num_joints());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> any(0.2 * clip.duration(), 0.9 * clip.duration());
  for (int i = 0; i < 100; ++i) {
    const double t = any(rng);
    sample(context, t, pose);
    sample(context, t + 1.0 / clip.sample_rate, pose);  // (one forward step)
    sample(context, 0.0, pose);                         // (a jump back: never a forward step)
  }
  EXPECT_EQ(steps_of(context.state()), 0u);
  EXPECT_EQ(context.state().rotation_ahead->bytes(), 0u);
  sample(context, 0.5, pose);  // (and two in a row do)
  sample(context, 0.5 + 1.0 / clip.sample_rate, pose);
  sample(context, 0.5 + 2.0 / clip.sample_rate, pose);
  EXPECT_GT(steps_of(context.state()), 0u);
}

// A context that only seeks keeps no queue; one that plays forward keeps one of about
// kSegmentsPerRefill segments (runtime/ahead_steps.cpp), not one per key.
TEST(AheadSteps, QueueMemoryIsTakenOnlyToDecodeAheadAndStaysSmall) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::keyframe, 17, 240);
  Context seeking(clip), playing(clip);
  std::vector<Transformf> pose(clip.num_joints());
  for (const double t : {0.7, 0.1, 0.5, 0.3}) sample(seeking, t * clip.duration(), pose);
  EXPECT_EQ(seeking.state().rotation_ahead->bytes(), 0u);
  for (double t = 0; t < clip.duration(); t += 1.0 / 60) sample(playing, t, pose);
  const size_t bytes = playing.state().rotation_ahead->bytes();
  EXPECT_GT(bytes, 0u);
  size_t keys = 0;
  for (const codec::TrackView& view : playing.state().views.rotation) keys += view.frames.size();
  // (13 floats a queued keyframe segment: 9 values, frame0, joint, track, key; 2 × 128
  // segments, rounded up.)
  EXPECT_LE(bytes, 2 * 128 * 13 * sizeof(float) + 64 * 13 * sizeof(float)) << "for " << keys << " keys";
}

// The animated vector tracks of 09_02_with_rising_scale are stepped too (the test
// above would pass with only rotations stepped).
TEST(AheadSteps, StepTranslationsAndScales) {
  VELA_REQUIRE_DATA();
  CompressSettings settings;
  settings.codec = Codec::keyframe;
  settings.variant = default_variant(settings.codec);
  const CompressedClip clip =
      compress(read_clip(testing::data_dir() + "/acl/09_02_with_rising_scale.acl.sjson"), settings).clip;
  Context context(clip);
  std::vector<Transformf> pose(clip.num_joints());
  for (double t = 0; t < clip.duration(); t += 1.0 / 60) sample(context, t, pose);
  EXPECT_GT(context.state().translation_ahead->steps(), 0u);
  EXPECT_GT(context.state().scale_ahead->steps(), 0u);
  EXPECT_GT(context.state().rotation_ahead->steps(), 0u);
}

}  // namespace
}  // namespace vela
