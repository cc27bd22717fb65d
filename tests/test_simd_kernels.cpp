// The kernels of every supported ISA, on synthetic segment streams, against the
// exact motion models of vela/segment.h in double precision.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "simd/dispatch.h"
#include "simd/kernels.h"
#include "vela/math.h"
#include "vela/runtime.h"
#include "vela/segment.h"

namespace vela {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Every partial block of every width (1…33 joints: each remainder of 16, twice), the
// shared clips' 44 joints, and more than two blocks of any width.
constexpr auto kCounts = [] {
  std::array<size_t, 36> counts{};
  for (size_t i = 0; i < 33; ++i) counts[i] = i + 1;
  counts[33] = 44, counts[34] = 63, counts[35] = 257;
  return counts;
}();
constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};
constexpr int32_t kFrame = 1000;
constexpr float kCanary = -12345.5f;

// A 64-byte aligned float/int stream of `n` elements.
template <class T>
struct Stream {
  explicit Stream(size_t n) : data(static_cast<T*>(std::aligned_alloc(64, (n * sizeof(T) + 63) / 64 * 64))) {
    std::memset(data, 0, n * sizeof(T));
  }
  ~Stream() { std::free(data); }
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;
  T* data;
};

Quatd random_quat(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return normalize(Quatd(g(rng), g(rng), g(rng), g(rng)));
}
Vec3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return normalize(Vec3d(g(rng), g(rng), g(rng)));
}

enum class Family { velocity, expmap, keyframe };
Family family(Variant v) {
  if (v == Variant::expmap_poly || v == Variant::expmap_sincos) return Family::expmap;
  if (v == Variant::nlerp) return Family::keyframe;
  return Family::velocity;
}

double bound(Variant v) {
  if (v == Variant::slerp180_poly5) return 3e-4;
  if (v == Variant::onlerp) return 1e-3;
  return 2e-6;
}

// Random segments for `count` lanes, their streams, and the exact answers.
struct Fixture {
  Fixture(Variant variant, size_t count, uint32_t seed) : n((count + 15) / 16 * 16), count(count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const float frac = float(unit(rng));
    args.frame = kFrame;
    args.frac = frac;
    args.count = count;
    for (int c = 0; c < 4; ++c) args.rotation.a[c] = a[c].data, args.rotation.b[c] = b[c].data;
    for (int c = 0; c < 3; ++c) {
      args.rotation.c[c] = c3[c].data, args.rotation.d[c] = d3[c].data;
      args.translation.value[c] = tv[c].data, args.translation.velocity[c] = tl[c].data;
      args.scale.value[c] = sv[c].data, args.scale.velocity[c] = sl[c].data;
    }
    args.rotation.rate = rate.data;
    args.rotation.frame0 = rf0.data;
    args.translation.frame0 = tf0.data;
    args.scale.frame0 = sf0.data;
    for (size_t i = 0; i < n; ++i) a[3].data[i] = 1.0f;
    for (size_t i = 0; i < count; ++i) {
      const uint32_t len = 1 + uint32_t(unit(rng) * 40);
      // Every fourth lane sits at the end of its segment: the largest angle.
      const uint32_t offset = i % 4 == 3 ? len - 1 : uint32_t(unit(rng) * len);
      const double u = double(offset) + double(frac);
      RotationSegment s;
      s.frame0 = uint32_t(kFrame) - offset;
      s.frame1 = s.frame0 + len;
      rf0.data[i] = int32_t(s.frame0);
      switch (family(variant)) {
        case Family::velocity: {
          s.q = random_quat(rng);
          s.axis = random_unit(rng);
          s.speed = (i % 4 == 3 ? 1.0 : unit(rng)) * kPi / len;
          const Quatd e = s.q * Quatd(s.axis.x, s.axis.y, s.axis.z, 0.0);
          for (int c = 0; c < 4; ++c) a[c].data[i] = float(s.q[c]), b[c].data[i] = float(e[c]);
          for (int c = 0; c < 3; ++c) c3[c].data[i] = float(s.axis[c]);
          rate.data[i] = float(s.speed / 2);
          expected.push_back(evaluate_velocity(s, u));
          break;
        }
        case Family::expmap: {
          // |v| ≤ 2π all along the segment; some lanes start at or near zero.
          const double r0 = i % 5 == 0 ? 0.0 : (i % 5 == 1 ? 1e-6 : 2 * kPi * unit(rng));
          const double r1 = i % 4 == 3 ? 2 * kPi : 2 * kPi * unit(rng);
          s.v0 = random_unit(rng) * r0;
          const Vec3d v1 = random_unit(rng) * r1;
          s.delta = (v1 - s.v0) * (1.0 / len);
          for (int c = 0; c < 3; ++c) c3[c].data[i] = float(s.v0[c]), d3[c].data[i] = float(s.delta[c]);
          expected.push_back(evaluate_expmap(s, u));
          break;
        }
        case Family::keyframe: {
          s.q = random_quat(rng);
          s.q1 = align_to(random_quat(rng), s.q);
          for (int c = 0; c < 4; ++c) a[c].data[i] = float(s.q[c]), b[c].data[i] = float(s.q1[c]);
          rate.data[i] = float(1.0 / len);
          expected.push_back(evaluate_keyframe(s, u));
          break;
        }
      }
      for (int k = 0; k < 2; ++k) {
        VectorSegment v;
        v.frame0 = s.frame0;
        v.value = Vec3d(200 * unit(rng) - 100, 200 * unit(rng) - 100, 200 * unit(rng) - 100);
        v.velocity = Vec3d(4 * unit(rng) - 2, 4 * unit(rng) - 2, 4 * unit(rng) - 2);
        Stream<float>* value = k == 0 ? tv : sv;
        Stream<float>* velocity = k == 0 ? tl : sl;
        for (int c = 0; c < 3; ++c)
          value[c].data[i] = float(v.value[c]), velocity[c].data[i] = float(v.velocity[c]);
        (k == 0 ? tf0 : sf0).data[i] = int32_t(v.frame0);
        (k == 0 ? expected_t : expected_s).push_back(evaluate_vector(v, u));
      }
    }
  }

