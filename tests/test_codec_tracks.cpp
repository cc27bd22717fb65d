// The codecs one track at a time: keys decode to what the encoder fitted, the
// chained poses are the encoder's bit for bit (with and without `previous`), the
// segment models reach the source at every key, and names round-trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "codec/chain_cursors.h"
#include "codec/chain_math.h"
#include "codec/codecs.h"
#include "codec/track_view.h"
#include "vela/compressed_clip.h"
#include "vela/error.h"
#include "vela/segment.h"

namespace vela {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A smooth random rotation track with some fast stretches.
std::vector<Quatd> wavy_track(uint32_t samples, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Vec3d a{unit(rng), unit(rng), unit(rng)}, b{unit(rng), unit(rng), unit(rng)};
  std::vector<Quatd> q(samples);
  for (uint32_t s = 0; s < samples; ++s) {
    const double t = double(s) / 10.0;
    q[s] = quat_exp(a * std::sin(t) * 2.0 + b * std::cos(1.7 * t) * 1.5);
    if (s % 3 == 1) q[s] = -q[s];  // sign flips must not matter
  }
  return q;
}

std::vector<uint32_t> every_nth(uint32_t samples, uint32_t n) {
  std::vector<uint32_t> frames;
  for (uint32_t f = 0; f + 1 < samples; f += n) frames.push_back(f);
  frames.push_back(samples - 1);
  return frames;
}

bool same_bits(Quatd a, Quatd b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Decodes every key of a chained track by a seek from its anchor and from the key
// before; both must be the encoder's chain bit for bit. Returns the segments.
std::vector<RotationSegment> decode_both_ways(const codec::TrackView& view,
                                              const std::vector<Quatd>& encoder_poses) {
  std::vector<RotationSegment> segments;
  for (uint32_t k = 0; k + 1 < view.frames.size(); ++k) {
    const RotationSegment seeked = codec::decode_velocity_chained_key(view, k, nullptr);
    const RotationSegment chained =
        codec::decode_velocity_chained_key(view, k, k > 0 ? &segments.back() : nullptr);
    EXPECT_TRUE(same_bits(seeked.q, encoder_poses[k])) << "key " << k;
    EXPECT_TRUE(same_bits(chained.q, encoder_poses[k])) << "key " << k;
    EXPECT_EQ(seeked.speed, chained.speed) << "key " << k;
    segments.push_back(chained);
  }
  return segments;
}

uint64_t velocity_chained_bits(const codec::EncodedTrack& track) {
  return track_payload_bits(Codec::velocity_chained, true, track.header, track.const_bytes());
}

codec::RotationTrackInput input_for(const std::vector<Quatd>& q, const std::vector<uint32_t>& frames,
                                    codec::FieldBits bits) {
  codec::RotationTrackInput in;
  in.samples = q;
  in.frames = frames;
  in.bits = bits;
  in.anchor_keys = 5;
  in.anchor_frames = 1e9;
  return in;
}

TEST(CodecTracks, ChainedDecodeIsTheEncodersChainBitForBit) {
  const uint32_t samples = 400;
  const std::vector<Quatd> q = wavy_track(samples, 7);
  const std::vector<uint32_t> frames = every_nth(samples, 3);
  std::vector<Quatd> encoder_poses;
  const codec::EncodedTrack track = codec::encode_rotation_track(
      Codec::velocity_chained, input_for(q, frames, {{14, 12, 12}}), &encoder_poses);
  ASSERT_EQ(encoder_poses.size(), frames.size() - 1);
  ASSERT_GT(track.anchors.size(), 5u);
  const codec::TrackView view = track.view(samples, Codec::velocity_chained);
  decode_both_ways(view, encoder_poses);
}

// Blocks on grids of different coarseness: every key, whether reached by a seek
// from its anchor or from the key before (across block and grid changes), is the
// encoder's pose bit for bit, and each key's error is bounded by its own block's grid.
TEST(CodecTracks, ChainedBlocksOnCoarserGridsDecodeLikeTheEncoder) {
  const uint32_t samples = 300;
  const std::vector<Quatd> q = wavy_track(samples, 5);
  const std::vector<uint32_t> frames = every_nth(samples, 1);
  codec::RotationTrackInput in = input_for(q, frames, {{18, 14, 0}});
  in.anchor_keys = 64;
  const std::vector<uint8_t> coarsening = {0, 3, 1, 2, 2, 0, 3, 3, 1, 0, 2, 1, 3, 0, 1, 2, 3, 0, 0};
  in.block_coarsening = coarsening;
  std::vector<Quatd> encoder_poses;
  const codec::EncodedTrack track = codec::encode_rotation_track(Codec::velocity_chained, in, &encoder_poses);
  ASSERT_EQ(track.bits.bit_size(), velocity_chained_bits(track));
  const codec::TrackView view = track.view(samples, Codec::velocity_chained);
  EXPECT_EQ(codec::velocity_chained_problem(view), "");
  const std::vector<RotationSegment> segments = decode_both_ways(view, encoder_poses);
  for (uint32_t k = 0; k < segments.size(); ++k) {
    // The pose the key's velocity reaches is the source within its grid's rounding.
    const double step = std::ldexp(1.0, coarsening[k / codec::kChainedBlockKeys] - 14);
    EXPECT_LE(angle_between(codec::chain_end(segments[k]), q[frames[k + 1]]),
              std::sqrt(3.0) * step / 2 + 1e-12)
        << "key " << k;
  }
  // Resuming from a segment several blocks back (inside the anchor's span), or from a
  // blank or foreign segment (ignored), gives the same key as a seek.
  RotationSegment blank;
  for (const uint32_t from : {0u, 3u, 17u, 40u, 63u})
    for (const uint32_t to : {from + 1, from + 16, from + 33, 63u}) {
      if (to <= from || to >= 64) continue;
      const RotationSegment resumed = codec::decode_velocity_chained_key(view, to, &segments[from]);
      EXPECT_TRUE(same_bits(resumed.q, encoder_poses[to])) << from << " -> " << to;
      EXPECT_EQ(resumed.speed, segments[to].speed) << from << " -> " << to;
    }
  EXPECT_TRUE(same_bits(codec::decode_velocity_chained_key(view, 20, &blank).q, encoder_poses[20]));
  // The same track on the track's own grid everywhere is larger.
  in.block_coarsening = {};
  EXPECT_GT(codec::encode_rotation_track(Codec::velocity_chained, in).bits.bit_size(), track.bits.bit_size());
}

// The keys a cursor visits: forward key by key (across blocks and anchors), then
// jumps forward inside an anchor's span and past anchors, backwards, and the same key
// twice.
std::vector<uint32_t> cursor_visits(uint32_t keys) {
  std::vector<uint32_t> visits;
  for (uint32_t k = 0; k < keys; ++k) visits.push_back(k);
  for (const uint32_t k : {3u, 9u, 9u, 40u, 41u, 17u, 0u, 63u, 64u, 5u, 130u, 129u, 131u})
    if (k < keys) visits.push_back(k);
  return visits;
}

// A runtime cursor, whatever order it is moved in, gives every key's segment bit for
// bit as the encoder's chain and a decode from the anchor.
TEST(CodecTracks, ChainCursorsDecodeLikeTheEncoderInAnyOrder) {
  const uint32_t samples = 300;
  const std::vector<Quatd> q = wavy_track(samples, 11);
  const std::vector<uint32_t> frames = every_nth(samples, 2);
  codec::RotationTrackInput in = input_for(q, frames, {{16, 13, 0}});
  in.anchor_keys = 32;
  const std::vector<uint8_t> coarsening = {0, 2, 1, 3, 0, 1, 2, 3, 0, 1};
  in.block_coarsening = coarsening;
  std::vector<Quatd> encoder_poses;
  const codec::EncodedTrack track = codec::encode_rotation_track(Codec::velocity_chained, in, &encoder_poses);
  const codec::TrackView view = track.view(samples, Codec::velocity_chained);
  ASSERT_GT(track.anchors.size(), 3u);
  std::optional<codec::RotationChainCursor> cursor;
  for (const uint32_t k : cursor_visits(uint32_t(frames.size() - 1))) {
    const RotationSegment s = codec::chained_rotation_segment(view, k, cursor);
    const RotationSegment seeked = codec::decode_velocity_chained_key(view, k, nullptr);
    ASSERT_TRUE(same_bits(s.q, encoder_poses[k])) << "key " << k;
    ASSERT_EQ(s.speed, seeked.speed) << "key " << k;
    ASSERT_EQ(std::memcmp(&s.axis, &seeked.axis, sizeof s.axis), 0) << "key " << k;
    ASSERT_EQ(cursor->key, k);
  }
  std::optional<codec::RotationChainCursor> past_end;
  EXPECT_THROW(codec::chained_rotation_segment(view, uint32_t(frames.size() - 1), past_end), Error);

  codec::VectorTrackInput vin;
  std::vector<Vec3d> v(samples);
  for (uint32_t s = 0; s < samples; ++s) v[s] = {std::sin(s / 9.0), 0.5 * s, -std::cos(s / 4.0)};
  vin.samples = v;
  vin.frames = frames;
  vin.bits = {{0, 18, 0}};
  vin.anchor_keys = 32;
  vin.block_coarsening = coarsening;
  const codec::EncodedTrack vtrack = codec::encode_chained_vector_track(vin);
  const codec::TrackView vview = vtrack.view(samples, Codec::velocity_chained);
  std::optional<codec::VectorChainCursor> vcursor;
  for (const uint32_t k : cursor_visits(uint32_t(frames.size() - 1))) {
    const VectorSegment s = codec::chained_vector_segment(vview, k, vcursor);
    const VectorSegment seeked = codec::decode_vector(vview, frames[k], {0, 0, 0});
    ASSERT_EQ(std::memcmp(&s.value, &seeked.value, sizeof s.value), 0) << "key " << k;
    ASSERT_EQ(std::memcmp(&s.displacement, &seeked.displacement, sizeof s.value), 0) << "key " << k;
    ASSERT_EQ(vcursor->key, k);
  }
}

// A cursor whose decode throws (a corrupt key) is dropped, not left half-moved: the
// next call starts again from an anchor instead of returning stale values for the key
// the cursor claimed. The corrupt track is found by flipping payload bits until a
// walk throws past the first key.
TEST(CodecTracks, ACursorThatFailsToDecodeIsDropped) {
  const uint32_t samples = 300;
  const std::vector<uint32_t> frames = every_nth(samples, 2);
  const std::vector<Quatd> q = wavy_track(samples, 3);  // (the input refers to it)
  codec::RotationTrackInput in = input_for(q, frames, {{16, 13, 0}});
  in.anchor_keys = 32;
  const codec::EncodedTrack track = codec::encode_rotation_track(Codec::velocity_chained, in);
  const std::span<const uint8_t> original = track.const_bytes();
  const uint32_t segments = uint32_t(frames.size() - 1);
  for (size_t bit = original.size() * 8 / 2; bit < original.size() * 8; ++bit) {
    std::vector<uint8_t> bytes(original.begin(), original.end());
    bytes[bit / 8] ^= uint8_t(1u << (bit % 8));
    const codec::TrackView view{track.header, track.frames, track.anchors,          track.params,
                                bytes,        samples,      Codec::velocity_chained};
    std::optional<codec::RotationChainCursor> cursor;
    uint32_t failed_at = 0;
    for (uint32_t k = 0; k < segments && failed_at == 0; ++k) {
      try {
        codec::chained_rotation_segment(view, k, cursor);
      } catch (const Error&) {
        failed_at = k;
      }
    }
    if (failed_at == 0) continue;
    EXPECT_FALSE(cursor.has_value()) << "cursor kept after a failure at key " << failed_at;
    EXPECT_THROW(codec::chained_rotation_segment(view, failed_at, cursor), Error);
    const RotationSegment again = codec::chained_rotation_segment(view, 0, cursor);
    EXPECT_TRUE(same_bits(again.q, codec::decode_velocity_chained_key(view, 0, nullptr).q));
    return;
  }
  FAIL() << "no bit flip made the track fail to decode";
}

// A half turn per key on a coarse grid: rounding must not push a velocity past π.
TEST(CodecTracks, ChainedVelocitiesNeverPassAHalfTurn) {
  std::vector<Quatd> q;
  for (uint32_t s = 0; s < 40; ++s) q.push_back(quat_exp(Vec3d{0.6, 0.0, 0.8} * (kPi * 0.9999 * s)));
  const std::vector<uint32_t> frames = every_nth(40, 1);
  for (const uint8_t grid : {4, 5, 6, 10}) {
    codec::RotationTrackInput in = input_for(q, frames, {{16, grid, 0}});
    const std::vector<uint8_t> coarsening(3, 3);
    in.block_coarsening = coarsening;
    const codec::EncodedTrack track = codec::encode_rotation_track(Codec::velocity_chained, in);
    EXPECT_EQ(codec::velocity_chained_problem(track.view(40, Codec::velocity_chained)), "") << int(grid);
  }
}

TEST(CodecTracks, ChainedErrorDoesNotAccumulate) {
  const uint32_t samples = 2000;
  const std::vector<Quatd> q = wavy_track(samples, 3);
  const std::vector<uint32_t> frames = every_nth(samples, 1);
  codec::RotationTrackInput in = input_for(q, frames, {{16, 12, 12}});
  in.anchor_keys = 100000;  // one anchor: the chain runs 2000 keys
  std::vector<Quatd> poses;
  codec::encode_rotation_track(Codec::velocity_chained, in, &poses);
  double worst = 0;
  for (size_t k = 0; k < poses.size(); ++k) worst = std::max(worst, angle_between(poses[k], q[frames[k]]));
  // One velocity's quantization (a grid of 2^−12 rad), not 2000 of them.
  EXPECT_LT(worst, 2e-3);
}

TEST(CodecTracks, EveryCodecReachesTheSourceAtItsKeys) {
  const uint32_t samples = 120;
  const std::vector<Quatd> q = wavy_track(samples, 11);
  const std::vector<uint32_t> frames = every_nth(samples, 2);
  for (const Codec codec : {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe}) {
    const codec::FieldBits bits = codec::max_rotation_bits(codec);
    const codec::EncodedTrack track = codec::encode_rotation_track(codec, input_for(q, frames, bits));
    const codec::TrackView view = track.view(samples, codec);
    ASSERT_EQ(track.bits.bit_size(), track_payload_bits(codec, true, track.header, track.const_bytes()))
        << codec_name(codec);
    const RotationSegment* previous = nullptr;
    RotationSegment s;
    for (uint32_t k = 0; k + 1 < frames.size(); ++k) {
      s = codec::decode_rotation(view, frames[k], Quatd::identity(), previous);
      previous = &s;
      ASSERT_EQ(s.frame0, frames[k]);
      ASSERT_EQ(s.frame1, frames[k + 1]);
      const double span = double(s.frame1 - s.frame0);
      Quatd start, end;
      switch (codec) {
        case Codec::velocity:
        case Codec::velocity_chained:
          EXPECT_GE(s.speed, 0.0);
          EXPECT_LE(s.speed * span, kPi + 1e-12);
          start = evaluate_velocity(s, 0), end = evaluate_velocity(s, span);
          break;
        case Codec::expmap:
          EXPECT_LE(length(s.v0), 2 * kPi);
          EXPECT_LE(length(s.v0 + s.delta * span), 2 * kPi);
          start = evaluate_expmap(s, 0), end = evaluate_expmap(s, span);
          break;
        case Codec::keyframe:
          start = evaluate_keyframe(s, 0), end = evaluate_keyframe(s, span);
          break;
      }
      EXPECT_LT(angle_between(start, q[frames[k]]), 1e-5) << codec_name(codec) << " key " << k;
      EXPECT_LT(angle_between(end, q[frames[k + 1]]), 1e-5) << codec_name(codec) << " key " << k;
    }
  }
}

TEST(CodecTracks, ExpmapStaysWithinTwoPiOnASpinningTrack) {
  // Three turns about one axis over 90 samples: continuous logs grow past 2π.
  const uint32_t samples = 91;
  std::vector<Quatd> q(samples);
  for (uint32_t s = 0; s < samples; ++s) q[s] = from_axis_angle(Vec3d{0, 0.6, 0.8}, 6 * kPi * s / 90.0);
  const std::vector<uint32_t> frames = every_nth(samples, 3);
  const codec::EncodedTrack track = codec::encode_rotation_track(
      Codec::expmap, input_for(q, frames, codec::max_rotation_bits(Codec::expmap)));
  const codec::TrackView view = track.view(samples, Codec::expmap);
  for (uint32_t f = 0; f < samples; ++f) {
    const RotationSegment s = codec::decode_rotation(view, f, Quatd::identity(), nullptr);
    const double u = double(f - s.frame0);
    EXPECT_LE(length(s.v0 + s.delta * u), 2 * kPi) << f;
    // A 6° step per frame, lerped over 3 frames: within a small fraction of it.
    EXPECT_LT(angle_between(evaluate_expmap(s, u), q[f]), 1e-3) << f;
  }
}

TEST(CodecTracks, VectorTracksHandleZeroAndNegativeValues) {
  const uint32_t samples = 50;
  std::vector<Vec3d> v(samples);
  for (uint32_t s = 0; s < samples; ++s) v[s] = {1.0 - s / 10.0, 0.0, -2.0 * s};
  codec::VectorTrackInput in;
  in.samples = v;
  const std::vector<uint32_t> frames = every_nth(samples, 1);
  in.frames = frames;
  in.bits = {{20, 0, 20}};  // y is constant: 0 bits decode its range minimum
  const codec::EncodedTrack track = codec::encode_vector_track(in);
  const codec::TrackView view = track.view(samples, Codec::velocity);
  for (uint32_t f = 0; f < samples; ++f) {
    const VectorSegment s = codec::decode_vector(view, f, {9, 9, 9});
    EXPECT_LT(distance(evaluate_vector(s, double(f - s.frame0)), v[f]), 1e-4) << f;
  }
}

// velocity_chained translations: every key within its block's grid rounding of the
// source (the displacements are refitted from the decoded value), every frame
// between keys on the line between them, with sparse keys, blocks on coarser grids,
// negative and zero values, and a value far from the origin.
TEST(CodecTracks, ChainedVectorTracksReachTheSourceAtEveryKey) {
  const uint32_t samples = 400;
  std::vector<Vec3d> v(samples);
  for (uint32_t s = 0; s < samples; ++s)
    v[s] = {5000.0 + 30.0 * std::sin(s / 7.0), 0.0, -2.0 * s + 0.01 * double(s % 5)};
  const std::vector<uint32_t> frames = every_nth(samples, 2);
  codec::VectorTrackInput in;
  in.samples = v;
  in.frames = frames;
  in.bits = {{0, 20, 0}};  // 2^−12 units
  in.anchor_keys = 48;
  const std::vector<uint8_t> coarsening = {0, 1, 3, 2, 0, 3, 1, 1, 2, 0, 3, 2, 1};
  in.block_coarsening = coarsening;
  const codec::EncodedTrack track = codec::encode_chained_vector_track(in);
  ASSERT_EQ(track.bits.bit_size(),
            track_payload_bits(Codec::velocity_chained, false, track.header, track.const_bytes()));
  ASSERT_GT(track.anchors.size(), 3u);
  const codec::TrackView view = track.view(samples, Codec::velocity_chained);
  EXPECT_EQ(codec::chained_vector_problem(view), "");
  VectorSegment previous;
  for (uint32_t k = 0; k + 1 < frames.size(); ++k) {
    const VectorSegment s = codec::decode_vector(view, frames[k], {9, 9, 9});
    ASSERT_EQ(s.frame0, frames[k]);
    // Resumed from a segment up to 20 keys back (across blocks; from another anchor's
    // span it starts at the anchor instead), the same bits.
    if (k > 0) {
      const VectorSegment resumed = codec::decode_vector(view, frames[k], {9, 9, 9}, &previous);
      ASSERT_EQ(std::memcmp(&resumed.value, &s.value, sizeof s.value), 0) << "key " << k;
      ASSERT_EQ(std::memcmp(&resumed.displacement, &s.displacement, sizeof s.value), 0) << "key " << k;
    }
    if (k % 20 == 0) previous = s;
    const double step = std::ldexp(1.0, coarsening[std::min<size_t>(k / 16, coarsening.size() - 1)] - 12);
    const Vec3d end = evaluate_vector(s, double(s.frame1 - s.frame0));
    EXPECT_LE(distance(end, v[frames[k + 1]]), std::sqrt(3.0) * step / 2 * (1 + 1e-9)) << "key " << k;
    const Vec3d middle = evaluate_vector(s, 0.5 * double(s.frame1 - s.frame0));
    EXPECT_LT(distance(middle, (s.value + end) * 0.5), 1e-9) << "key " << k;
  }
}

// A constant segment holds the constant for every formula of its codec: the pose (and
// q1 = q, speed 0) for the velocity, velocity_chained and keyframe codecs, v0 = log q
// and delta 0 for the expmap codec (whose log is not computed for the others).
TEST(CodecTracks, ConstantAndBindSegmentsAreComplete) {
  const Quatd q = normalize(Quatd(0.1, 0.2, 0.3, 0.9));
  const codec::EncodedTrack track = codec::encode_constant_rotation(q);
  for (const Codec codec : {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe}) {
    const codec::TrackView view = track.view(10, codec);
    const RotationSegment s = codec::decode_rotation(view, 5, Quatd::identity(), nullptr);
    EXPECT_EQ(s.frame1, UINT32_MAX) << codec_name(codec);
    EXPECT_EQ(s.speed, 0.0) << codec_name(codec);
    EXPECT_LT(angle_between(s.q, q), 1e-6) << codec_name(codec);
    EXPECT_LT(angle_between(s.q1, q), 1e-6) << codec_name(codec);
    EXPECT_EQ(length(s.delta), 0.0) << codec_name(codec);
    for (const double u : {0.0, 3.5})
      EXPECT_LT(angle_between(evaluate_rotation(codec, s, u), q), 1e-6) << codec_name(codec) << " u " << u;
    if (codec == Codec::expmap) {
      EXPECT_LT(angle_between(quat_exp(s.v0), q), 1e-6);
    }
  }
}

TEST(CodecTracks, ChainSinCosMatchesLibm) {
  for (double x = 0; x <= kPi / 2; x += 0.001) {
    double s = 0, c = 0;
    codec::chain_sincos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 4e-16);
    EXPECT_NEAR(c, std::cos(x), 4e-16);
  }
}

// The chain's arithmetic is part of the file format: a saved velocity_chained clip
// decodes to its encoder's poses only if chain_step and chain_sincos round exactly as
// they did when it was written. This pins every bit of 100,000 chained steps (and as
// many sincos) to the values of format version 2's first implementation (a scalar
// Horner loop per series): a change of the arithmetic that moves one bit fails here.
TEST(CodecTracks, ChainArithmeticIsPinnedBitForBit) {
  uint64_t state = 0x5eed;
  const auto uniform = [&] {  // splitmix64
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  uint64_t hash = 1469598103934665603ull;  // FNV-1a over the bytes of every result
  const auto mix = [&](double d) {
    const uint64_t bits = std::bit_cast<uint64_t>(d);
    for (int i = 0; i < 8; ++i) {
      hash ^= (bits >> (8 * i)) & 255;
      hash *= 1099511628211ull;
    }
  };
  Quatd q = Quatd::identity();
  const double largest_component = 3.14159265358979 / 1.7320508075688772;  // |v| <= π
  for (int i = 0; i < 100000; ++i) {
    const Vec3d v{(2 * uniform() - 1) * largest_component, (2 * uniform() - 1) * largest_component,
                  (2 * uniform() - 1) * largest_component};
    q = codec::chain_step(q, v);
    for (const double c : {q.x, q.y, q.z, q.w}) mix(c);
    double s = 0, c = 0;
    codec::chain_sincos(uniform() * 1.5707963267948966, s, c);
    mix(s);
    mix(c);
  }
  EXPECT_EQ(hash, 0xcffb2e3664554a8cull);
}

TEST(CodecNames, RoundTripAndReject) {
  for (const Codec c : {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe}) {
    EXPECT_EQ(parse_codec(codec_name(c)), c);
    EXPECT_TRUE(variant_supports(c, default_variant(c)));
  }
  EXPECT_EQ(parse_codec("velocity_chained"), Codec::velocity_chained);
  EXPECT_EQ(parse_variant("slerp180-poly7"), Variant::slerp180_poly7);
  EXPECT_EQ(parse_variant("expmap_sincos"), Variant::expmap_sincos);
  EXPECT_THROW(parse_codec("zip"), Error);
  EXPECT_THROW(parse_variant("fast"), Error);
  EXPECT_FALSE(variant_supports(Codec::keyframe, Variant::onlerp));
  EXPECT_FALSE(variant_supports(Codec::expmap, Variant::nlerp));
}

// codec::segment_key (branchless) is the last key at or before the frame, clamped to
// the track's segments, as std::upper_bound finds it: for tracks of 2 to 300 keys and
// every frame from before the first to past the last.
TEST(CodecTracks, SegmentKeyIsTheLastKeyAtOrBeforeTheFrame) {
  std::mt19937 rng(11);
  size_t checked = 0;
  for (uint32_t keys = 2; keys <= 300; keys += 1 + keys / 8) {
    std::vector<uint32_t> frames;
    for (uint32_t k = 0, f = uint32_t(rng() % 3); k < keys; ++k, f += 1 + uint32_t(rng() % 5))
      frames.push_back(f);
    for (uint32_t frame = 0; frame <= frames.back() + 3; ++frame) {
      const ptrdiff_t at = (std::upper_bound(frames.begin(), frames.end(), frame) - frames.begin()) - 1;
      const uint32_t want = uint32_t(std::clamp<ptrdiff_t>(at, 0, ptrdiff_t(keys) - 2));
      ASSERT_EQ(codec::segment_key(frames, frame), want) << keys << " keys, frame " << frame;
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000u);
}

}  // namespace
}  // namespace vela
