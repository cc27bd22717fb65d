// SeekIndex: contexts given one play exactly the bits of contexts without (every ISA,
// every access pattern, synthetic and real clips), a jump replays fewer steps than
// the index's spacing (and more without it), and the errors a caller can provoke.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "data_dir.h"
#include "runtime/chain_crossings.h"
#include "runtime/context_state.h"
#include "runtime/seek_index_tracks.h"
#include "runtime/segment_fetch.h"
#include "runtime_test_clips.h"
#include "same_poses.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/playback_timing.h"
#include "vela/readers.h"
#include "vela/runtime.h"
#include "vela/seek_index.h"

namespace vela {
namespace {

using testing::access_pattern;
using testing::same_bits;

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};

// Every supported ISA: a context with an index of `every` keys and one without
// sample every time of the pattern to the same bits.
void expect_same_bits_with_index(const CompressedClip& clip, uint32_t every, const std::string& what) {
  const SeekIndex index(clip, every);
  const std::vector<double> times = access_pattern(clip, every);
  std::vector<Transformf> with(clip.num_joints()), without(clip.num_joints());
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    Context indexed(clip, default_variant(clip.codec), isa, &index);
    Context plain(clip, default_variant(clip.codec), isa);
    for (size_t j = 0; j < clip.num_joints(); ++j)  // (the index in use, not ignored)
      ASSERT_EQ(indexed.state().rotation_caches[j].snapshots, &index.tracks().joints[j]) << j;
    for (const double t : times) {
      sample(indexed, t, with);
      sample(plain, t, without);
      ASSERT_TRUE(same_bits(with, without))
          << what << " every " << every << " " << isa_name(isa) << " t=" << t;
    }
    // A fresh context (a cold start) with the index too.
    for (size_t i = 0; i < times.size(); i += 10) {
      Context cold(clip, default_variant(clip.codec), isa, &index);
      sample(cold, times[i], with);
      sample(plain, times[i], without);
      ASSERT_TRUE(same_bits(with, without)) << what << " cold, every " << every << " " << isa_name(isa);
    }
  }
}

// 16 s at 30 Hz: anchors every 64 keys or 4 s, so jumps replay long chains.
const CompressedClip& long_chained_clip() {
  return testing::compressed_synthetic(Codec::velocity_chained, 23, 480);
}

TEST(SeekIndex, ContextsPlayTheSameBitsWithAndWithoutIt) {
  for (const uint32_t every : {1u, 3u, 8u, 16u, 100u})
    expect_same_bits_with_index(long_chained_clip(), every, "synthetic, 23 joints");
  // More tracks than one batch of lanes.
  expect_same_bits_with_index(testing::compressed_synthetic(Codec::velocity_chained, 70), 5,
                              "synthetic, 70 joints");
}

TEST(SeekIndex, ContextsPlayTheSameBitsOnARealClip) {
  VELA_REQUIRE_DATA();
  const std::string path = testing::data_dir() + "/acl/13_07.acl.sjson";
  const CompressedClip clip = compress(read_clip(path), CompressSettings{}).clip;
  ASSERT_EQ(clip.codec, Codec::velocity_chained);
  expect_same_bits_with_index(clip, SeekIndex::kDefaultEveryKeys, path);
}

// Queues the jump of every chained rotation track to `key` from a cursor at `from`
// (none: a cold start); returns the most steps one must replay.
uint32_t most_steps_for_jumps(const CompressedClip& clip, const runtime::TrackViews& views,
                              const SeekIndex* index, std::mt19937& rng) {
  uint32_t most = 0;
  runtime::ChainCrossingBatch batch(clip.num_joints());
  for (size_t j = 0; j < views.rotation.size(); ++j) {
    const codec::TrackView& view = views.rotation[j];
    if (!runtime::chained_animated(view)) continue;
    const runtime::TrackSnapshots& seeks = index ? index->tracks().joints[j] : runtime::kNoSnapshots;
    std::uniform_int_distribution<uint32_t> any_key(0, uint32_t(view.frames.size() - 2));
    for (int i = 0; i < 60; ++i) {
      std::optional<codec::RotationChainCursor> slot;
      if (i % 2 == 1) codec::move_cursor(view, any_key(rng), slot);  // a cursor somewhere before or after
      const uint32_t key = any_key(rng);
      batch.add(view, slot, key, j, seeks);
      most = std::max(most, batch.most_steps_queued());
      EXPECT_LE(slot->key, key);
      batch.abandon();
    }
  }
  return most;
}

