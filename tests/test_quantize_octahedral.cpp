// Octahedral unit vectors: measured and derived bounds on a million random
// directions, precise never worse than plain, exact poles, axes and fold edges.
//
// Bounds, with h = 2^(bits-1) - 1 (docs/quantization.md derives them):
//   plain:   3/(√2·h) — the decode map stretches square distance by at most 3,
//            rounding moves by at most half a cell diagonal √2/(2h). Rigorous.
//   precise: √2/h — where the stretch is worst (face centres) the codes form a
//            triangular lattice of side √6/h on the sphere, whose covering radius is
//            √2/h; the 3x3 search finds the nearest lattice point. Derived to first
//            order, so it is asserted with 1% slack.
// Measured on 1,000,000 directions (max·h): plain 2.09-2.11, precise 1.39-1.41
// (bits 4..24; docs/quantization.md has the table).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "vela/error.h"
#include "vela/quantize.h"

namespace vq = vela::quant;
using vela::Vec3d;

namespace {

double half_range(int bits) { return double((uint32_t(1) << (bits - 1)) - 1); }
double plain_bound(int bits) { return 3.0 / (std::sqrt(2.0) * half_range(bits)); }
double precise_bound(int bits) { return std::sqrt(2.0) / half_range(bits) * 1.01; }

double angle(Vec3d a, Vec3d b) { return std::atan2(vela::length(vela::cross(a, b)), vela::dot(a, b)); }

Vec3d random_direction(std::mt19937_64& rng) {
  const auto uniform = [&rng] { return double(rng() >> 11) * 0x1p-53; };
  const double z = 2 * uniform() - 1, phi = 2 * std::numbers::pi * uniform();
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

double plain_error(Vec3d d, int bits) {
  return angle(vq::decode_octahedral(vq::encode_octahedral(d, bits), bits), d);
}
double precise_error(Vec3d d, int bits) {
  return angle(vq::decode_octahedral(vq::encode_octahedral_precise(d, bits), bits), d);
}

}  // namespace

// One test per bit count, so that ctest can run them side by side.
class OctahedralMillion : public ::testing::TestWithParam<int> {};

TEST_P(OctahedralMillion, RandomDirectionsStayWithinTheBounds) {
  {
    const int bits = GetParam();
    std::mt19937_64 rng{uint64_t(bits)};
    double plain_max = 0, precise_max = 0, plain_sum = 0, precise_sum = 0;
    const int count = 1000000;
    for (int i = 0; i < count; ++i) {
      const Vec3d d = random_direction(rng);
      const double plain = plain_error(d, bits), precise = precise_error(d, bits);
      ASSERT_LE(precise, plain + 1e-15) << "bits " << bits << ": precise is worse than plain";
      plain_max = std::max(plain_max, plain);
      precise_max = std::max(precise_max, precise);
      plain_sum += plain;
      precise_sum += precise;
    }
    const double h = half_range(bits);
    std::printf("bits %2d: plain max %.4g (%.4f/h) mean %.4g; precise max %.4g (%.4f/h) mean %.4g\n", bits,
                plain_max, plain_max * h, plain_sum / count, precise_max, precise_max * h,
                precise_sum / count);
    EXPECT_LE(plain_max, plain_bound(bits)) << "bits " << bits;
    EXPECT_LE(precise_max, precise_bound(bits)) << "bits " << bits;
    // The plain bound is nearly reached, and the search buys about a third of it.
    EXPECT_GE(plain_max, 0.95 * plain_bound(bits)) << "bits " << bits;
    EXPECT_LE(precise_max, 0.7 * plain_max) << "bits " << bits;
    EXPECT_LT(precise_sum, plain_sum) << "bits " << bits;
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, OctahedralMillion, ::testing::Values(6, 12, 24));

TEST(Octahedral, EveryBitCountStaysWithinTheBounds) {
  std::mt19937_64 rng(99);
  for (int bits = 4; bits <= 24; ++bits) {
    for (int i = 0; i < 20000; ++i) {
      const Vec3d d = random_direction(rng);
      ASSERT_LE(plain_error(d, bits), plain_bound(bits)) << "bits " << bits;
      ASSERT_LE(precise_error(d, bits), precise_bound(bits)) << "bits " << bits;
    }
  }
}

TEST(Octahedral, PolesAndAxesAreExact) {
  const Vec3d axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int bits = 4; bits <= 24; ++bits) {
    for (const Vec3d& a : axes) {
      const Vec3d plain = vq::decode_octahedral(vq::encode_octahedral(a, bits), bits);
      const Vec3d precise = vq::decode_octahedral(vq::encode_octahedral_precise(a, bits), bits);
      EXPECT_EQ(plain.x, a.x) << "bits " << bits;
      EXPECT_EQ(plain.y, a.y) << "bits " << bits;
      EXPECT_EQ(plain.z, a.z) << "bits " << bits;
      EXPECT_LT(vela::distance(precise, a), 1e-15) << "bits " << bits;
    }
  }
}

TEST(Octahedral, FoldEdgesAndEquatorStayWithinTheBound) {
  // The creases of the lower-hemisphere fold (x = 0 or y = 0 with z < 0), the
  // equator (the diamond edge) and the square's corners (-z) seen from all sides.
  for (const int bits : {4, 8, 16, 24}) {
    for (int i = 0; i <= 720; ++i) {
      const double a = std::numbers::pi * i / 360.0;
      const Vec3d samples[] = {{std::cos(a), std::sin(a), 0},
                               {std::cos(a), 0, -std::fabs(std::sin(a))},
                               {0, std::cos(a), -std::fabs(std::sin(a))},
                               vela::normalize(Vec3d{1e-9 * std::cos(a), 1e-9 * std::sin(a), -1})};
      for (const Vec3d& d : samples) {
        ASSERT_LE(plain_error(d, bits), plain_bound(bits)) << "bits " << bits << " angle " << a;
        ASSERT_LE(precise_error(d, bits), precise_bound(bits)) << "bits " << bits << " angle " << a;
      }
    }
  }
}

TEST(Octahedral, SquareEdgeCodesAreMirrored) {
  // The square's outer edge folds onto itself: (top, v) and (top, top - v) are one vector.
  const int bits = 8;
  const uint32_t top = uint32_t(2 * half_range(bits));
  for (uint32_t v = 0; v <= top; ++v) {
    EXPECT_LT(
        vela::distance(vq::decode_octahedral({top, v}, bits), vq::decode_octahedral({top, top - v}, bits)),
        1e-15);
    EXPECT_LT(vela::distance(vq::decode_octahedral({v, 0}, bits), vq::decode_octahedral({top - v, 0}, bits)),
              1e-15);
  }
}

TEST(Octahedral, DecodeIsUnitLengthForEveryCode) {
  const int bits = 7;
  for (uint32_t u = 0; u < 128; ++u)
    for (uint32_t v = 0; v < 128; ++v)
      ASSERT_NEAR(vela::length(vq::decode_octahedral({u, v}, bits)), 1.0, 1e-15);
}

TEST(Octahedral, NonUnitInputIsNormalizedAndBadInputThrows) {
  const Vec3d d = vela::normalize(Vec3d{0.3, -0.5, 0.8});
  EXPECT_EQ(vq::encode_octahedral(d * 7.0, 12).u, vq::encode_octahedral(d, 12).u);
  EXPECT_EQ(vq::encode_octahedral_precise(d * 7.0, 12).v, vq::encode_octahedral_precise(d, 12).v);
  EXPECT_THROW(vq::encode_octahedral(d, 3), vela::Error);
  EXPECT_THROW(vq::encode_octahedral_precise(d, 25), vela::Error);
  EXPECT_THROW(vq::decode_octahedral({0, 0}, 25), vela::Error);
  EXPECT_THROW(vq::encode_octahedral(Vec3d{0, 0, 0}, 12), vela::Error);
  EXPECT_THROW(vq::encode_octahedral(Vec3d{NAN, 0, 1}, 12), vela::Error);
}
