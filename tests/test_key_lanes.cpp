// The batched key decoders (runtime::KeyBatch and the kernels of simd::VelocityKeys,
// KeyframeKeys, VectorKeys) of every supported ISA against the scalar decoders, bit
// for bit: rotation tracks of the three codecs and translation or scale tracks, of
// every field width they take, every code of every field up to
// 10 bits (samples and the edges above), segments shorter and longer than the
// tables of inverses; and the exact-quotient step the FMA ISAs use, for every code
// of every width up to 24 bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "codec/codecs.h"
#include "codec/track_view.h"
#include "runtime/context_state.h"
#include "runtime/key_batch.h"
#include "runtime/lane_writers.h"
#include "simd/dispatch.h"
#include "vela/quantize.h"
#include "vela/runtime.h"

namespace vela {
namespace {

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};

// One animated track built in memory: random codes, except that the field being
// swept takes every code of its width in turn (or, above 10 bits, samples and the
// edges), one field after the other.
struct Track {
  Codec codec;
  TrackHeader header;
  std::vector<uint8_t> payload;
  std::vector<float> params;
  std::vector<uint32_t> frames;

  codec::TrackView view() const {
    codec::TrackView v;
    v.header = header;
    v.frames = frames;
    v.params = params;
    v.payload = payload;
    v.num_samples = frames.back() + 1;
    v.codec = codec;
    return v;
  }
};

// The key's fields: {width, value} in layout order.
std::vector<std::pair<int, uint64_t>> key_fields(Codec codec, const uint8_t (&bits)[3],
                                                 const std::vector<uint64_t>& values) {
  switch (codec) {
    case Codec::keyframe:
      return {{2, values[0]}, {bits[0], values[1]}, {bits[0], values[2]}, {bits[0], values[3]}};
    case Codec::velocity:
      return {{2, values[0]},       {bits[0], values[1]}, {bits[0], values[2]}, {bits[0], values[3]},
              {bits[1], values[4]}, {bits[1], values[5]}, {bits[2], values[6]}};
    default:
      return {{bits[0], values[0]}, {bits[1], values[1]}, {bits[2], values[2]}};
  }
}

Track random_track(Codec codec, const uint8_t (&bits)[3], std::mt19937& rng) {
  Track t;
  t.codec = codec;
  const std::vector<std::pair<int, uint64_t>> layout = key_fields(codec, bits, std::vector<uint64_t>(7, 0));
  int key_bits = 0, widest = 0;
  for (const auto& [width, value] : layout) key_bits += width, widest = std::max(widest, width);
  const size_t fields = layout.size();
  const size_t per_field = widest <= 10 ? size_t(1) << widest : 600;
  const size_t keys = fields * per_field + 1;
  quant::BitWriter out;
  for (size_t k = 0; k < keys; ++k) {
    std::vector<uint64_t> values;
    for (size_t f = 0; f < fields; ++f) {
      const int width = layout[f].first;
      const uint64_t mask = width == 0 ? 0 : (uint64_t(1) << width) - 1;
      uint64_t v = rng() & mask;
      if (f == k % fields) {  // the swept field: every code, or samples with the edges
        const uint64_t i = k / fields;
        const uint64_t half = width < 2 ? 0 : (uint64_t(1) << (width - 1)) - 1;
        const uint64_t edges[] = {0, 1, half, half + 1, mask - 1, mask};
        v = widest <= 10 ? i & mask : (i < 6 ? edges[i] & mask : v);
      }
      values.push_back(v);
    }
    for (const auto& [width, value] : key_fields(codec, bits, values)) out.write(value, width);
  }
  t.payload = out.bytes();
  t.payload.resize(t.payload.size() + 8);  // (as a clip's payload: other tracks follow)
  uint32_t frame = 0;
  for (size_t k = 0; k < keys; ++k, frame += 1 + uint32_t(rng() % (k % 7 == 0 ? 400 : 6)))
    t.frames.push_back(frame);
  std::uniform_real_distribution<float> any(-3.0f, 3.0f), extent(0.0f, 4.0f);
  if (codec == Codec::velocity) t.params = {rng() % 5 == 0 ? 0.0f : extent(rng)};
  if (codec == Codec::expmap)
    t.params = {any(rng), any(rng), any(rng), extent(rng), rng() % 4 == 0 ? 0.0f : extent(rng), extent(rng)};
  TrackHeader& h = t.header;
  h.kind = TrackKind::animated;
  for (int i = 0; i < 3; ++i) h.bits[i] = codec == Codec::keyframe && i > 0 ? 0 : bits[i];
  h.key_bits = uint16_t(key_bits);
  h.num_keys = uint32_t(keys);
  h.num_params = uint32_t(t.params.size());
  return t;
}

// A RotationStore and a VectorStore over `lanes` lanes of each stream.
struct Streams {
  explicit Streams(size_t lanes)
      : floats(23, std::vector<float>(lanes, 0.0f)), ints(4, std::vector<int32_t>(lanes, 0)) {
    size_t next = 0;
    for (float*& p : rotation.a) p = floats[next++].data();
    for (float*& p : rotation.b) p = floats[next++].data();
    for (float*& p : rotation.c) p = floats[next++].data();
    for (float*& p : rotation.d) p = floats[next++].data();
    rotation.rate = floats[next++].data();
    for (float*& p : vector.value) p = floats[next++].data();
    for (float*& p : vector.velocity) p = floats[next++].data();
    rotation.frame0 = ints[0].data();
    rotation.frame1 = ints[1].data();
    vector.frame0 = ints[2].data();
    vector.frame1 = ints[3].data();
  }
  std::vector<std::vector<float>> floats;
  std::vector<std::vector<int32_t>> ints;
  runtime::RotationStore rotation{};
  runtime::VectorStore vector{};
};

RotationSegment scalar_segment(const codec::TrackView& view, uint32_t key) {
  switch (view.codec) {
    case Codec::keyframe:
      return codec::decode_keyframe_key(view, key);
    case Codec::velocity:
      return codec::decode_velocity_key(view, key);
    default:
      return codec::decode_expmap_key_vectors(view, key);
  }
}

// Segments of `tracks` whose lanes differ between the scalar decode + write and the
// batch: rotation tracks of their codec, or (`vector`) translation or scale tracks.
// The tracks' segments are queued in turn (segment k of each track, then k + 1), so
// that a kernel call mixes tracks of different widths when there are several.
size_t mismatches_of(const simd::KernelTable& kernels, const std::vector<const Track*>& tracks, bool vector,
                     const std::string& what) {
  std::vector<codec::TrackView> views;
  std::vector<size_t> first_lane;  // each track's segments' lanes start here
  size_t lanes = 0, longest = 0;
  for (const Track* t : tracks) {
    views.push_back(t->view());
    first_lane.push_back(lanes);
    lanes += t->frames.size() - 1;
    longest = std::max(longest, t->frames.size() - 1);
  }
  Streams want(lanes), got(lanes);
  std::vector<RotationSegment> rotations(lanes);
  std::vector<VectorSegment> vectors(lanes);
  runtime::RotationKeyBatch rotation_batch(lanes);
  runtime::VectorKeyBatch vector_batch(lanes);
  std::vector<uint32_t> prepared;
  for (const codec::TrackView& view : views) {
    EXPECT_TRUE(vector ? runtime::VectorKeyBatch::takes(view) : runtime::RotationKeyBatch::takes(view))
        << what;
    prepared.push_back(vector ? vector_batch.prepare(view) : rotation_batch.prepare(view));
  }
  for (uint32_t k = 0; k < longest; ++k) {
    for (size_t t = 0; t < tracks.size(); ++t) {
      if (k + 1 >= tracks[t]->frames.size()) continue;
      const codec::TrackView& view = views[t];
      const size_t lane = first_lane[t] + k;
      if (vector) {
        runtime::write_vector(want.vector, lane, codec::decode_vector(view, tracks[t]->frames[k], {0, 0, 0}));
        vector_batch.add(prepared[t], k, lane, vectors[lane]);
      } else {
        runtime::write_rotation(want.rotation, tracks[t]->codec, lane, scalar_segment(view, k));
        rotation_batch.add(prepared[t], k, lane, rotations[lane]);
      }
    }
  }
  rotation_batch.flush(kernels, got.rotation);
  vector_batch.flush(kernels, got.vector);
  size_t mismatches = 0;
  for (size_t t = 0; t < tracks.size(); ++t) {
    for (uint32_t k = 0; k + 1 < tracks[t]->frames.size(); ++k) {
      const size_t lane = first_lane[t] + k;
      const uint32_t key = vector ? vectors[lane].key : rotations[lane].key;
      const uint32_t frame0 = vector ? vectors[lane].frame0 : rotations[lane].frame0;
      const uint32_t frame1 = vector ? vectors[lane].frame1 : rotations[lane].frame1;
      bool same = key == k && frame0 == tracks[t]->frames[k] && frame1 == tracks[t]->frames[k + 1];
      for (size_t s = 0; s < want.floats.size(); ++s)
        same = same && std::memcmp(&want.floats[s][lane], &got.floats[s][lane], sizeof(float)) == 0;
      for (size_t s = 0; s < want.ints.size(); ++s) same = same && want.ints[s][lane] == got.ints[s][lane];
      if (!same && mismatches++ < 3) {
        std::string w, g;
        for (size_t s = 0; s < want.floats.size(); ++s)
          w += " " + std::to_string(want.floats[s][lane]), g += " " + std::to_string(got.floats[s][lane]);
        ADD_FAILURE() << what << ", track " << t << " segment " << k << ":\n  scalar" << w << "\n  batch "
                      << g;
      }
    }
  }
  return mismatches;
}

size_t mismatches_of(const simd::KernelTable& kernels, const Track& track, bool vector,
                     const std::string& what) {
  return mismatches_of(kernels, std::vector<const Track*>{&track}, vector, what);
}

std::vector<std::array<uint8_t, 3>> widths_of(Codec codec) {
  std::vector<std::array<uint8_t, 3>> widths;
  for (int w = 0; w <= 24; ++w) {
    const uint8_t b = uint8_t(w);
    if (codec == Codec::keyframe && w >= 2 && w <= 20) widths.push_back({b, 0, 0});
    if (codec == Codec::velocity && w >= 2)  // (axis and angle at most 64 bits together)
      widths.push_back({uint8_t(std::min(w, 20)), uint8_t(std::max(w, 4)), uint8_t(std::min(w, 64 - 2 * w))});
    if (codec == Codec::expmap) widths.push_back({b, uint8_t(24 - w), uint8_t((w * 7) % 25)});
  }
  if (codec == Codec::velocity) {
    widths.push_back({12, 16, 0});  // (no angle bits: angle 0)
    widths.push_back({12, 16, 1});
    widths.push_back({20, 20, 20});  // axis and angle read at once: more than 56 bits,
    widths.push_back({20, 24, 16});  // up to 64
    widths.push_back({12, 20, 24});
  }
  if (codec == Codec::expmap) {  // a key's fields read at once: more than 56 bits, up to 64
    widths.push_back({20, 20, 20});
    widths.push_back({24, 24, 16});
    widths.push_back({24, 9, 24});
  }
  return widths;
}

TEST(KeyLanes, EveryIsaDecodesEveryCodecsKeysAsTheScalarDecoders) {
  int isas = 0;
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    ++isas;
    std::printf("[ isa ] %s\n", isa_name(isa));  // (the FMA quotient runs on avx2 and avx512 only)
    const simd::KernelTable& kernels = simd::kernels_for(isa);
    for (const Codec codec : {Codec::keyframe, Codec::velocity, Codec::expmap}) {
      std::mt19937 rng(31 + uint32_t(codec));
      size_t mismatches = 0, tracks = 0;
      for (const std::array<uint8_t, 3>& w : widths_of(codec)) {
        const uint8_t bits[3] = {w[0], w[1], w[2]};
        const std::string what = std::string(isa_name(isa)) + " " + codec_name(codec) + " bits " +
                                 std::to_string(w[0]) + "/" + std::to_string(w[1]) + "/" +
                                 std::to_string(w[2]);
        mismatches += mismatches_of(kernels, random_track(codec, bits, rng), false, what);
        ++tracks;
        if (codec != Codec::expmap) continue;  // (translations and scales: the same fields)
        for (const Codec vector_codec : {Codec::velocity, Codec::keyframe, Codec::expmap}) {
          Track t = random_track(Codec::expmap, bits, rng);
          t.codec = vector_codec;
          mismatches +=
              mismatches_of(kernels, t, true, what + " as a vector track of " + codec_name(vector_codec));
        }
      }
      EXPECT_EQ(mismatches, 0u) << isa_name(isa) << " " << codec_name(codec) << " (" << tracks << " tracks)";
    }
  }
  EXPECT_GE(isas, 1);
}

