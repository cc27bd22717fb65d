// SegmentTable: contexts that play from one write exactly the bits of contexts that
// decode (every codec, decoder variant and ISA; forward, backward, jumps, cold;
// synthetic and real clips, animated scales included), its rows are the segments a
// refresh would decode, and the errors a caller can provoke.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "codec/track_view.h"
#include "data_dir.h"
#include "lane_windows.h"
#include "runtime/context_state.h"
#include "runtime/segment_fetch.h"
#include "runtime/segment_table_rows.h"
#include "runtime_test_clips.h"
#include "same_poses.h"
#include "simd/kernels.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/playback_timing.h"
#include "vela/readers.h"
#include "vela/runtime.h"
#include "vela/seek_index.h"
#include "vela/segment_table.h"
#include "vela/synthetic.h"

namespace vela {
namespace {

using testing::access_pattern;
using testing::same_bits;

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};
constexpr Codec kCodecs[] = {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe};

// Every stream the variant reads, of every joint's lanes, and frame0 hold the same
// bits as those of `plain`, a context that searched every lane: the poses could agree
// while a lane's frames differ (refreshed on every call, say). frame1 too, or (a frame
// step leaves it behind: runtime/context.cpp, step_row) at most frame0, so that the lane
// reads as stale for every frame until a search copies it whole.
bool same_lanes(Context& tabled, Context& plain) {
  const Context::State &x = tabled.state(), &y = plain.state();
  const auto same = [&](const void* p, const void* q) { return std::memcmp(p, q, x.joints * 4) == 0; };
  const auto same_or_behind = [&](const int32_t* f0, const int32_t* f1, const int32_t* plain_f1) {
    for (size_t j = 0; j < x.joints; ++j)
      if (f1[j] != plain_f1[j] && f1[j] > f0[j]) return false;
    return true;
  };
  bool all = same(x.rotation.frame0, y.rotation.frame0) &&
             same_or_behind(x.rotation.frame0, x.rotation.frame1, y.rotation.frame1);
  for (const uint8_t slot : x.table->rotation.slots)
    all = all && same(runtime::lane_streams(x.rotation)[slot], runtime::lane_streams(y.rotation)[slot]);
  for (const auto& [v, w] : {std::pair{&x.translation, &y.translation}, std::pair{&x.scale, &y.scale}}) {
    all = all && same(v->frame0, w->frame0) && same_or_behind(v->frame0, v->frame1, w->frame1);
    for (size_t slot = 0; slot < runtime::kVectorLaneStreams; ++slot)
      all = all && same(runtime::lane_streams(*v)[slot], runtime::lane_streams(*w)[slot]);
  }
  return all;
}

// How many of a table context's lanes have frame1 left behind by frame steps.
size_t lanes_behind(Context& tabled) {
  const Context::State& x = tabled.state();
  size_t behind = 0;
  for (const auto& [f0, f1] :
       {std::pair{x.rotation.frame0, x.rotation.frame1},
        std::pair{x.translation.frame0, x.translation.frame1}, std::pair{x.scale.frame0, x.scale.frame1}})
    for (size_t j = 0; j < x.joints; ++j) behind += f1[j] <= f0[j] ? 1 : 0;
  return behind;
}

std::vector<Variant> variants_of(Codec codec) {
  std::vector<Variant> out;
  for (int v = 0; v <= int(Variant::nlerp); ++v)
    if (variant_supports(codec, Variant(v))) out.push_back(Variant(v));
  return out;
}

// Every supported ISA × `variants`: a context playing from the table and one decoding
// sample every time of the pattern, and fresh contexts, to the same bits.
void expect_same_bits_from_table(const CompressedClip& clip, const std::vector<Variant>& variants,
                                 const std::string& what) {
  const std::vector<double> times = access_pattern(clip, uint32_t(clip.num_joints()));
  std::vector<Transformf> with(clip.num_joints()), without(clip.num_joints()), by_search(clip.num_joints());
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    for (const Variant variant : variants) {
      const std::string where = what + " " + isa_name(isa) + " " + variant_name(variant);
      const SegmentTable table(clip, variant);
      Context tabled(table, isa);
      Context plain(clip, variant, isa);
      Context searched(clip, variant, isa);  // reset before every sample: every lane searched
      size_t stepped_behind = 0;
      ASSERT_EQ(tabled.state().table, &table.rows()) << where;  // (the table in use, not ignored)
      ASSERT_TRUE(tabled.state().views.rotation.empty() && tabled.state().rotation_caches.empty() &&
                  !tabled.state().crossings)
          << where;  // (and nothing kept for decoding)
      for (const double t : times) {
        sample(tabled, t, with);
        sample(plain, t, without);
        testing::sample_searched_elsewhere(searched, t, by_search);
        ASSERT_TRUE(same_bits(with, without)) << where << " t=" << t;
        ASSERT_TRUE(same_bits(without, by_search)) << where << " t=" << t;
        ASSERT_TRUE(same_lanes(tabled, searched)) << where << " t=" << t;
        // (A decoding context playing forward also steps its lanes, from segments decoded
        // ahead, and leaves their frame1 behind until it leaves them: runtime/ahead_steps.h.)
        ASSERT_TRUE(testing::windows_match_lanes(tabled.state(), searched.state())) << where << " t=" << t;
        ASSERT_TRUE(testing::windows_match_lanes(plain.state(), searched.state())) << where << " t=" << t;
        stepped_behind = std::max(stepped_behind, lanes_behind(tabled));
      }
      // Playing forward stepped onto key frames without searching the lanes, and left
      // frame1 behind (then searches played the same bits).
      EXPECT_GT(tabled.state().table_steps, 0u) << where;
      EXPECT_GT(stepped_behind, 0u) << where;
      for (size_t i = 0; i < times.size(); i += 10) {
        Context cold(table, isa);
        Context cold_plain(clip, variant, isa);
        sample(cold, times[i], with);
        sample(cold_plain, times[i], without);
        ASSERT_TRUE(same_bits(with, without)) << where << " cold t=" << times[i];
      }
    }
  }
}

