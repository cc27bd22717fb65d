// Context + sample(): every codec × variant × supported ISA against sample_reference,
// every access pattern against a freshly built context, outputs that stop at the
// last joint, and the errors a caller can provoke.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "runtime/frame_position.h"
#include "runtime_test_clips.h"
#include "vela/error.h"
#include "vela/runtime.h"

namespace vela {
namespace {

constexpr Codec kCodecs[] = {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe};
constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};
constexpr Variant kVariants[] = {
    Variant::straightforward, Variant::slerp180_sincos, Variant::slerp180_poly5, Variant::slerp180_poly7,
    Variant::onlerp,          Variant::expmap_poly,     Variant::expmap_sincos,  Variant::nlerp};
constexpr float kCanary = -12345.5f;

double bound(Variant v) {
  if (v == Variant::slerp180_poly5) return 3e-4;
  if (v == Variant::onlerp) return 1e-3;
  return 2e-6;
}

double relative_error(Vec3f got, Vec3d want) {
  const Vec3d d = Vec3d(got) - want;
  return std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)}) /
         std::max({1.0, std::fabs(want.x), std::fabs(want.y), std::fabs(want.z)});
}

std::vector<double> probe_times(const CompressedClip& clip, uint32_t random, uint32_t seed) {
  std::vector<double> times;
  for (uint32_t i = 0; i < clip.num_samples; ++i) times.push_back(i / clip.sample_rate);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> any(-0.1, clip.duration() + 0.1);  // includes clamped times
  for (uint32_t i = 0; i < random; ++i) times.push_back(any(rng));
  return times;
}

bool same_bits(const std::vector<Transformf>& a, const std::vector<Transformf>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Transformf)) == 0;
}

TEST(RuntimeContext, EveryCodecVariantAndIsaMatchesTheReference) {
  for (const Codec codec : kCodecs) {
    const CompressedClip& clip = testing::compressed_synthetic(codec);
    const std::vector<double> times = probe_times(clip, 64, 3);
    std::vector<Transformd> exact(clip.num_joints());
    for (const Isa isa : kIsas) {
      if (!isa_supported(isa)) continue;
      for (const Variant variant : kVariants) {
        if (!variant_supports(codec, variant)) continue;
        Context context(clip, variant, isa);
        std::vector<Transformf> pose(clip.num_joints());
        double max_angle = 0, max_vector = 0;
        for (const double t : times) {
          sample(context, t, pose);
          sample_reference(clip, t, exact);
          for (size_t j = 0; j < pose.size(); ++j) {
            max_angle =
                std::max(max_angle, angle_between(normalize(Quatd(pose[j].rotation)), exact[j].rotation));
            max_vector = std::max({max_vector, relative_error(pose[j].translation, exact[j].translation),
                                   relative_error(pose[j].scale, exact[j].scale)});
          }
        }
        std::printf("[ bounds ] %-16s %-7s %-16s max_angle %.3g rad, max_vector_relative %.3g\n",
                    codec_name(codec), isa_name(isa), variant_name(variant), max_angle, max_vector);
        EXPECT_LE(max_angle, bound(variant))
            << codec_name(codec) << " " << isa_name(isa) << " " << variant_name(variant);
        EXPECT_LE(max_vector, 1e-5) << codec_name(codec) << " " << isa_name(isa) << " "
                                    << variant_name(variant);
      }
    }
  }
}

// Forward, backward, looping and random playback with one context give exactly the
// pose a fresh context gives at the same time (a fresh one refreshes every lane).
TEST(RuntimeContext, CachedSegmentsNeverChangeTheResult) {
  std::vector<const CompressedClip*> clips;
  for (const Codec codec : kCodecs) clips.push_back(&testing::compressed_synthetic(codec));
  // More chained tracks than one batch of lanes holds (16), so that queues compact.
  clips.push_back(&testing::compressed_synthetic(Codec::velocity_chained, 70));
  for (const CompressedClip* c : clips) {
    const CompressedClip& clip = *c;
    const Codec codec = clip.codec;
    const double d = clip.duration();
    std::vector<double> times;
    for (int i = 0; i <= 90; ++i) times.push_back(d * i / 90.0);                // forward
    for (double t = 0; t < d; t += 2.1 / clip.sample_rate) times.push_back(t);  // two keys a call
    for (int i = 90; i >= 0; --i) times.push_back(d * i / 90.0);                // backward
    for (int i = 0; i < 120; ++i) times.push_back(std::fmod(i / 45.0, d));      // looping
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> any(0.0, d);
    for (int i = 0; i < 60; ++i) times.push_back(any(rng));  // seeks
    for (const Isa isa : kIsas) {  // (each ISA batches chained crossings in its own lanes)
      if (!isa_supported(isa)) continue;
      Context playing(clip, default_variant(codec), isa);
      std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
      for (const double t : times) {
        sample(playing, t, a);
        Context fresh(clip, default_variant(codec), isa);
        sample(fresh, t, b);
        ASSERT_TRUE(same_bits(a, b)) << codec_name(codec) << " " << isa_name(isa) << " t=" << t;
      }
      playing.reset();
      sample(playing, times.back(), a);
      EXPECT_TRUE(same_bits(a, b));
    }
  }
}