  size_t n, count;
  simd::SampleArgs args;
  Stream<float> a[4]{Stream<float>(n), Stream<float>(n), Stream<float>(n), Stream<float>(n)};
  Stream<float> b[4]{Stream<float>(n), Stream<float>(n), Stream<float>(n), Stream<float>(n)};
  Stream<float> c3[3]{Stream<float>(n), Stream<float>(n), Stream<float>(n)};
  Stream<float> d3[3]{Stream<float>(n), Stream<float>(n), Stream<float>(n)};
  Stream<float> tv[3]{Stream<float>(n), Stream<float>(n), Stream<float>(n)};
  Stream<float> tl[3]{Stream<float>(n), Stream<float>(n), Stream<float>(n)};
  Stream<float> sv[3]{Stream<float>(n), Stream<float>(n), Stream<float>(n)};
  Stream<float> sl[3]{Stream<float>(n), Stream<float>(n), Stream<float>(n)};
  Stream<float> rate{n};
  Stream<int32_t> rf0{n}, tf0{n}, sf0{n};
  std::vector<Quatd> expected;
  std::vector<Vec3d> expected_t, expected_s;
};

double relative_error(Vec3d got, Vec3d want) {
  const Vec3d d = got - want;
  return std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)}) /
         std::max({1.0, std::fabs(want.x), std::fabs(want.y), std::fabs(want.z)});
}

struct Worst {
  double angle = 0, vector = 0, length = 0;  // length: max | |q| − 1 |
};

// Checks one output pose against the fixture; returns the worst errors.
Worst check(const Fixture& f, const std::vector<Transformf>& pose) {
  Worst w;
  for (size_t i = 0; i < f.count; ++i) {
    const Quatd q(pose[i].rotation);
    w.angle = std::max(w.angle, angle_between(normalize(q), f.expected[i]));
    w.length = std::max(w.length, std::fabs(length(q) - 1.0));
    w.vector = std::max({w.vector, relative_error(Vec3d(pose[i].translation), f.expected_t[i]),
                         relative_error(Vec3d(pose[i].scale), f.expected_s[i])});
  }
  return w;
}

class KernelTest : public ::testing::TestWithParam<Isa> {};