TEST(SegmentTable, ContextsPlayTheSameBitsWithEveryCodecVariantAndIsa) {
  for (const Codec codec : kCodecs)
    expect_same_bits_from_table(testing::compressed_synthetic(codec), variants_of(codec),
                                std::string("synthetic ") + codec_name(codec));
  // Long chains (anchors 64 keys apart) and more tracks than a batch of lanes.
  expect_same_bits_from_table(testing::compressed_synthetic(Codec::velocity_chained, 23, 480),
                              {default_variant(Codec::velocity_chained)}, "synthetic chained, 480 samples");
  expect_same_bits_from_table(testing::compressed_synthetic(Codec::velocity_chained, 70),
                              {default_variant(Codec::velocity_chained)}, "synthetic chained, 70 joints");
  // More keyframe tracks than a batch of lanes (runtime/key_batch.h) decodes.
  expect_same_bits_from_table(testing::compressed_synthetic(Codec::keyframe, 70),
                              {default_variant(Codec::keyframe)}, "synthetic keyframe, 70 joints");
}

TEST(SegmentTable, ContextsPlayTheSameBitsOnRealClips) {
  VELA_REQUIRE_DATA();
  for (const char* name : {"13_07", "09_02_with_rising_scale"}) {
    const std::string path = testing::data_dir() + "/acl/" + name + ".acl.sjson";
    const RawClip raw = read_clip(path);
    for (const Codec codec : {Codec::velocity_chained, Codec::velocity, Codec::keyframe, Codec::expmap}) {
      CompressSettings settings;
      settings.codec = codec;
      settings.variant = default_variant(codec);
      const CompressedClip clip = compress(raw, settings).clip;
      expect_same_bits_from_table(clip, {default_variant(codec)}, path + " " + codec_name(codec));
    }
  }
}

// The animated scales of 09_02_with_rising_scale reach the table (the test above
// would pass trivially on a clip whose scales are all constant).
TEST(SegmentTable, HoldsAnimatedScaleSegments) {
  VELA_REQUIRE_DATA();
  const CompressedClip clip =
      compress(read_clip(testing::data_dir() + "/acl/09_02_with_rising_scale.acl.sjson"), CompressSettings{})
          .clip;
  const SegmentTable table(clip);
  EXPECT_GT(table.rows().scale.rows(), clip.num_joints());
}