// Where a time falls: whole frames exactly, the end of the clip as the last segment at
// frac 1, times before the start, NaN and times past the end clamped.
TEST(RuntimeContext, FramePositionsClampAndSplitTimes) {
  CompressedClip clip;
  clip.num_samples = 11;
  clip.sample_rate = 30;
  const auto at = [&](double time) { return runtime::frame_position(clip, time); };
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(at(3.0 / 30).frame, 3u);
  EXPECT_NEAR(at(3.0 / 30).frac, 0.0, 1e-12);
  EXPECT_EQ(at(3.25 / 30).frame, 3u);
  EXPECT_NEAR(at(3.25 / 30).frac, 0.25, 1e-12);
  EXPECT_EQ(at(9.5 / 30).frame, 9u);  // inside the last segment
  EXPECT_NEAR(at(9.5 / 30).frac, 0.5, 1e-12);
  for (const double end : {10.0 / 30, 99.0, inf}) {
    EXPECT_EQ(at(end).frame, 9u) << end;
    EXPECT_EQ(at(end).frac, 1.0) << end;
  }
  for (const double start : {0.0, -0.0, -1.0, -inf, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_EQ(at(start).frame, 0u) << start;
    EXPECT_EQ(at(start).frac, 0.0) << start;
  }
  for (const double rate : {0.0, -30.0, std::numeric_limits<double>::quiet_NaN()}) {  // (refused on load)
    clip.sample_rate = rate;
    for (const double t : {0.5, -0.5, inf}) EXPECT_EQ(at(t).frame, 0u) << rate << " " << t;
  }
  clip.sample_rate = 30;
  clip.num_samples = 1;  // one sample: always it
  EXPECT_EQ(at(5.0).frame, 0u);
  EXPECT_EQ(at(5.0).frac, 0.0);
}

TEST(RuntimeContext, JointCountsThatAreNotMultiplesOfTheWidth) {
  for (const uint32_t joints : {1u, 3u, 17u, 31u, 44u, 63u, 257u}) {
    const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity, joints, 12);
    const size_t n = clip.num_joints();
    ASSERT_EQ(n, joints);
    std::vector<Transformd> exact(n);
    for (const Isa isa : kIsas) {
      if (!isa_supported(isa)) continue;
      Context context(clip, Variant::slerp180_poly7, isa);
      std::vector<Transformf> aos(
          n + 2, Transformf({kCanary, kCanary, kCanary, kCanary}, {kCanary, kCanary, kCanary},
                            {kCanary, kCanary, kCanary}));
      std::vector<std::vector<float>> streams(10, std::vector<float>(n + 3, kCanary));
      PoseSoA soa;
      for (int c = 0; c < 4; ++c) soa.rotation[c] = streams[c].data();
      for (int c = 0; c < 3; ++c)
        soa.translation[c] = streams[4 + c].data(), soa.scale[c] = streams[7 + c].data();
      soa.capacity = n;
      for (const double t : {0.0, 0.13, 0.2, clip.duration()}) {
        sample(context, t, std::span<Transformf>(aos.data(), n));
        sample(context, t, soa);
        sample_reference(clip, t, exact);
        for (size_t j = n; j < aos.size(); ++j) ASSERT_EQ(aos[j].rotation.x, kCanary);
        for (const auto& s : streams)
          for (size_t j = n; j < s.size(); ++j) ASSERT_EQ(s[j], kCanary) << "SoA write past capacity";
        for (size_t j = 0; j < n; ++j) {
          ASSERT_EQ(streams[0][j], aos[j].rotation.x);
          ASSERT_EQ(streams[9][j], aos[j].scale.z);
          ASSERT_LE(angle_between(normalize(Quatd(aos[j].rotation)), exact[j].rotation), 2e-6);
        }
      }
    }
  }
}