TEST(SeekIndex, AJumpReplaysFewerStepsThanItsSpacing) {
  const CompressedClip& clip = long_chained_clip();
  const runtime::TrackViews views = runtime::validated_track_views(clip);
  std::mt19937 rng(11);
  // Without an index a jump replays from the anchor: far more than 8 steps somewhere.
  EXPECT_GE(most_steps_for_jumps(clip, views, nullptr, rng), 20u);
  for (const uint32_t every : {1u, 4u, 8u, 16u}) {
    const SeekIndex index(clip, every);
    // (One step on is a walk, never a restart: sequential playback with every_keys 1.)
    EXPECT_LE(most_steps_for_jumps(clip, views, &index, rng), std::max(every - 1, 1u)) << "every " << every;
  }
}

// Playing forward never restarts a cursor, whatever the spacing: one step on walks.
TEST(SeekIndex, PlayingForwardWalksOneKeyOnWithoutRestarting) {
  const CompressedClip& clip = long_chained_clip();
  const runtime::TrackViews views = runtime::validated_track_views(clip);
  const SeekIndex index(clip, 1);
  runtime::ChainCrossingBatch batch(clip.num_joints());
  for (size_t j = 0; j < views.rotation.size(); ++j) {
    const codec::TrackView& view = views.rotation[j];
    if (!runtime::chained_animated(view)) continue;
    std::optional<codec::RotationChainCursor> slot;
    codec::move_cursor(view, 0, slot);
    size_t walks = 0;
    for (uint32_t key = 1; size_t(key) + 1 < view.frames.size(); ++key) {
      // A restart lands on the snapshot at `key` itself: nothing queued. Only at an
      // anchor, where the pose is stored and a walk too would restart.
      const bool anchor = std::binary_search(view.anchors.begin(), view.anchors.end(), key);
      const bool queued = batch.add(view, slot, key, j, index.tracks().joints[j]);
      ASSERT_EQ(queued, !anchor) << "joint " << j << " key " << key;
      if (!queued) continue;
      ASSERT_EQ(batch.most_steps_queued(), 1u) << "joint " << j << " key " << key;
      batch.abandon();
      codec::move_cursor(view, key, slot);  // the step the queue would have taken
      ++walks;
    }
    EXPECT_GT(walks, 0u);
  }
}

TEST(SeekIndex, HoldsOneSnapshotEverySoManyKeysOfEachChainedRotationTrack) {
  const CompressedClip& clip = long_chained_clip();
  const runtime::TrackViews views = runtime::validated_track_views(clip);
  for (const uint32_t every : {1u, 8u, 1000u}) {
    const SeekIndex index(clip, every);
    size_t expected = 0;
    for (size_t j = 0; j < views.rotation.size(); ++j) {
      const size_t segments = views.rotation[j].frames.size() - 1;
      const size_t want = runtime::chained_animated(views.rotation[j]) ? (segments + every - 1) / every : 0;
      EXPECT_EQ(index.tracks().joints[j].at.size(), want) << "joint " << j;
      for (size_t i = 0; i < index.tracks().joints[j].at.size(); ++i)
        EXPECT_EQ(index.tracks().joints[j].at[i].key, i * every);
      expected += want;
    }
    EXPECT_GT(expected, 0u);
    EXPECT_EQ(index.snapshots(), expected);
    EXPECT_GE(index.bytes(), expected * sizeof(codec::RotationChainSnapshot));
    EXPECT_EQ(index.every_keys(), every);
    EXPECT_EQ(&index.clip(), &clip);
  }
}

