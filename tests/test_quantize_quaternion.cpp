// Quaternion schemes: derived bounds on random rotations, exact identity and
// single-axis rotations, q and -q alike, codes that fit their width, bad input.
//
// Bounds on the rotation angle between q and decode(encode(q)), h = 2^(bits-1) - 1
// (docs/quantization.md derives them):
//   fixed4:         2·asin(1/h)       (4D error ≤ 2·1/(2h), renormalization)
//   smallest three: √6/h              (3D error ≤ √3/(2√2·h), stretched ≤ 2 by the
//                                      dropped component ≥ 1/2; first order)
//   smallest three precise: 1.45/h    (empirical: 1,000,000 rotations measured
//                                      1.33-1.37/h for bits 4..20; no derivation)
//   expmap3:        √3·π/(2h)         (exp is 1-Lipschitz into rotation angle)
//   axis-angle:     π/(2·(2^angle_bits - 1)) + 2·√2/h_axis  (angle + twice the
//                                      precise octahedral bound; first order)
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <string>

#include "vela/error.h"
#include "vela/quantize.h"

namespace vq = vela::quant;
using vela::Quatd;
using vela::Vec3d;

namespace {

double half_range(int bits) { return double((uint64_t(1) << (bits - 1)) - 1); }

// Uniform random rotation (Shoemake 1992).
Quatd random_rotation(std::mt19937_64& rng) {
  const auto uniform = [&rng] { return double(rng() >> 11) * 0x1p-53; };
  const double u1 = uniform(), u2 = 2 * std::numbers::pi * uniform(), u3 = 2 * std::numbers::pi * uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return {a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)};
}

struct Scheme {
  std::string name;
  std::function<uint64_t(Quatd)> encode;
  std::function<Quatd(uint64_t)> decode;
  int code_bits;
  double bound;
};

std::vector<Scheme> schemes() {
  std::vector<Scheme> all;
  for (const int bits : {4, 8, 12, 16}) {
    const double h = half_range(bits);
    all.push_back({"fixed4/" + std::to_string(bits), [=](Quatd q) { return vq::encode_quat_fixed4(q, bits); },
                   [=](uint64_t c) { return vq::decode_quat_fixed4(c, bits); }, 4 * bits,
                   2 * std::asin(1 / h)});
  }
  for (const int bits : {4, 8, 14, 20}) {
    const double h = half_range(bits);
    all.push_back({"smallest_three/" + std::to_string(bits),
                   [=](Quatd q) { return vq::encode_smallest_three(q, bits); },
                   [=](uint64_t c) { return vq::decode_smallest_three(c, bits); }, 2 + 3 * bits,
                   std::sqrt(6.0) / h * 1.01});
  }
  for (const int bits : {4, 8, 14, 20}) {
    const double h = half_range(bits);
    all.push_back({"smallest_three_precise/" + std::to_string(bits),
                   [=](Quatd q) { return vq::encode_smallest_three_precise(q, bits); },
                   [=](uint64_t c) { return vq::decode_smallest_three(c, bits); }, 2 + 3 * bits, 1.45 / h});
  }
  for (const int bits : {4, 8, 14, 21}) {
    const double h = half_range(bits);
    all.push_back({"expmap3/" + std::to_string(bits), [=](Quatd q) { return vq::encode_expmap3(q, bits); },
                   [=](uint64_t c) { return vq::decode_expmap3(c, bits); }, 3 * bits,
                   std::sqrt(3.0) * std::numbers::pi / (2 * h) * (1 + 1e-9)});
  }
  for (const auto& [axis_bits, angle_bits] : {std::pair{6, 6}, {10, 10}, {12, 8}, {16, 16}, {24, 16}}) {
    const double bound = std::numbers::pi / (2 * double((uint64_t(1) << angle_bits) - 1)) +
                         2 * std::sqrt(2.0) / half_range(axis_bits) * 1.01;
    all.push_back({"axis_angle/" + std::to_string(axis_bits) + "+" + std::to_string(angle_bits),
                   [=](Quatd q) { return vq::encode_axis_angle(q, axis_bits, angle_bits); },
                   [=](uint64_t c) { return vq::decode_axis_angle(c, axis_bits, angle_bits); },
                   2 * axis_bits + angle_bits, bound});
  }
  return all;
}

}  // namespace