// A searched track's row of every frame (every `stride`-th, and each key frame and
// the frames either side) is that of the key codec::segment_key finds, its cells at
// most one per segment; returns how many tracks were searched.
size_t expect_searched_rows_of_keys(const runtime::TableChannel& channel, uint32_t samples,
                                    uint32_t stride = 1) {
  size_t searched = 0;
  for (size_t j = 0; j < channel.tracks.size(); ++j) {
    const runtime::TableChannel::Track& t = channel.tracks[j];
    if (t.column != runtime::TableChannel::kSearch || t.cell_shift == runtime::TableChannel::kOneCell)
      continue;
    ++searched;
    EXPECT_LE(((samples - 2) >> t.cell_shift) + 1, t.frames.size() - 1) << "joint " << j;
    std::vector<uint32_t> frames;
    for (uint32_t frame = 0; frame + 1 < samples; frame += stride) frames.push_back(frame);
    for (const uint32_t key_frame : t.frames)
      for (const uint32_t frame : {key_frame - 1, key_frame, key_frame + 1})
        if (frame < samples - 1) frames.push_back(frame);  // (0 − 1 wraps: left out)
    size_t wrong = 0;
    for (const uint32_t frame : frames)
      wrong += channel.row(channel.row_at(t, frame)) !=
               channel.row(channel.row_of_key(t, codec::segment_key(t.frames, frame)));
    EXPECT_EQ(wrong, 0u) << "joint " << j << " of " << frames.size() << " frames";
  }
  return searched;
}

// Tracks with few keys (a loose tolerance) are searched, not indexed by frame: the
// same bits, and fewer bytes than a row for each frame.
TEST(SegmentTable, SearchesTheFramesOfTracksWithSparseKeys) {
  SyntheticClipSettings synth;
  synth.joints = 9;
  synth.samples = 400;
  synth.sample_rate = 30;
  CompressSettings settings;
  settings.codec = Codec::velocity;
  settings.variant = default_variant(settings.codec);
  settings.error = 2.0;
  const CompressedClip clip = compress(make_synthetic_clip(synth), settings).clip;
  const SegmentTable table(clip);
  size_t searched = 0;
  for (const runtime::TableChannel::Track& t : table.rows().rotation.tracks)
    searched += t.column == runtime::TableChannel::kSearch && t.frames.size() > 2 ? 1 : 0;
  ASSERT_GT(searched, 0u);
  EXPECT_EQ(expect_searched_rows_of_keys(table.rows().rotation, clip.num_samples), searched);
  expect_same_bits_from_table(clip, variants_of(clip.codec), "sparse keys");
}