TEST(RuntimeContext, ErrorsSayWhatIsWrong) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity);
  EXPECT_THROW(Context(clip, Variant::nlerp, Isa::scalar), Error);
  EXPECT_THROW(parse_isa("avx3"), Error);
  EXPECT_EQ(parse_isa("avx2"), Isa::avx2);
  for (const Isa isa : kIsas)
    if (!isa_supported(isa)) {
      EXPECT_THROW(Context(clip, Variant::slerp180_poly7, isa), Error);
    }
  Context context(clip, Variant::slerp180_poly7, Isa::scalar);
  std::vector<Transformf> small(clip.num_joints() - 1);
  EXPECT_THROW(sample(context, 0.0, small), Error);
  PoseSoA soa;
  soa.capacity = clip.num_joints();
  EXPECT_THROW(sample(context, 0.0, soa), Error);  // null streams
  std::vector<Transformd> exact(1);
  EXPECT_THROW(sample_reference(clip, 0.0, exact), Error);
}

// The header of the clip's last animated rotation track (null if none).
TrackHeader* last_animated_rotation(CompressedClip& clip) {
  TrackHeader* animated = nullptr;
  for (TrackHeader& h : clip.rotations)
    if (h.kind == TrackKind::animated) animated = &h;
  return animated;
}

// A Context checks every track once, when it is built (key crossings then trust the
// checked views): a header pointing outside the clip's arrays fails there, not mid-play.
TEST(RuntimeContext, MalformedTracksAreRejectedAtConstruction) {
  for (const Codec codec : kCodecs) {
    CompressedClip clip = testing::compressed_synthetic(codec);
    TrackHeader* animated = last_animated_rotation(clip);
    ASSERT_NE(animated, nullptr) << codec_name(codec);
    animated->first_key = uint32_t(clip.key_frames.size());
    EXPECT_THROW(Context(clip, default_variant(codec), Isa::scalar), Error) << codec_name(codec);
    std::vector<Transformd> exact(clip.num_joints());
    EXPECT_THROW(sample_reference(clip, 0.0, exact), Error) << codec_name(codec);
  }
}

// A bind rotation track plays the skeleton's bind quaternion normalized, as the codec's
// decoder (through which the compressor measured the clip) and the reference play it:
// a bind pose scaled away from unit length changes nothing.
TEST(RuntimeContext, BindRotationsPlayNormalized) {
  for (const Codec codec : kCodecs) {
    CompressedClip clip = testing::compressed_synthetic(codec);
    TrackHeader* track = last_animated_rotation(clip);  // (made a bind track: the clip has none)
    ASSERT_NE(track, nullptr) << codec_name(codec);
    track->kind = TrackKind::bind;
    track->num_params = 0;
    const size_t joint = size_t(track - clip.rotations.data());
    const double t = 0.37 * clip.duration();
    std::vector<Transformf> unit(clip.num_joints()), scaled(clip.num_joints());
    for (const Isa isa : kIsas) {
      if (!isa_supported(isa)) continue;
      CompressedClip doubled = clip;
      doubled.skeleton.bind_pose[joint].rotation = clip.skeleton.bind_pose[joint].rotation * 2.0;
      Context a(clip, default_variant(codec), isa), b(doubled, default_variant(codec), isa);
      sample(a, t, unit);
      sample(b, t, scaled);
      EXPECT_TRUE(same_bits(unit, scaled)) << codec_name(codec) << " " << isa_name(isa);
      const Quatf q = scaled[joint].rotation;
      EXPECT_NEAR(std::sqrt(double(dot(q, q))), 1.0, 1e-6) << codec_name(codec) << " " << isa_name(isa);
    }
  }
}

// Key frames that do not increase from 0 to the last frame (a clip built in memory; a
// loaded file's always do) are refused when a Context is built, naming the track: the
// segment searches and the batched decoders rely on them.
TEST(RuntimeContext, KeyFramesOutOfOrderAreRejectedAtConstruction) {
  for (const Codec codec : kCodecs) {
    const CompressedClip& good = testing::compressed_synthetic(codec);
    size_t joint = 0;
    while (joint < good.rotations.size() &&
           (good.rotations[joint].kind != TrackKind::animated || good.rotations[joint].num_keys < 3))
      ++joint;
    ASSERT_LT(joint, good.rotations.size()) << codec_name(codec);
    const TrackHeader& h = good.rotations[joint];
    const auto expect_refused = [&](const CompressedClip& bad, const std::string& message) {
      try {
        Context context(bad, default_variant(codec), Isa::scalar);
        ADD_FAILURE() << codec_name(codec) << ": accepted: " << message;
      } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("joint " + std::to_string(joint) + " rotation: " + message), std::string::npos)
            << what;
      }
    };
    CompressedClip repeated = good;
    repeated.key_frames[h.first_key + 2] = repeated.key_frames[h.first_key + 1];
    expect_refused(repeated, "key 2 at frame");
    CompressedClip short_end = good;
    short_end.key_frames[h.first_key + h.num_keys - 1] -= 1;
    expect_refused(short_end, "key frames run from 0");
    Context accepted(good, default_variant(codec), Isa::scalar);  // (the clip itself plays)
  }
}