TEST_P(KernelTest, EveryVariantMatchesTheExactModelWithinItsBound) {
  const Isa isa = GetParam();
  if (!isa_supported(isa)) GTEST_SKIP() << isa_name(isa) << " is not supported on this machine";
  const simd::KernelTable& table = simd::kernels_for(isa);
  EXPECT_EQ(table.width, isa_width(isa));
  for (size_t v = 0; v < simd::kNumVariants; ++v) {
    const Variant variant = Variant(v);
    Worst worst;
    for (const size_t count : kCounts) {
      Fixture f(variant, count, uint32_t(count * 31 + v));
      // AoS, with canaries after the last joint: every float of as many joints as a
      // partial block of the widest ISA could reach past it.
      constexpr size_t kPast = 15;
      std::vector<Transformf> aos(count + kPast);
      for (Transformf& t : aos)
        t = Transformf({kCanary, kCanary, kCanary, kCanary}, {kCanary, kCanary, kCanary},
                       {kCanary, kCanary, kCanary});
      f.args.aos = reinterpret_cast<float*>(aos.data());
      table.aos[v](f.args);
      for (size_t i = count; i < aos.size(); ++i)
        for (int k = 0; k < 10; ++k)
          ASSERT_EQ(reinterpret_cast<const float*>(&aos[i])[k], kCanary) << "write past the end, float " << k;
      const Worst w = check(f, aos);
      worst.angle = std::max(worst.angle, w.angle);
      worst.vector = std::max(worst.vector, w.vector);
      worst.length = std::max(worst.length, w.length);
      // SoA into streams of exactly `count` floats (+ canaries): same values, bit for bit.
      std::vector<std::vector<float>> soa(10, std::vector<float>(count + kPast, kCanary));
      f.args.aos = nullptr;
      for (int k = 0; k < 10; ++k) f.args.soa[k] = soa[k].data();
      table.soa[v](f.args);
      for (int k = 0; k < 10; ++k) {
        for (size_t i = count; i < count + kPast; ++i) ASSERT_EQ(soa[k][i], kCanary) << "write past the end";
        for (size_t i = 0; i < count; ++i) {
          const float* t = reinterpret_cast<const float*>(&aos[i]);
          ASSERT_EQ(std::memcmp(&soa[k][i], &t[k], sizeof(float)), 0) << "SoA and AoS differ, joint " << i;
        }
      }
    }
    std::printf("[ bounds ] %-7s %-16s max_angle %.3g rad, max_vector_relative %.3g, max_length_error %.3g\n",
                isa_name(isa), variant_name(variant), worst.angle, worst.vector, worst.length);
    EXPECT_LE(worst.angle, bound(variant)) << variant_name(variant);
    EXPECT_LE(worst.vector, 1e-5) << variant_name(variant);
    // Unit quaternions: a longer one would scale what it rotates by |q|².
    EXPECT_LE(worst.length, 1e-6) << variant_name(variant);
  }
}

TEST_P(KernelTest, FindStaleReportsExactlyTheStaleLanes) {
  const Isa isa = GetParam();
  if (!isa_supported(isa)) GTEST_SKIP() << isa_name(isa) << " is not supported on this machine";
  const size_t n = 64;
  Stream<int32_t> f0(n), f1(n);
  for (size_t i = 0; i < n; ++i) f0.data[i] = 10, f1.data[i] = 20;
  f0.data[17] = 16;  // frame 15 < frame0
  f0.data[18] = 15;  // frame 15 == frame0: fresh
  f1.data[31] = 16;  // frame 15 < frame1: fresh
  f1.data[32] = 15;  // frame 15 >= frame1
  f1.data[63] = 15;
  std::vector<uint32_t> lanes(n, 99);
  const size_t found = simd::kernels_for(isa).find_stale(f0.data, f1.data, n, 15, lanes.data());
  ASSERT_EQ(found, 3u);
  EXPECT_EQ(lanes[0], 17u);
  EXPECT_EQ(lanes[1], 32u);
  EXPECT_EQ(lanes[2], 63u);
  EXPECT_EQ(lanes[3], 99u);
  ASSERT_EQ(simd::kernels_for(isa).find_stale(f0.data, f1.data, n, 20, lanes.data()), n);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(lanes[i], i);
  ASSERT_EQ(simd::kernels_for(isa).find_stale(f0.data, f1.data, n, 12, lanes.data()), 2u);
  EXPECT_EQ(lanes[0], 17u);
  EXPECT_EQ(lanes[1], 18u);
}

TEST_P(KernelTest, ConstantChannelsAreCopied) {
  const Isa isa = GetParam();
  if (!isa_supported(isa)) GTEST_SKIP() << isa_name(isa) << " is not supported on this machine";
  Fixture f(Variant::slerp180_poly7, 17, 5);
  f.args.translation.animated = false;
  std::vector<Transformf> out(17);
  f.args.aos = reinterpret_cast<float*>(out.data());
  simd::kernels_for(isa).aos[size_t(Variant::slerp180_poly7)](f.args);
  for (size_t i = 0; i < 17; ++i) EXPECT_EQ(out[i].translation.x, f.tv[0].data[i]);
}

INSTANTIATE_TEST_SUITE_P(AllIsas, KernelTest, ::testing::ValuesIn(kIsas),
                         [](const auto& info) { return std::string(isa_name(info.param)); });

}  // namespace
}  // namespace vela