// The channel's step frames are every frame after 0 where some track's segment
// begins (every key but its first and last), in order, each listing exactly the
// joints keyed there, then the end entry at the clip's last frame; the step rows are
// those segments' rows, in that order, with their frames, and row_of_key finds each
// of them again.
void expect_step_frames_of_keys(const runtime::TableChannel& channel, uint32_t samples,
                                const std::string& what) {
  std::map<int32_t, std::vector<std::pair<uint32_t, uint32_t>>> begun;  // frame: joint, key
  for (uint32_t j = 0; j < channel.tracks.size(); ++j) {
    const std::span<const uint32_t> frames = channel.tracks[j].frames;
    for (uint32_t key = 1; key + 1 < frames.size(); ++key)
      begun[int32_t(frames[key])].emplace_back(j, key);  // (constant tracks: none)
  }
  if (begun.empty()) {
    EXPECT_TRUE(channel.step_frames.empty()) << what;
    return;
  }
  ASSERT_EQ(channel.step_frames.size(), begun.size() + 1) << what;
  size_t entry = 0;
  for (const auto& [frame, segments] : begun) {
    const runtime::TableChannel::StepFrame &at = channel.step_frames[entry],
                                           &next = channel.step_frames[entry + 1];
    ASSERT_EQ(at.frame, frame) << what;
    ASSERT_EQ(next.first - at.first, segments.size()) << what << " frame " << frame;
    for (size_t i = 0; i < segments.size(); ++i) {
      const auto [joint, key] = segments[i];
      const size_t k = at.first + i;
      const runtime::TableChannel::Track& t = channel.tracks[joint];
      const size_t row = channel.first_step_row() + k;
      EXPECT_EQ(channel.step_joints[k], joint) << what << " frame " << frame;
      EXPECT_EQ(channel.frames(row).frame0, frame) << what << " frame " << frame;
      EXPECT_EQ(channel.frames(row).frame1, int32_t(t.frames[key + 1])) << what << " frame " << frame;
      EXPECT_EQ(channel.row(channel.row_of_key(t, key)), channel.row(row)) << what << " frame " << frame;
    }
    EXPECT_EQ(channel.step_frame_index(frame), entry) << what;
    ++entry;
  }
  EXPECT_EQ(channel.step_frames.back().frame, int32_t(samples - 1)) << what;
  EXPECT_EQ(channel.step_frames.back().first, channel.step_joints.size()) << what;
  // The first segments come first, joint after joint; every row is some key's, once.
  for (uint32_t j = 0; j < channel.tracks.size(); ++j)
    EXPECT_EQ(channel.row(channel.row_of_key(channel.tracks[j], 0)), channel.row(j))
        << what << " joint " << j;
  std::vector<uint32_t> rows;
  for (const runtime::TableChannel::Track& t : channel.tracks)
    for (uint32_t key = 0; key + 1 < t.frames.size(); ++key) rows.push_back(channel.row_of_key(t, key));
  std::sort(rows.begin(), rows.end());
  for (size_t r = 0; r < rows.size(); ++r) ASSERT_EQ(rows[r], r) << what;
  EXPECT_EQ(rows.size(), channel.rows()) << what;
}

// Row counts, and each frame's row is that of the segment a refresh decodes.
TEST(SegmentTable, HoldsOneRowPerSegmentAndFindsEachFramesRow) {
  for (const Codec codec : kCodecs) {
    const CompressedClip& clip = testing::compressed_synthetic(codec, 17, 90);
    const SegmentTable table(clip);
    const runtime::TrackViews views = runtime::validated_track_views(clip);
    const SegmentTable::Rows& rows = table.rows();
    size_t expected = 0;
    for (const auto& [channel, tracks] :
         {std::pair{&rows.rotation, &views.rotation}, std::pair{&rows.translation, &views.translation},
          std::pair{&rows.scale, &views.scale}}) {
      ASSERT_EQ(channel->tracks.size(), clip.num_joints());
      for (size_t j = 0; j < clip.num_joints(); ++j) {
        const codec::TrackView& view = (*tracks)[j];
        const bool animated = view.header.kind == TrackKind::animated;
        const size_t segments = animated ? view.frames.size() - 1 : 1;
        expected += segments;
        // The row of each frame where there are at most 4 frames a segment, else searched.
        const bool dense = segments > 1 && clip.num_samples - 1 <= 4 * segments;
        const runtime::TableChannel::Track& t = channel->tracks[j];
        EXPECT_EQ(t.column != runtime::TableChannel::kSearch, dense)
            << codec_name(codec) << " joint " << j << ": " << segments << " segments";
        for (uint32_t frame = 0; frame + 1 < clip.num_samples; ++frame) {
          const uint32_t key = animated ? codec::segment_key(view.frames, frame) : 0;
          const uint32_t row = channel->row_at(t, frame);
          ASSERT_EQ(channel->row(row), channel->row(channel->row_of_key(t, key)))
              << codec_name(codec) << " joint " << j << " frame " << frame;
          ASSERT_EQ(channel->frames(row).frame0, int32_t(t.frames[key]));
          ASSERT_EQ(channel->frames(row).frame1, int32_t(t.frames[key + 1]));
        }
      }
    }
    for (const runtime::TableChannel* channel : {&rows.rotation, &rows.translation, &rows.scale})
      expect_step_frames_of_keys(*channel, clip.num_samples, codec_name(codec));
    EXPECT_EQ(table.segments(), expected) << codec_name(codec);
    EXPECT_GT(expected, 3 * clip.num_joints()) << codec_name(codec);  // animated tracks there
    EXPECT_EQ(table.bytes(), SegmentTable::bytes_for(clip, clip.variant)) << codec_name(codec);
    EXPECT_GE(table.bytes(), expected * rows.translation.width() * sizeof(float));
    EXPECT_EQ(&table.clip(), &clip);
  }
}