TEST(QuaternionQuantization, RandomRotationsStayWithinTheBounds) {
  for (const Scheme& s : schemes()) {
    std::mt19937_64 rng(17);
    double worst = 0;
    for (int i = 0; i < 50000; ++i) {
      const Quatd q = random_rotation(rng);
      const uint64_t code = s.encode(q);
      if (s.code_bits < 64) {
        ASSERT_EQ(code >> s.code_bits, 0u) << s.name << ": code wider than its bits";
      }
      const Quatd back = s.decode(code);
      ASSERT_NEAR(vela::length(back), 1.0, 1e-12) << s.name;
      worst = std::max(worst, vela::angle_between(q, back));
    }
    std::printf("%-22s max %.4g rad, bound %.4g (%.0f%%)\n", s.name.c_str(), worst, s.bound,
                100 * worst / s.bound);
    EXPECT_LE(worst, s.bound) << s.name;
    // The bounds are not loose: random rotations reach at least half of them.
    EXPECT_GE(worst, 0.5 * s.bound) << s.name;
  }
}

TEST(QuaternionQuantization, IdentityAndSingleAxisRotationsAreExactWhereTheyShouldBe) {
  const Quatd identity = Quatd::identity();
  for (const Scheme& s : schemes())
    EXPECT_LT(vela::angle_between(identity, s.decode(s.encode(identity))), 1e-15) << s.name;
  // Half-turns about the axes: every scheme stores them on codes.
  const Quatd half_turns[] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  for (const Scheme& s : schemes())
    for (const Quatd& q : half_turns)
      EXPECT_LT(vela::angle_between(q, s.decode(s.encode(q))), 1e-7) << s.name;
}

TEST(QuaternionQuantization, NegatedQuaternionDecodesToTheSameRotation) {
  std::mt19937_64 rng(23);
  for (const Scheme& s : schemes()) {
    for (int i = 0; i < 200; ++i) {
      const Quatd q = random_rotation(rng);
      EXPECT_LT(vela::angle_between(s.decode(s.encode(q)), s.decode(s.encode(-q))), 1e-12) << s.name;
    }
  }
}

TEST(QuaternionQuantization, PreciseSmallestThreeIsNeverWorseAndMuchBetterAtWorst) {
  for (const int bits : {5, 10, 15}) {
    std::mt19937_64 rng(31);
    double plain_max = 0, precise_max = 0;
    for (int i = 0; i < 50000; ++i) {
      const Quatd q = random_rotation(rng);
      const uint64_t code = vq::encode_smallest_three_precise(q, bits);
      ASSERT_EQ(code & 3, vq::encode_smallest_three(q, bits) & 3) << "same dropped component";
      const double plain =
          vela::angle_between(q, vq::decode_smallest_three(vq::encode_smallest_three(q, bits), bits));
      const double precise = vela::angle_between(q, vq::decode_smallest_three(code, bits));
      ASSERT_LE(precise, plain + 1e-12) << "bits " << bits;
      plain_max = std::max(plain_max, plain);
      precise_max = std::max(precise_max, precise);
    }
    EXPECT_LT(precise_max, 0.75 * plain_max) << "bits " << bits;
  }
}

TEST(QuaternionQuantization, SmallestThreeDropsTheLargestComponent) {
  const Quatd q = vela::normalize(Quatd{0.1, -0.9, 0.3, 0.2});
  const uint64_t code = vq::encode_smallest_three(q, 12);
  EXPECT_EQ(code & 3, 1u);
  // The dropped component was negative: the decoded quaternion is -q (same rotation).
  const Quatd back = vq::decode_smallest_three(code, 12);
  EXPECT_GT(back.y, 0.0);
  EXPECT_LT(vela::angle_between(q, back), 1e-3);
}

