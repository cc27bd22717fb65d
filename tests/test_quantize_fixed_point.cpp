// Fixed point: round-to-nearest bounds, exact end points, clamping, range reduction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "vela/error.h"
#include "vela/quantize.h"

namespace vq = vela::quant;

namespace {

double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1p-53; }
double steps(int bits) { return double((uint64_t(1) << bits) - 1); }
double snorm_half(int bits) { return double((uint64_t(1) << (bits - 1)) - 1); }

const int kBitCounts[] = {1, 2, 3, 5, 8, 12, 16, 20, 24, 31, 32};

}  // namespace

TEST(FixedPoint, UnormErrorIsAtMostHalfAStep) {
  std::mt19937_64 rng(1);
  for (const int bits : kBitCounts) {
    const double bound = 1.0 / (2.0 * steps(bits));
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      const double x = uniform01(rng);
      worst = std::max(worst, std::fabs(vq::decode_unorm(vq::encode_unorm(x, bits), bits) - x));
    }
    EXPECT_LE(worst, bound * (1 + 1e-12)) << "bits " << bits;
    // The bound is tight: random values come within 1% of it.
    EXPECT_GE(worst, bound * 0.99) << "bits " << bits;
  }
}

TEST(FixedPoint, UnormEndPointsAreExactAndCodesRoundTrip) {
  for (const int bits : kBitCounts) {
    EXPECT_EQ(vq::encode_unorm(0.0, bits), 0u);
    EXPECT_EQ(vq::encode_unorm(1.0, bits), uint32_t(steps(bits)));
    EXPECT_EQ(vq::decode_unorm(0, bits), 0.0);
    EXPECT_EQ(vq::decode_unorm(uint32_t(steps(bits)), bits), 1.0);
  }
  for (int bits = 1; bits <= 12; ++bits)
    for (uint32_t code = 0; code <= uint32_t(steps(bits)); ++code)
      ASSERT_EQ(vq::encode_unorm(vq::decode_unorm(code, bits), bits), code) << "bits " << bits;
}

TEST(FixedPoint, UnormClampsOutOfRange) {
  EXPECT_EQ(vq::encode_unorm(-3.0, 8), 0u);
  EXPECT_EQ(vq::encode_unorm(1.5, 8), 255u);
  EXPECT_EQ(vq::encode_unorm(1e300, 32), 0xffffffffu);
}

TEST(FixedPoint, SnormIsSymmetricWithExactZero) {
  std::mt19937_64 rng(2);
  for (const int bits : kBitCounts) {
    if (bits < 2) continue;
    const double half = snorm_half(bits);
    EXPECT_EQ(vq::decode_snorm(vq::encode_snorm(0.0, bits), bits), 0.0);
    EXPECT_EQ(vq::decode_snorm(vq::encode_snorm(1.0, bits), bits), 1.0);
    EXPECT_EQ(vq::decode_snorm(vq::encode_snorm(-1.0, bits), bits), -1.0);
    EXPECT_EQ(vq::encode_snorm(-1.0, bits), 0u);
    const double bound = 1.0 / (2.0 * half);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      const double x = 2 * uniform01(rng) - 1;
      const double y = vq::decode_snorm(vq::encode_snorm(x, bits), bits);
      worst = std::max(worst, std::fabs(y - x));
      // Symmetric: -x decodes to exactly -y.
      ASSERT_EQ(vq::decode_snorm(vq::encode_snorm(-x, bits), bits), -y);
    }
    EXPECT_LE(worst, bound * (1 + 1e-12)) << "bits " << bits;
  }
  EXPECT_EQ(vq::encode_snorm(5.0, 8), 254u);
  EXPECT_EQ(vq::decode_snorm(255, 8), 1.0);  // the unused top code stays in range
}

TEST(FixedPoint, RangeBoundHolds) {
  std::mt19937_64 rng(3);
  for (const int bits : kBitCounts) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> values(64);
      const double centre = (uniform01(rng) - 0.5) * 2000, spread = uniform01(rng) * 50;
      for (double& v : values) v = centre + (uniform01(rng) - 0.5) * spread;
      const vq::Range range = vq::make_range(values);
      const double bound = range.extent / (2 * steps(bits));
      const double slack = 0x1p-50 * (std::fabs(range.min) + range.extent);
      for (const double v : values) {
        ASSERT_GE(v, range.min);
        ASSERT_LE(v, range.min + range.extent);
        const double back = vq::decode_in_range(vq::encode_in_range(v, range, bits), range, bits);
        ASSERT_LE(std::fabs(back - v), bound + slack) << "bits " << bits << " value " << v;
      }
    }
  }
}

TEST(FixedPoint, RangeOfValues) {
  const std::vector<double> values{3.0, -2.0, 7.5, 0.0};
  const vq::Range range = vq::make_range(values);
  EXPECT_EQ(range.min, -2.0);
  EXPECT_EQ(range.extent, 9.5);
  EXPECT_EQ(vq::decode_in_range(vq::encode_in_range(-2.0, range, 10), range, 10), -2.0);
  EXPECT_EQ(vq::decode_in_range(vq::encode_in_range(7.5, range, 10), range, 10), 7.5);
  // Outside the range: clamped to its ends.
  EXPECT_EQ(vq::decode_in_range(vq::encode_in_range(100.0, range, 10), range, 10), 7.5);
  EXPECT_EQ(vq::decode_in_range(vq::encode_in_range(-100.0, range, 10), range, 10), -2.0);
  const vq::Range empty = vq::make_range({});
  EXPECT_EQ(empty.min, 0.0);
  EXPECT_EQ(empty.extent, 0.0);
}

TEST(FixedPoint, ZeroExtentDecodesToMin) {
  const std::vector<double> values{4.25, 4.25, 4.25};
  const vq::Range range = vq::make_range(values);
  EXPECT_EQ(range.extent, 0.0);
  EXPECT_EQ(vq::encode_in_range(4.25, range, 8), 0u);
  EXPECT_EQ(vq::encode_in_range(99.0, range, 8), 0u);
  for (const uint32_t code : {0u, 17u, 255u}) EXPECT_EQ(vq::decode_in_range(code, range, 8), 4.25);
}

TEST(FixedPoint, RejectsBadBitsAndNonFiniteInput) {
  EXPECT_THROW(vq::encode_unorm(0.5, 0), vela::Error);
  EXPECT_THROW(vq::encode_unorm(0.5, 33), vela::Error);
  EXPECT_THROW(vq::decode_unorm(0, 0), vela::Error);
  EXPECT_THROW(vq::encode_snorm(0.5, 1), vela::Error);
  EXPECT_THROW(vq::decode_snorm(0, 33), vela::Error);
  EXPECT_THROW(vq::encode_unorm(std::nan(""), 8), vela::Error);
  EXPECT_THROW(vq::encode_snorm(INFINITY, 8), vela::Error);
  const std::vector<double> bad{1.0, std::nan("")};
  EXPECT_THROW(vq::make_range(bad), vela::Error);
  const std::vector<double> huge{-1.7e308, 1.7e308};
  EXPECT_THROW(vq::make_range(huge), vela::Error);
  EXPECT_THROW(vq::encode_in_range(0.5, vq::Range{0, 1}, 40), vela::Error);
}
