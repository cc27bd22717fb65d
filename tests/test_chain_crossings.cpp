// The batched velocity_chained key crossings (simd::ChainCrossings) of every
// supported ISA against the scalar decoder, bit for bit: the chain step is the file
// format's arithmetic, and the segment constants must be those a fresh decode writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "codec/chain_cursors.h"
#include "codec/chain_math.h"
#include "runtime/context_state.h"
#include "runtime/segment_fetch.h"
#include "runtime_test_clips.h"
#include "simd/dispatch.h"
#include "simd/kernels.h"
#include "vela/math.h"
#include "vela/runtime.h"

namespace vela {
namespace {

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};
constexpr size_t kLanes = simd::ChainCrossings::kLanes;

// One crossing's inputs, and what the scalar decoder makes of them.
struct Crossing {
  Quatd pose;
  Vec3d left, entered;
  double frames = 1;
};
struct Expected {
  Quatd pose;
  float a[4], b[4], c[3], rate;
};

// The scalar path: chain_step, then the runtime's write of a chained segment
// (velocity_axis_angle, segment_speed, e = q ⊗ (axis, 0), each rounded to float).
Expected scalar_crossing(const Crossing& x) {
  Expected out;
  out.pose = codec::chain_step(x.pose, x.left);
  Vec3d axis;
  double angle = 0;
  codec::velocity_axis_angle(x.entered, axis, angle);
  const double speed = angle / x.frames;  // x.frames as codec::segment_frames gives it
  const Quatd e = out.pose * Quatd(axis.x, axis.y, axis.z, 0.0);
  for (int c = 0; c < 4; ++c) {
    out.a[c] = float(out.pose[c]);
    out.b[c] = float(e[c]);
  }
  for (int c = 0; c < 3; ++c) out.c[c] = float(axis[c]);
  out.rate = float(speed * 0.5);
  return out;
}

Vec3d random_vector(std::mt19937& rng, double largest) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> length(0.0, largest);
  const Vec3d d{g(rng), g(rng), g(rng)};
  const double n = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  const double l = length(rng);
  return {d.x / n * l, d.y / n * l, d.z / n * l};
}

// Random crossings with the cases that take other branches: zero velocities (the
// x axis), tiny and near-half-turn ones, a zero pose (normalize's identity).
Crossing random_crossing(std::mt19937& rng, size_t i) {
  std::normal_distribution<double> g;
  Crossing x;
  x.pose = normalize(Quatd(g(rng), g(rng), g(rng), g(rng)));
  x.left = random_vector(rng, codec::kLargestAngle);
  x.entered = random_vector(rng, 3.15);
  x.frames = double(1 + rng() % 40);
  switch (i % 7) {
    case 1:
      x.entered = Vec3d{0, 0, 0};
      break;
    case 2:
      x.left = Vec3d{0, 0, 0};
      break;
    case 3:
      x.entered = random_vector(rng, 1e-9);
      break;
    case 4:
      x.left = random_vector(rng, 1e-12);
      break;
    case 5:
      if (rng() % 8 == 0) x.pose = Quatd(0, 0, 0, 0);
      break;
    default:
      break;
  }
  return x;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ChainCrossings, EveryIsaStepsBitForBitAsTheScalarDecoder) {
  int isas = 0;
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    ++isas;
    const simd::KernelTable& kernels = simd::kernels_for(isa);
    ASSERT_NE(kernels.cross_chained_keys, nullptr) << isa_name(isa);
    std::mt19937 rng(17);
    auto batch = std::make_unique<simd::ChainCrossings>();
    size_t mismatches = 0;
    for (int round = 0; round < 2000; ++round) {
      const size_t count = 1 + size_t(round) % kLanes;
      Crossing x[kLanes];
      for (size_t l = 0; l < kLanes; ++l) {  // every lane finite, as the kernel requires
        x[l] = random_crossing(rng, size_t(round) * kLanes + l);
        for (int c = 0; c < 4; ++c) batch->pose[c][l] = x[l].pose[c];
        for (int c = 0; c < 3; ++c) {
          batch->left[c][l] = x[l].left[c];
          batch->entered[c][l] = x[l].entered[c];
        }
        batch->frames[l] = x[l].frames;
      }
      batch->count = count;
      // Every other round steps only: the constants must stay as they were.
      batch->constants = round % 2 == 0;
      constexpr float kUntouched = -7.0f;
      for (size_t l = 0; l < kLanes; ++l) {
        for (int c = 0; c < 4; ++c) batch->a[c][l] = batch->b[c][l] = kUntouched;
        for (int c = 0; c < 3; ++c) batch->c[c][l] = kUntouched;
        batch->rate[l] = kUntouched;
      }
      kernels.cross_chained_keys(*batch);
      for (size_t l = 0; l < count; ++l) {
        const Expected want = scalar_crossing(x[l]);
        const auto constant = [&](float got, float wanted) {
          return same_bits(got, batch->constants ? wanted : kUntouched);
        };
        bool same = true;
        for (int c = 0; c < 4; ++c)
          same = same && same_bits(batch->pose[c][l], want.pose[c]) && constant(batch->a[c][l], want.a[c]) &&
                 constant(batch->b[c][l], want.b[c]);
        for (int c = 0; c < 3; ++c)
          same = same && constant(batch->c[c][l], want.c[c]) && same_bits(batch->left[c][l], x[l].entered[c]);
        same = same && constant(batch->rate[l], want.rate);
        if (!same && mismatches++ < 5)
          ADD_FAILURE() << isa_name(isa) << " round " << round << " lane " << l << ": pose "
                        << batch->pose[0][l] << " vs " << want.pose.x << ", e.x " << batch->b[0][l] << " vs "
                        << want.b[0];
      }
    }
    EXPECT_EQ(mismatches, 0u) << isa_name(isa);
  }
  EXPECT_GE(isas, 1);
}