// A key that cannot be decoded (a pose width no layout has, in a clip built in memory:
// 21 bits a component make a key wider than one read) fails where it is played, every
// time: the segment being decoded is left blank, not half written and resumed from.
TEST(RuntimeContext, AKeyThatCannotBeDecodedFailsEveryTime) {
  for (const Codec codec : {Codec::keyframe, Codec::velocity}) {
    CompressedClip clip = testing::compressed_synthetic(codec);
    TrackHeader* animated = last_animated_rotation(clip);
    ASSERT_NE(animated, nullptr) << codec_name(codec);
    animated->bits[0] = 21;  // smallest three: 2 to 20 bits a component
    Context context(clip, default_variant(codec), Isa::scalar);
    std::vector<Transformf> pose(clip.num_joints());
    for (int attempt = 0; attempt < 3; ++attempt)
      EXPECT_THROW(sample(context, 0.5 / clip.sample_rate, pose), Error) << codec_name(codec);
  }
}

// A clip built in memory is not checked value by value as a loaded file is: a
// velocity_chained track corrupted past a half turn fails where playback reaches it.
// The failure must repeat there (no half-stepped cursor taken for a good one), and
// the Context must still play everything before it exactly as a fresh one.
TEST(RuntimeContext, ACorruptChainedKeyFailsWhereItIsPlayedAndNowhereElse) {
  const CompressedClip& good = testing::compressed_synthetic(Codec::velocity_chained);
  std::vector<double> forward;  // 2.5 samples per source frame: mostly one step per crossing
  for (uint32_t i = 0; i * 0.4 < good.num_samples; ++i) forward.push_back(i * 0.4 / good.sample_rate);
  int failures_checked = 0;
  for (size_t bit = good.payload.size() * 4; bit < good.payload.size() * 8 && failures_checked < 6;
       bit += 7) {
    CompressedClip clip = good;
    clip.payload[bit / 8] ^= uint8_t(1u << (bit % 8));
    for (const Isa isa : {Isa::scalar, best_isa()}) {
      Context playing(clip, default_variant(clip.codec), isa);
      std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
      size_t failed = forward.size();
      for (size_t i = 0; i < forward.size() && failed == forward.size(); ++i) {
        try {
          sample(playing, forward[i], a);
        } catch (const Error&) {
          failed = i;
        }
      }
      if (failed == forward.size() || failed == 0) continue;
      ++failures_checked;
      // The pose before: inside the fresh window of the refresh before the failure,
      // which must not be trusted for the lanes the failed refresh had changed.
      sample(playing, forward[failed - 1], a);
      Context before(clip, default_variant(clip.codec), isa);
      sample(before, forward[failed - 1], b);
      ASSERT_TRUE(same_bits(a, b)) << "bit " << bit << " " << isa_name(isa) << " just before the failure";
      EXPECT_THROW(sample(playing, forward[failed], a), Error) << "bit " << bit << " " << isa_name(isa);
      for (size_t i = 0; i < failed; ++i) {
        sample(playing, forward[i], a);
        Context fresh(clip, default_variant(clip.codec), isa);
        sample(fresh, forward[i], b);
        ASSERT_TRUE(same_bits(a, b)) << "bit " << bit << " " << isa_name(isa) << " t=" << forward[i];
      }
      EXPECT_THROW(sample(playing, forward[failed], a), Error) << "bit " << bit << " " << isa_name(isa);
      // Seeks anywhere, past the corrupt key's anchor span too: a time fails in the
      // playing Context exactly when it fails in a fresh one, else gives its bits.
      std::mt19937 rng{uint32_t(bit)};
      std::uniform_real_distribution<double> any(0.0, clip.duration());
      for (int i = 0; i < 40; ++i) {
        const double t = any(rng);
        Context fresh(clip, default_variant(clip.codec), isa);
        bool fresh_fails = false, playing_fails = false;
        try {
          sample(fresh, t, b);
        } catch (const Error&) {
          fresh_fails = true;
        }
        try {
          sample(playing, t, a);
        } catch (const Error&) {
          playing_fails = true;
        }
        ASSERT_EQ(playing_fails, fresh_fails) << "bit " << bit << " " << isa_name(isa) << " t=" << t;
        if (!fresh_fails) {
          ASSERT_TRUE(same_bits(a, b)) << "bit " << bit << " " << isa_name(isa) << " t=" << t;
        }
      }
    }
  }
  EXPECT_GT(failures_checked, 0) << "no bit flip made playback fail";
}