// Tracks of different widths in the same kernel calls: each lane takes its codes
// apart by its own widths.
TEST(KeyLanes, TracksOfDifferentWidthsShareKernelCalls) {
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    const simd::KernelTable& kernels = simd::kernels_for(isa);
    for (const Codec codec : {Codec::keyframe, Codec::velocity, Codec::expmap}) {
      std::mt19937 rng(91 + uint32_t(codec));
      std::vector<Track> tracks;
      const std::vector<std::array<uint8_t, 3>> widths = widths_of(codec);
      for (size_t i = 0; i < widths.size(); i += 3) {  // (short tracks: their keys' every code is not needed)
        const uint8_t bits[3] = {widths[i][0], widths[i][1], widths[i][2]};
        Track t = random_track(codec, bits, rng);
        const size_t keys = std::min<size_t>(t.frames.size(), 40);
        t.frames.resize(keys);
        t.header.num_keys = uint32_t(keys);
        tracks.push_back(std::move(t));
      }
      std::vector<const Track*> all;
      for (const Track& t : tracks) all.push_back(&t);
      const std::string what = std::string(isa_name(isa)) + " " + codec_name(codec);
      EXPECT_EQ(mismatches_of(kernels, all, false, what + " rotations"), 0u);
      if (codec == Codec::expmap) {
        EXPECT_EQ(mismatches_of(kernels, all, true, what + " as vector tracks"), 0u);
      }
    }
  }
}