TEST(ChainCrossings, FrameWindowIsTheIntersectionOfEveryLane) {
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    const simd::KernelTable& kernels = simd::kernels_for(isa);
    std::mt19937 rng(5);
    for (const size_t padded : {size_t(16), size_t(48), size_t(1024)}) {
      alignas(64) static int32_t frame0[1024], frame1[1024];
      int32_t from = INT32_MIN, until = INT32_MAX;
      for (size_t l = 0; l < padded; ++l) {
        frame0[l] = int32_t(rng() % 1000) - 10;
        frame1[l] = l % 5 == 0 ? INT32_MAX : frame0[l] + int32_t(rng() % 50);
        from = std::max(from, frame0[l]);
        until = std::min(until, frame1[l]);
      }
      const simd::FrameWindow w = kernels.frame_window(frame0, frame1, padded);
      EXPECT_EQ(w.from, from) << isa_name(isa) << " " << padded;
      EXPECT_EQ(w.until, until) << isa_name(isa) << " " << padded;
    }
  }
}

// End to end: after every sample, each chained rotation lane of a Context holds
// what the scalar codec path decodes for that frame (runtime::fetch_rotation:
// codec::chained_rotation_segment from the anchor), rounded as the runtime's scalar
// write rounds it: the batch's keys, frames and lane results, on every ISA.
TEST(ChainCrossings, ContextStreamsHoldTheScalarDecodersSegments) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity_chained, 70);
  const double d = clip.duration();
  std::vector<double> times;
  for (double t = 0; t < d; t += 0.4 / clip.sample_rate) times.push_back(t);  // one step a crossing
  for (double t = 0; t < d; t += 2.3 / clip.sample_rate) times.push_back(t);  // several
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> any(0.0, d);
  for (int i = 0; i < 40; ++i) times.push_back(any(rng));  // seeks
  size_t lanes_checked = 0;
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    Context context(clip, Variant::slerp180_poly7, isa);
    std::vector<Transformf> pose(clip.num_joints());
    const runtime::RotationStore& r = context.state().rotation;
    for (const double t : times) {
      sample(context, t, pose);
      const uint32_t frame = uint32_t(context.state().args.frame);
      for (uint32_t j = 0; j < clip.num_joints(); ++j) {
        if (clip.rotations[j].kind != TrackKind::animated) continue;
        const RotationSegment seg = runtime::fetch_rotation(clip, j, frame);
        if (seg.frame1 == runtime::kForever) continue;  // (written by the scalar path)
        const Quatd e = seg.q * Quatd(seg.axis.x, seg.axis.y, seg.axis.z, 0.0);
        bool same = r.frame0[j] == int32_t(seg.frame0) && r.frame1[j] == int32_t(seg.frame1) &&
                    same_bits(r.rate[j], float(seg.speed * 0.5));
        for (int c = 0; c < 4; ++c)
          same = same && same_bits(r.a[c][j], float(seg.q[c])) && same_bits(r.b[c][j], float(e[c]));
        for (int c = 0; c < 3; ++c) same = same && same_bits(r.c[c][j], float(seg.axis[c]));
        ASSERT_TRUE(same) << isa_name(isa) << " t=" << t << " joint " << j << " key " << seg.key;
        ++lanes_checked;
      }
    }
  }
  EXPECT_GT(lanes_checked, 1000u);
}

}  // namespace
}  // namespace vela
