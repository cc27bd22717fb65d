// Property tests of vela/math.h on random inputs (fixed seeds).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "vela/math.h"

namespace vela {
namespace {

constexpr double kPi = std::numbers::pi;

struct Random {
  std::mt19937_64 engine;
  explicit Random(uint64_t seed) : engine(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine); }
  Vec3d unit_vector() {
    std::normal_distribution<double> n;
    return normalize(Vec3d{n(engine), n(engine), n(engine)});
  }
  Quatd rotation() {
    std::normal_distribution<double> n;
    return normalize(Quatd{n(engine), n(engine), n(engine), n(engine)});
  }
  Vec3d vector(double extent) {
    return {uniform(-extent, extent), uniform(-extent, extent), uniform(-extent, extent)};
  }
};

// Same rotation, whichever sign of the double cover.
double rotation_distance(Quatd a, Quatd b) { return std::min(length(a - b), length(a + b)); }

// Row-major 3x3 rotation matrix of a unit quaternion (textbook formula).
void to_matrix(Quatd q, double m[3][3]) {
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  m[0][0] = 1 - 2 * (y * y + z * z), m[0][1] = 2 * (x * y - z * w), m[0][2] = 2 * (x * z + y * w);
  m[1][0] = 2 * (x * y + z * w), m[1][1] = 1 - 2 * (x * x + z * z), m[1][2] = 2 * (y * z - x * w);
  m[2][0] = 2 * (x * z - y * w), m[2][1] = 2 * (y * z + x * w), m[2][2] = 1 - 2 * (x * x + y * y);
}

Vec3d matrix_times(const double m[3][3], Vec3d v) {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

TEST(Math, RotateMatchesMatrix) {
  Random rng(1);
  for (int i = 0; i < 5000; ++i) {
    const Quatd q = rng.rotation();
    const Vec3d v = rng.vector(10.0);
    double m[3][3];
    to_matrix(q, m);
    EXPECT_LT(distance(rotate(q, v), matrix_times(m, v)), 1e-12);
    EXPECT_LT(distance(rotate(-q, v), rotate(q, v)), 1e-12) << "double cover";
  }
}

TEST(Math, RotateIsConjugation) {
  Random rng(2);
  for (int i = 0; i < 2000; ++i) {
    const Quatd q = rng.rotation();
    const Vec3d v = rng.vector(5.0);
    const Quatd p = q * Quatd{v.x, v.y, v.z, 0.0} * conjugate(q);
    EXPECT_LT(distance(rotate(q, v), Vec3d{p.x, p.y, p.z}), 1e-12);
    EXPECT_NEAR(p.w, 0.0, 1e-12);
  }
}

TEST(Math, CompositionAppliesRightFirstAndIsAssociative) {
  Random rng(3);
  for (int i = 0; i < 3000; ++i) {
    const Quatd a = rng.rotation(), b = rng.rotation(), c = rng.rotation();
    const Vec3d v = rng.vector(3.0);
    EXPECT_LT(length((a * b) * c - a * (b * c)), 1e-14);
    EXPECT_LT(distance(rotate(a * b, v), rotate(a, rotate(b, v))), 1e-12);
    EXPECT_NEAR(length(a * b), 1.0, 1e-14);
    EXPECT_LT(rotation_distance(a * conjugate(a), Quatd::identity()), 1e-14);
  }
}

TEST(Math, TransformCompositionIsAssociativeAndMatchesPointChain) {
  Random rng(4);
  auto random_transform = [&](bool uniform_scale) {
    const double s = rng.uniform(0.5, 2.0);
    const Vec3d scale = uniform_scale ? Vec3d{s, s, s} : Vec3d{rng.uniform(0.5, 2), rng.uniform(0.5, 2), s};
    return Transformd(rng.rotation(), rng.vector(10.0), scale);
  };
  for (int i = 0; i < 3000; ++i) {
    // With uniform scale, qvv composition is exact: points chain through it.
    const Transformd a = random_transform(true), b = random_transform(true), c = random_transform(true);
    const Vec3d p = rng.vector(4.0);
    EXPECT_LT(distance(transform_point(a * b, p), transform_point(a, transform_point(b, p))), 1e-11);
    const Transformd left = (a * b) * c, right = a * (b * c);
    EXPECT_LT(rotation_distance(left.rotation, right.rotation), 1e-13);
    EXPECT_LT(distance(left.translation, right.translation), 1e-11);
    EXPECT_LT(distance(left.scale, right.scale), 1e-13);
  }
  // Translations and rotations compose exactly when scale is 1 on one side.
  const Transformd parent(from_axis_angle(Vec3d{0, 0, 1}, kPi / 2), Vec3d{1, 2, 3}, Vec3d{2, 2, 2});
  const Transformd child(Quatd::identity(), Vec3d{1, 0, 0}, Vec3d{1, 1, 1});
  const Transformd object = parent * child;
  EXPECT_LT(distance(object.translation, Vec3d{1, 4, 3}), 1e-15);  // (1,0,0)*2 rotated to (0,2,0)
  EXPECT_LT(distance(object.scale, Vec3d{2, 2, 2}), 0.0 + 1e-15);
}

TEST(Math, AxisAngleRoundTrip) {
  Random rng(5);
  for (int i = 0; i < 5000; ++i) {
    const Vec3d axis = rng.unit_vector();
    const double angle = rng.uniform(0.0, kPi);
    const Quatd q = from_axis_angle(axis, angle);
    EXPECT_NEAR(length(q), 1.0, 1e-15);
    Vec3d axis2;
    double angle2 = 0;
    to_axis_angle(q, axis2, angle2);
    EXPECT_NEAR(angle2, angle, 1e-12);
    if (angle > 1e-6 && angle < kPi - 1e-6) {
      EXPECT_LT(distance(axis2, axis), 1e-9);
    }
    EXPECT_LT(rotation_distance(from_axis_angle(axis2, angle2), q), 1e-14);
    // -q is the same rotation: to_axis_angle folds the cover.
    to_axis_angle(-q, axis2, angle2);
    EXPECT_NEAR(angle2, angle, 1e-12);
    EXPECT_NEAR(angle_between(Quatd::identity(), q), angle, 1e-12);
  }
  Vec3d axis;
  double angle = 1;
  to_axis_angle(Quatd::identity(), axis, angle);
  EXPECT_EQ(angle, 0.0);
  EXPECT_NEAR(length(axis), 1.0, 1e-15);
}

TEST(Math, AngleBetween) {
  Random rng(6);
  for (int i = 0; i < 3000; ++i) {
    const Quatd a = rng.rotation();
    const Vec3d axis = rng.unit_vector();
    const double angle = rng.uniform(0.0, kPi);
    const Quatd b = a * from_axis_angle(axis, angle);
    EXPECT_NEAR(angle_between(a, b), angle, 1e-7);  // acos-free, but θ near 0/π loses digits in |v|
    EXPECT_NEAR(angle_between(a, -b), angle, 1e-7);
  }
}

// exp/log round trip on the whole ball |v| <= π, with extra samples near 0 and near π.
TEST(Math, ExpLogRoundTrip) {
  Random rng(7);
  for (int i = 0; i < 20000; ++i) {
    double angle;
    switch (i % 4) {
      case 0:
        angle = rng.uniform(0.0, kPi);
        break;
      case 1:
        angle = std::pow(10.0, rng.uniform(-12.0, -3.0));
        break;  // near 0
      case 2:
        angle = kPi - std::pow(10.0, rng.uniform(-9.0, -2.0));
        break;  // near π
      default:
        angle = (i % 8 == 3) ? 0.0 : kPi;
        break;  // exactly
    }
    const Vec3d v = rng.unit_vector() * angle;
    const Quatd q = quat_exp(v);
    ASSERT_NEAR(length(q), 1.0, 1e-15);
    const Vec3d back = quat_log(q);
    EXPECT_LE(length(back), kPi + 1e-12);
    if (angle < kPi - 1e-6) {
      EXPECT_LT(distance(back, v), 1e-12 + 1e-9 * angle) << "angle " << angle;
    } else {
      // At π, v and -v are the same rotation: compare rotations.
      EXPECT_LT(std::min(distance(back, v), distance(back, -v)), 1e-7) << "angle " << angle;
    }
    EXPECT_LT(rotation_distance(quat_exp(back), q), 1e-14);
    // -q has the same log (the log folds the double cover).
    EXPECT_LT(rotation_distance(quat_exp(quat_log(-q)), q), 1e-14);
  }
}

TEST(Math, ExpNearZeroIsAccurate) {
  // The Taylor branch and the sin branch must agree around the switch point.
  for (double theta : {1e-20, 1e-12, 1e-8, 9.999e-5, 1e-4, 1.0001e-4, 1e-3}) {
    const Vec3d v{theta, 0, 0};
    const Quatd q = quat_exp(v);
    EXPECT_NEAR(q.x, std::sin(theta / 2), 1e-18 + 1e-15 * theta) << theta;
    EXPECT_NEAR(q.w, std::cos(theta / 2), 1e-16) << theta;
    EXPECT_NEAR(quat_log(q).x, theta, 1e-15 * theta) << theta;
  }
  const Quatf qf = quat_exp(Vec3f{1e-5f, 0, 0});
  EXPECT_NEAR(qf.x, 5e-6f, 1e-12f);
  EXPECT_EQ(quat_log(Quatd::identity()).x, 0.0);
}

TEST(Math, ExpLogFloatRoundTrip) {
  Random rng(8);
  for (int i = 0; i < 5000; ++i) {
    const Vec3d axis = rng.unit_vector();
    const double angle = rng.uniform(0.0, kPi - 1e-2);
    const Vec3f v(axis * angle);
    const Vec3f back = quat_log(quat_exp(v));
    EXPECT_LT(distance(back, v), 2e-6f);
  }
}

// A smooth curve v(t) of rotation vectors reaching well past |v| = π, given to
// quat_log_continuous as exp(v) and -exp(v) alternately: the continuous log must
// give back the curve itself (no jump of 2π at θ = π, no flip with the sign).
TEST(Math, LogContinuousRecoversCurveAcrossDoubleCoverAndPi) {
  Random rng(9);
  for (int track = 0; track < 20; ++track) {
    const Vec3d a = rng.unit_vector(), b = rng.unit_vector();
    const double phase = rng.uniform(0.0, 2 * kPi), radius_max = rng.uniform(3.5, 6.0);
    auto curve = [&](double t) {
      const Vec3d direction = normalize(a * std::cos(t + phase) + b * std::sin(1.3 * t));
      const double radius = 0.2 + radius_max * (0.5 - 0.5 * std::cos(t));
      return direction * radius;
    };
    Vec3d previous = quat_log(quat_exp(curve(0.0)));
    double largest = 0;
    for (int i = 1; i <= 2000; ++i) {
      const double t = i * 0.005;
      const Vec3d truth = curve(t);
      const Quatd q = quat_exp(truth);
      const Vec3d v = quat_log_continuous((i % 2) ? -q : q, previous);
      ASSERT_LT(distance(v, truth), 1e-9) << "track " << track << " step " << i << " |v| " << length(truth);
      ASSERT_LT(rotation_distance(quat_exp(v), q), 1e-12);
      largest = std::max(largest, length(v));
      previous = v;
    }
    EXPECT_GT(largest, 3.5);  // the curve did cross θ = π
  }
}

// Spinning a joint through five full turns about one axis, at varying speed and
// with an arbitrary phase and sign: consecutive logs stay close, the vector keeps
// growing along the axis instead of wrapping, and exp(log) is the rotation.
TEST(Math, LogContinuousFollowsSeveralFullTurns) {
  Random rng(10);
  for (int track = 0; track < 20; ++track) {
    const Vec3d axis = rng.unit_vector();
    const double phase = rng.uniform(-0.5, 0.5);
    const double step = rng.uniform(0.02, 0.4);
    Vec3d previous = quat_log(from_axis_angle(axis, phase));
    int i = 0;
    for (double angle = phase + step; angle < 10 * kPi;
         angle += step * (1.0 + 0.5 * std::sin(i * 0.1)), ++i) {
      const Quatd q = (i % 3 == 1) ? -from_axis_angle(axis, angle) : from_axis_angle(axis, angle);
      const Vec3d v = quat_log_continuous(q, previous);
      ASSERT_LT(distance(v, previous), 1.5 * step + 1e-9) << "track " << track << " angle " << angle;
      ASSERT_LT(distance(v, axis * angle), 1e-9 * (1 + angle)) << "track " << track << " angle " << angle;
      ASSERT_LT(rotation_distance(quat_exp(v), q), 1e-12);
      previous = v;
    }
    EXPECT_GT(length(previous), 9 * kPi);
  }
}

// Off a single spin axis, exp is singular on the shell |v| = 2π (every axis maps to
// the identity), so a track that wobbles there may jump; between shells it must not.
TEST(Math, LogContinuousDoesNotWrapBetweenShells) {
  Random rng(12);
  for (int track = 0; track < 20; ++track) {
    Quatd q = rng.rotation();
    Vec3d previous = quat_log(q);
    const Vec3d spin = rng.unit_vector() * 0.03;
    for (int i = 0; i < 400; ++i) {
      q = normalize(q * quat_exp(spin + rng.vector(0.01)));
      const Vec3d v = quat_log_continuous((i % 2) ? -q : q, previous);
      ASSERT_LT(rotation_distance(quat_exp(v), q), 1e-12);
      const double shell_gap = std::fabs(std::remainder(length(v), 2 * kPi));
      if (shell_gap > 0.5) {
        ASSERT_LT(distance(v, previous), 0.5) << "track " << track << " step " << i;
      }
      previous = v;
    }
  }
}

TEST(Math, LogContinuousThroughIdentityAndFromZero) {
  // From zero the plain log is returned; at the identity a 2πk multiple of the previous axis.
  const Quatd q = from_axis_angle(Vec3d{0, 1, 0}, 0.5);
  EXPECT_LT(distance(quat_log_continuous(q, Vec3d{}), quat_log(q)), 1e-15);
  const Vec3d near_two_pi{0, 0, 2 * kPi - 0.01};
  const Vec3d at_identity = quat_log_continuous(Quatd::identity(), near_two_pi);
  EXPECT_LT(distance(at_identity, Vec3d{0, 0, 2 * kPi}), 1e-12);
  EXPECT_LT(distance(quat_log_continuous(-Quatd::identity(), Vec3d{0, 0, 0.01}), Vec3d{}), 1e-15);
}

TEST(Math, SlerpEndpointsAndMidpoint) {
  Random rng(11);
  for (int i = 0; i < 5000; ++i) {
    const Quatd a = rng.rotation();
    const Vec3d axis = rng.unit_vector();
    // Include nearly equal rotations (nlerp branch) and far ones.
    const double angle = (i % 2) ? rng.uniform(0.0, 0.05) : rng.uniform(0.05, kPi - 1e-3);
    const Quatd b_true = a * from_axis_angle(axis, angle);
    const Quatd b = (i % 3 == 0) ? -b_true : b_true;  // the far representative must not matter
    EXPECT_LT(rotation_distance(slerp(a, b, 0.0), a), 1e-14);
    EXPECT_LT(rotation_distance(slerp(a, b, 1.0), b), 1e-14);
    const Quatd mid = slerp(a, b, 0.5);
    EXPECT_NEAR(length(mid), 1.0, 1e-14);
    EXPECT_LT(rotation_distance(mid, a * from_axis_angle(axis, angle / 2)), 1e-9);
    const double t = rng.uniform(0.0, 1.0);
    EXPECT_NEAR(angle_between(a, slerp(a, b, t)), t * angle,
                1e-6 + 2e-3 * angle * (angle < 0.05 ? angle : 0.0));
    // nlerp has the right endpoints and stays on the same great arc.
    EXPECT_LT(rotation_distance(nlerp(a, b, 1.0), b), 1e-14);
    EXPECT_LT(rotation_distance(nlerp(a, b, 0.5), mid), 1e-9);
  }
}

TEST(Math, CanonicalAlignAndFiniteHelpers) {
  EXPECT_EQ(canonical(Quatd{0, 0, 0, -1}).w, 1.0);
  const Quatd a{0.1, 0.2, 0.3, 0.9}, b{-0.1, -0.2, -0.3, -0.9};
  EXPECT_EQ(align_to(b, a).w, 0.9);
  EXPECT_EQ(align_to(a, a).w, 0.9);
  EXPECT_TRUE(is_finite(a));
  EXPECT_FALSE(is_finite(Quatd{0, NAN, 0, 1}));
  EXPECT_FALSE(is_finite(Vec3f{INFINITY, 0, 0}));
  EXPECT_EQ(normalize(Quatd{0, 0, 0, 0}).w, 1.0);
  EXPECT_EQ(normalize(Vec3d{0, 0, 0}).x, 1.0);
  Vec3d v{1, 2, 3};
  v[1] = 5;
  EXPECT_EQ(v.y, 5.0);
  EXPECT_EQ(v[2], 3.0);
  Quatd q;
  q[3] = 0.5;
  EXPECT_EQ(q.w, 0.5);
  const Transformf f(Transformd(Quatd::identity(), Vec3d{1, 2, 3}, Vec3d{1, 1, 1}));
  EXPECT_EQ(f.translation.z, 3.0f);
}

}  // namespace
}  // namespace vela