// Seeks in a clip with more animated chained tracks than a kernel call has lanes
// (tracks wait for a lane; finished ones are packed away), one bit of the payload
// flipped so that some seeks fail while the other tracks' chains are midway: every
// time must then fail in the playing Context exactly when it fails in a fresh one,
// else give its bits (a cursor left with a pose not of its key would give others).
// Most seeks step forward a little, so that the cursors walk on from where they are.
TEST(RuntimeContext, AChainedSeekThatFailsMidwayLeavesTheOtherCursorsRight) {
  const CompressedClip& good = testing::compressed_synthetic(Codec::velocity_chained, 40, 200);
  size_t chained = 0;
  for (const TrackHeader& h : good.rotations) chained += h.kind == TrackKind::animated ? 1 : 0;
  ASSERT_GT(chained, 16u) << "(the lanes of a kernel call)";
  const auto fails = [](Context& context, double t, std::vector<Transformf>& pose) {
    try {
      sample(context, t, pose);
      return false;
    } catch (const Error&) {
      return true;
    }
  };
  int failed_seeks = 0, flips_checked = 0;
  for (size_t bit = good.payload.size() * 4; bit < good.payload.size() * 8 && flips_checked < 4; bit += 7) {
    CompressedClip clip = good;
    clip.payload[bit / 8] ^= uint8_t(1u << (bit % 8));
    std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
    bool any_fails = false;  // (most flips give other valid velocities: those are skipped)
    for (int i = 0; i < 16 && !any_fails; ++i) {
      Context fresh(clip, default_variant(clip.codec), Isa::scalar);
      any_fails = fails(fresh, clip.duration() * (i + 0.5) / 16, b);
    }
    if (!any_fails) continue;
    ++flips_checked;
    for (const Isa isa : {Isa::scalar, best_isa()}) {
      Context playing(clip, default_variant(clip.codec), isa);
      std::mt19937 rng{uint32_t(bit)};
      std::uniform_real_distribution<double> anywhere(0.0, clip.duration()),
          ahead(0.0, 8.0 / clip.sample_rate);
      double t = 0;
      for (int i = 0; i < 120; ++i) {
        t = i % 4 == 0 ? anywhere(rng) : std::min(t + ahead(rng), clip.duration());
        Context fresh(clip, default_variant(clip.codec), isa);
        const bool fresh_fails = fails(fresh, t, b), playing_fails = fails(playing, t, a);
        failed_seeks += playing_fails ? 1 : 0;
        ASSERT_EQ(playing_fails, fresh_fails) << "bit " << bit << " " << isa_name(isa) << " t=" << t;
        if (!fresh_fails) {
          ASSERT_TRUE(same_bits(a, b)) << "bit " << bit << " " << isa_name(isa) << " t=" << t;
        }
      }
    }
  }
  EXPECT_GT(failed_seeks, 0) << "no bit flip made a seek fail";
}

TEST(RuntimeContext, VelaIsaSelectsOrRefuses) {
  const char* saved = std::getenv("VELA_ISA");
  const std::string keep = saved ? saved : "";
  setenv("VELA_ISA", "scalar", 1);
  EXPECT_EQ(default_isa(), Isa::scalar);
  const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity);
  EXPECT_EQ(Context(clip).isa(), Isa::scalar);
  EXPECT_EQ(Context(clip).variant(), clip.variant);
  setenv("VELA_ISA", "avx9000", 1);
  EXPECT_THROW(default_isa(), Error);
  for (const Isa isa : kIsas) {
    if (isa_supported(isa)) continue;
    setenv("VELA_ISA", isa_name(isa), 1);
    try {
      default_isa();
      ADD_FAILURE() << "unsupported " << isa_name(isa) << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("not support"), std::string::npos) << e.what();
    }
  }
  if (saved) {
    setenv("VELA_ISA", keep.c_str(), 1);
  } else {
    unsetenv("VELA_ISA");
  }
  EXPECT_EQ(default_isa(), saved ? parse_isa(keep) : best_isa());
  EXPECT_TRUE(isa_supported(Isa::scalar));
  EXPECT_TRUE(isa_supported(best_isa()));
}

}  // namespace
}  // namespace vela