// The decoder is the file format's arithmetic: it must give, bit for bit, what the
// layout's definition gives (a 2-bit index, then the kept components in index order,
// each decode_snorm · 1/√2; the dropped one √max(0, 1 − Σ kept²), summed in index
// order; normalized only if Σ kept² > 1), for every width and any code, malformed
// ones (Σ kept² > 1) included.
TEST(QuaternionQuantization, SmallestThreeDecodesAsTheLayoutDefines) {
  std::mt19937_64 rng(43);
  size_t normalized = 0;
  for (int bits = 2; bits <= 20; ++bits) {
    const uint64_t mask = (uint64_t(1) << bits) - 1;
    for (int i = 0; i < 4000; ++i) {
      const uint64_t code = rng() & ((uint64_t(1) << (2 + 3 * bits)) - 1);
      Quatd expected;
      double sum_squares = 0;
      for (int c = 0, k = 0; c < 4; ++c) {
        if (c == int(code & 3)) continue;
        expected[c] =
            vq::decode_snorm(uint32_t((code >> (2 + bits * k++)) & mask), bits) * 0.70710678118654752440;
        sum_squares += expected[c] * expected[c];
      }
      expected[int(code & 3)] = std::sqrt(std::max(0.0, 1.0 - sum_squares));
      if (sum_squares > 1.0) expected = vela::normalize(expected), ++normalized;
      const Quatd decoded = vq::decode_smallest_three(code, bits);
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(std::bit_cast<uint64_t>(decoded[c]), std::bit_cast<uint64_t>(expected[c]))
            << "bits " << bits << ", code " << code << ", component " << c;
    }
  }
  EXPECT_GT(normalized, 1000u);  // (both cases checked)
}

// What the decoder leaves unnormalized is unit to rounding: every code the encoders
// write (plain and precise, every width) decodes to |q| within 4e-16 of 1, and from 3
// bits up its dropped component is never clamped to 0 (at least √(1/18) ≈ 0.236 at 3
// bits, where the kept squares sum to 17/18 at most, and ~0.42 from 4 bits up).
TEST(QuaternionQuantization, SmallestThreeCodesOfRotationsDecodeToUnitQuaternions) {
  std::mt19937_64 rng(47);
  for (int bits = 2; bits <= 20; ++bits) {
    for (int i = 0; i < 2000; ++i) {
      const Quatd q = random_rotation(rng);
      for (const uint64_t code :
           {vq::encode_smallest_three(q, bits), vq::encode_smallest_three_precise(q, bits)}) {
        const Quatd d = vq::decode_smallest_three(code, bits);
        const double norm = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z + d.w * d.w);
        ASSERT_NEAR(norm, 1.0, 4e-16) << "bits " << bits << ", code " << code;
        if (bits >= 3) {
          ASSERT_GE(d[int(code & 3)], bits == 3 ? 0.235 : 0.4) << "bits " << bits << ", code " << code;
        }
      }
    }
  }
}

TEST(QuaternionQuantization, AxisAngleSmallRotationsAreNearlyExact) {
  // Near the identity the axis barely matters: the error is the angle's.
  std::mt19937_64 rng(29);
  for (int i = 0; i < 1000; ++i) {
    const Quatd r = random_rotation(rng);
    Vec3d axis;
    double angle;
    vela::to_axis_angle(r, axis, angle);
    const Quatd q = vela::from_axis_angle(axis, 1e-4);
    const double error =
        vela::angle_between(q, vq::decode_axis_angle(vq::encode_axis_angle(q, 8, 16), 8, 16));
    ASSERT_LE(error, std::numbers::pi / (2 * 65535.0) + 1e-4 * 2 * std::sqrt(2.0) / 127 + 1e-15);
  }
}

TEST(QuaternionQuantization, BadInputThrows) {
  const Quatd q = Quatd::identity();
  EXPECT_THROW(vq::encode_smallest_three(q, 21), vela::Error);
  EXPECT_THROW(vq::decode_smallest_three(0, 1), vela::Error);
  EXPECT_THROW(vq::encode_smallest_three_precise(q, 21), vela::Error);
  EXPECT_THROW(vq::encode_quat_fixed4(q, 17), vela::Error);
  EXPECT_THROW(vq::decode_quat_fixed4(0, 1), vela::Error);
  EXPECT_THROW(vq::encode_expmap3(q, 22), vela::Error);
  EXPECT_THROW(vq::decode_expmap3(0, 0), vela::Error);
  EXPECT_THROW(vq::encode_axis_angle(q, 24, 17), vela::Error);  // 65 bits
  EXPECT_THROW(vq::encode_axis_angle(q, 3, 8), vela::Error);
  EXPECT_THROW(vq::decode_axis_angle(0, 8, 0), vela::Error);
  EXPECT_THROW(vq::encode_quat_fixed4(Quatd{0, 0, 0, 0}, 8), vela::Error);
  EXPECT_THROW(vq::encode_smallest_three(Quatd{NAN, 0, 0, 1}, 8), vela::Error);
  EXPECT_THROW(vq::encode_expmap3(Quatd{INFINITY, 0, 0, 1}, 8), vela::Error);
}