// A table's size is known before it is built, and memory stays proportional to the
// keys even where a clip has very many samples and few keys.
TEST(SegmentTable, BytesForCountsWhatATableHolds) {
  for (const Codec codec : kCodecs)
    for (const Variant variant : variants_of(codec)) {
      const CompressedClip& clip = testing::compressed_synthetic(codec);
      EXPECT_EQ(SegmentTable(clip, variant).bytes(), SegmentTable::bytes_for(clip, variant))
          << codec_name(codec) << " " << variant_name(variant);
    }
  EXPECT_THROW(SegmentTable::bytes_for(testing::compressed_synthetic(Codec::expmap), Variant::onlerp), Error);
  // The same keys 100 000 frames apart in a clip of 2^24 samples: every track searched.
  CompressedClip stretched = testing::compressed_synthetic(Codec::velocity);
  for (uint32_t& frame : stretched.key_frames) frame *= 100000;
  stretched.num_samples = 47 * 100000 + 1;
  ASSERT_LE(stretched.num_samples, 1u << 24);
  const SegmentTable table(stretched);
  EXPECT_TRUE(table.rows().rotation.rows_by_frame.empty());
  EXPECT_GT(expect_searched_rows_of_keys(table.rows().rotation, stretched.num_samples, 997), 0u);
  EXPECT_LT(table.bytes(), 64 * table.segments() + 4096);
  Context tabled(table, best_isa()), plain(stretched, stretched.variant, best_isa());
  std::vector<Transformf> x(stretched.num_joints()), y(stretched.num_joints());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> any(0.0, stretched.duration());
  for (int i = 0; i < 300; ++i) {
    const double t = i < 100 ? stretched.duration() * 0.3 + i / 60.0 : any(rng);
    sample(tabled, t, x);
    sample(plain, t, y);
    ASSERT_TRUE(same_bits(x, y)) << "t=" << t;
  }
}

// A clip of one sample (which the loader rejects, but a clip built in memory can
// be): every track played at frame 0, as without the table.
TEST(SegmentTable, PlaysAClipOfOneSampleAsWithoutIt) {
  CompressedClip clip = testing::compressed_synthetic(Codec::velocity);
  clip.num_samples = 1;
  std::optional<SegmentTable> table;
  try {
    table.emplace(clip);
  } catch (const Error&) {
    return;  // refusing it is fine too
  }
  Context tabled(*table, Isa::scalar), plain(clip, clip.variant, Isa::scalar);
  std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
  for (const double t : {0.0, 0.5, 3.0}) {
    sample(tabled, t, a);
    sample(plain, t, b);
    ASSERT_TRUE(same_bits(a, b)) << t;
  }
}

// One table, many instances on two threads (sample_batch): each as without it.
TEST(SegmentTable, OneTableServesACrowdOnTwoThreads) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity_chained, 23, 480);
  const SegmentTable table(clip);
  constexpr size_t kInstances = 24;
  std::vector<Context> tabled, plain;
  for (size_t i = 0; i < kInstances; ++i) {
    tabled.emplace_back(table, best_isa());
    plain.emplace_back(clip, default_variant(clip.codec), best_isa());
  }
  testing::expect_crowds_alike(tabled, plain, clip);
}

TEST(SegmentTable, AMovedTableKeepsWorkingAndTheMovedFromOneThrows) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity);
  SegmentTable first(clip);
  const size_t segments = first.segments();
  SegmentTable second(std::move(first));
  EXPECT_EQ(second.segments(), segments);
  Context context(second, best_isa());
  Context plain(clip, default_variant(clip.codec), best_isa());
  EXPECT_TRUE(testing::same_pose_at(context, plain, 0.37 * clip.duration()));
  EXPECT_THROW(first.segments(), Error);  // NOLINT(bugprone-use-after-move): what is tested
  EXPECT_THROW(Context(first, best_isa()), Error);
}