TEST(SeekIndex, OtherCodecsNeedNoSnapshots) {
  for (const Codec codec : {Codec::velocity, Codec::expmap, Codec::keyframe}) {
    const CompressedClip& clip = testing::compressed_synthetic(codec);
    const SeekIndex index(clip);
    EXPECT_EQ(index.snapshots(), 0u) << codec_name(codec);
    Context indexed(clip, default_variant(codec), best_isa(), &index);
    Context plain(clip, default_variant(codec), best_isa());
    std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
    for (const double t : access_pattern(clip, 2)) {
      sample(indexed, t, a);
      sample(plain, t, b);
      ASSERT_TRUE(same_bits(a, b)) << codec_name(codec) << " t=" << t;
    }
  }
}

// One index, many instances on two threads (sample_batch): each as without it.
TEST(SeekIndex, OneIndexServesACrowdOnTwoThreads) {
  const CompressedClip& clip = long_chained_clip();
  const SeekIndex index(clip);
  constexpr size_t kInstances = 24;
  std::vector<Context> indexed, plain;
  for (size_t i = 0; i < kInstances; ++i) {
    indexed.emplace_back(clip, default_variant(clip.codec), best_isa(), &index);
    plain.emplace_back(clip, default_variant(clip.codec), best_isa());
  }
  testing::expect_crowds_alike(indexed, plain, clip);
}

TEST(SeekIndex, AMovedIndexKeepsWorkingAndTheMovedFromOneThrows) {
  const CompressedClip& clip = long_chained_clip();
  SeekIndex first(clip, 4);
  const size_t snapshots = first.snapshots();
  SeekIndex second(std::move(first));
  EXPECT_EQ(second.snapshots(), snapshots);
  Context context(clip, default_variant(clip.codec), best_isa(), &second);
  Context plain(clip, default_variant(clip.codec), best_isa());
  EXPECT_TRUE(testing::same_pose_at(context, plain, 0.37 * clip.duration()));
  EXPECT_THROW(first.snapshots(), Error);  // NOLINT(bugprone-use-after-move): what is tested
  EXPECT_THROW(Context(clip, default_variant(clip.codec), best_isa(), &first), Error);
}

TEST(SeekIndex, RejectsAZeroSpacingAndAnotherClip) {
  const CompressedClip& clip = long_chained_clip();
  try {
    SeekIndex index(clip, 0);
    ADD_FAILURE() << "every_keys 0 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("every_keys"), std::string::npos) << e.what();
  }
  const CompressedClip copy = clip;  // the same data at another address: not this clip
  const SeekIndex index(clip);
  try {
    Context context(copy, default_variant(copy.codec), Isa::scalar, &index);
    ADD_FAILURE() << "an index of another clip object accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seek index"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(clip.name), std::string::npos) << e.what();
  }
  PlaybackTimingSettings timing;
  timing.variant = default_variant(copy.codec);
  timing.seek_index = &index;
  EXPECT_THROW(time_playback(copy, timing), Error);
}

// A corrupt chained track: the index fails to build, naming the clip and the joint;
// or, where it builds, contexts with and without it fail at the same times and
// agree elsewhere.
TEST(SeekIndex, ACorruptTrackFailsTheBuildOrPlaysAsWithoutIt) {
  const auto build = [](const CompressedClip& clip) { return SeekIndex(clip, 4); };
  const auto play = [](const CompressedClip& clip, const SeekIndex& index, size_t bit) {
    Context indexed(clip, default_variant(clip.codec), best_isa(), &index);
    Context plain(clip, default_variant(clip.codec), best_isa());
    std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
    std::mt19937 rng{uint32_t(bit)};
    std::uniform_real_distribution<double> any(0.0, clip.duration());
    for (int i = 0; i < 30; ++i) {
      const double t = any(rng);
      bool indexed_fails = false, plain_fails = false;
      try {
        sample(indexed, t, a);
      } catch (const Error&) {
        indexed_fails = true;
      }
      try {
        sample(plain, t, b);
      } catch (const Error&) {
        plain_fails = true;
      }
      ASSERT_EQ(indexed_fails, plain_fails) << "bit " << bit << " t=" << t;
      if (!plain_fails) {
        ASSERT_TRUE(same_bits(a, b)) << "bit " << bit << " t=" << t;
      }
    }
  };
  testing::expect_corrupt_payloads_fail_or_play(long_chained_clip(), "seek index", build, play);
}

}  // namespace
}  // namespace vela