// A track with a field wider than the kernels' tests cover, or narrower than its
// decoder accepts, or keys whose fields take more than 64 bits, or without its
// params, is left to the scalar decoder (which
// reports what it does not accept); so is every velocity_chained or unanimated track.
TEST(KeyLanes, TracksOutsideTheTestedWidthsAreNotBatched) {
  std::mt19937 rng(5);
  const auto taken = [](Track t, auto change) {
    change(t);
    return std::pair{runtime::RotationKeyBatch::takes(t.view()), runtime::VectorKeyBatch::takes(t.view())};
  };
  const auto keep = [](Track&) {};
  const Track velocity = random_track(Codec::velocity, {12, 16, 10}, rng);
  const Track expmap = random_track(Codec::expmap, {8, 8, 8}, rng);
  const Track keyframe = random_track(Codec::keyframe, {20, 0, 0}, rng);
  EXPECT_TRUE(taken(velocity, keep).first);
  EXPECT_TRUE(taken(expmap, keep).first);
  EXPECT_TRUE(taken(expmap, keep).second);  // (as a vector track: the same fields)
  EXPECT_TRUE(taken(keyframe, keep).first);
  EXPECT_FALSE(taken(velocity, [](Track& t) { t.header.bits[1] = 25; }).first);  // axis
  EXPECT_FALSE(taken(velocity, [](Track& t) { t.header.bits[1] = 3; }).first);
  EXPECT_FALSE(taken(velocity, [](Track& t) { t.header.bits[2] = 25; }).first);  // angle
  EXPECT_FALSE(taken(velocity, [](Track& t) { t.header.bits[0] = 1; }).first);   // pose
  EXPECT_FALSE(taken(velocity, [](Track& t) { t.params.clear(); }).first);
  EXPECT_FALSE(taken(keyframe, [](Track& t) { t.header.bits[0] = 21; }).first);
  EXPECT_FALSE(taken(keyframe, [](Track& t) { t.header.kind = TrackKind::constant; }).first);
  EXPECT_TRUE(taken(velocity, [](Track& t) { t.header.bits[1] = 24, t.header.bits[2] = 16; }).first);
  EXPECT_FALSE(taken(velocity, [](Track& t) { t.header.bits[1] = 24, t.header.bits[2] = 17; }).first);
  const std::pair<bool, bool> none{false, false}, both{true, true};
  EXPECT_EQ(taken(expmap, [](Track& t) { t.header.bits[2] = 25; }), none);
  EXPECT_EQ(
      taken(expmap, [](Track& t) { t.header.bits[0] = 24, t.header.bits[1] = 24, t.header.bits[2] = 16; }),
      both);  // 64 bits a key
  EXPECT_EQ(
      taken(expmap, [](Track& t) { t.header.bits[0] = 24, t.header.bits[1] = 24, t.header.bits[2] = 17; }),
      none);
  EXPECT_EQ(taken(expmap, [](Track& t) { t.params.resize(5); }), none);
  EXPECT_EQ(taken(expmap, [](Track& t) { t.codec = Codec::velocity_chained; }), none);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The FMA ISAs divide a field's code by its scale as q = x·inverse corrected by one
// residual step (Markstein): the correctly rounded quotient for every value a field
// of up to 24 bits gives, snorm (x in [-half, half] over the half range) and unorm
// (x in [0, scale] over 2^bits - 1), as the division gives it.
TEST(KeyLanes, TheResidualStepRoundsEveryFieldQuotientAsADivision) {
  size_t mismatches = 0, checked = 0;
  const auto check = [&](double x, double scale, double inverse, int bits) {
    const double q = x * inverse;
    const double corrected = std::fma(std::fma(-q, scale, x), inverse, q);
    ++checked;
    if (!same_bits(corrected, x / scale) && mismatches++ < 3)
      ADD_FAILURE() << bits << " bits, " << x << " / " << scale << ": " << corrected << " vs " << x / scale;
  };
  for (int bits = 1; bits <= 24; ++bits) {
    const double scale = double((uint64_t(1) << bits) - 1), inverse = 1.0 / scale;
    for (double x = 0; x <= scale; x += 1.0) check(x, scale, inverse, bits);
    if (bits < 2) continue;
    const double half = double((uint64_t(1) << (bits - 1)) - 1), inverse_half = 1.0 / half;
    for (double x = -half; x <= half; x += 1.0) check(x, half, inverse_half, bits);
  }
  EXPECT_EQ(mismatches, 0u) << checked << " quotients";
  EXPECT_GT(checked, size_t(1) << 25);
}

}  // namespace
}  // namespace vela