// time_playback(clip, timing) throws vela::Error saying `text`.
void expect_timing_refused(const CompressedClip& clip, const PlaybackTimingSettings& timing,
                           const std::string& text) {
  try {
    time_playback(clip, timing);
    ADD_FAILURE() << "accepted; expected an error saying \"" << text << "\"";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(SegmentTable, ContextsCheckTheVariantAndTimingChecksTheClip) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::expmap);
  const SegmentTable table(clip);
  EXPECT_THROW(SegmentTable(clip, Variant::slerp180_poly7), Error);  // not an expmap decoder
  EXPECT_EQ(table.variant(), clip.variant);
  const CompressedClip copy = clip;  // the same data at another address: not this clip
  PlaybackTimingSettings timing;
  timing.variant = default_variant(copy.codec);
  timing.segment_table = &table;
  expect_timing_refused(copy, timing, "segment table");  // of another clip object
  timing.variant = Variant::expmap_sincos;               // the table is of expmap_poly
  ASSERT_EQ(table.variant(), Variant::expmap_poly);
  expect_timing_refused(clip, timing, "decoder variant expmap-poly");
  timing.variant = table.variant();
  const SeekIndex index(clip);
  timing.seek_index = &index;
  expect_timing_refused(clip, timing, "not both");  // a seek index and a table
}

// A corrupt track: the table fails to build, naming the clip and the joint; or,
// where it builds, it plays exactly as decoding does.
// The layout needs key frames from 0 to the last frame, increasing (what a loaded file
// has): a clip built otherwise is refused by name, before and while building.
TEST(SegmentTable, RefusesKeyFramesThatDoNotIncreaseToTheLastFrame) {
  const CompressedClip& good = testing::compressed_synthetic(Codec::velocity_chained, 5, 90);
  const runtime::TrackViews views = runtime::validated_track_views(good);
  size_t joint = 0;
  while (joint < views.rotation.size() && (views.rotation[joint].header.kind != TrackKind::animated ||
                                           views.rotation[joint].frames.size() < 4))
    ++joint;
  ASSERT_LT(joint, views.rotation.size()) << "no rotation track with 4 keys";
  const size_t first = size_t(views.rotation[joint].frames.data() - good.key_frames.data());
  const size_t keys = views.rotation[joint].frames.size();
  const auto expect_refused = [&](const CompressedClip& bad, const std::string& message) {
    for (const auto& attempt :
         {std::function<void()>([&] { SegmentTable table(bad); }),
          std::function<void()>([&] { (void)SegmentTable::bytes_for(bad, bad.variant); })}) {
      try {
        attempt();
        ADD_FAILURE() << "accepted: " << message;
      } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("joint " + std::to_string(joint) + " rotation"), std::string::npos) << what;
        EXPECT_NE(what.find(message), std::string::npos) << what;
      }
    }
  };
  CompressedClip repeated = good;
  repeated.key_frames[first + 2] = repeated.key_frames[first + 1];
  expect_refused(repeated, "does not follow key 1");
  CompressedClip short_end = good;
  short_end.key_frames[first + keys - 1] -= 1;
  expect_refused(short_end, "not from 0 to the last frame");
}

TEST(SegmentTable, ACorruptTrackFailsTheBuildOrPlaysAsWithoutIt) {
  const auto build = [](const CompressedClip& clip) { return SegmentTable(clip); };
  const auto play = [](const CompressedClip& clip, const SegmentTable& table, size_t bit) {
    Context tabled(table, best_isa());
    Context plain(clip, default_variant(clip.codec), best_isa());
    std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
    std::mt19937 rng{uint32_t(bit)};
    std::uniform_real_distribution<double> any(0.0, clip.duration());
    for (int i = 0; i < 30; ++i) {
      const double t = any(rng);
      sample(tabled, t, a);
      sample(plain, t, b);  // (every key decoded once already: none throws)
      ASSERT_TRUE(same_bits(a, b)) << "bit " << bit << " t=" << t;
    }
  };
  testing::expect_corrupt_payloads_fail_or_play(
      testing::compressed_synthetic(Codec::velocity_chained, 23, 480), "segment table", build, play);
}

}  // namespace
}  // namespace vela
