// local_to_object on hand-built skeletons, including several roots.
#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <vector>

#include "vela/hierarchy.h"
#include "vela/skeleton.h"

namespace vela {
namespace {

constexpr double kPi = std::numbers::pi;

Transformd make(Quatd r, Vec3d t, Vec3d s = {1, 1, 1}) { return Transformd(r, t, s); }
Quatd about_z(double angle) { return from_axis_angle(Vec3d{0, 0, 1}, angle); }

void expect_near(const Transformd& a, const Transformd& b, double tol) {
  EXPECT_LE(std::min(length(a.rotation - b.rotation), length(a.rotation + b.rotation)), tol);
  EXPECT_LE(distance(a.translation, b.translation), tol);
  EXPECT_LE(distance(a.scale, b.scale), tol);
}

// Two chains and a lone root:
//   0 root at (10,0,0) turned 90° about z -> 1 child at (1,0,0) -> 2 child at (0,2,0)
//   3 second root at (0,0,5), scale 2      -> 4 child at (1,1,0) turned 90° about z -> 5 at (1,0,0)
//   6 lone root
struct Fixture {
  std::vector<int32_t> parents{-1, 0, 1, -1, 3, 4, -1};
  std::vector<Transformd> local{
      make(about_z(kPi / 2), {10, 0, 0}), make(Quatd::identity(), {1, 0, 0}),
      make(Quatd::identity(), {0, 2, 0}), make(Quatd::identity(), {0, 0, 5}, {2, 2, 2}),
      make(about_z(kPi / 2), {1, 1, 0}),  make(Quatd::identity(), {1, 0, 0}),
      make(about_z(0.3), {-4, 0, 0})};
};

TEST(Hierarchy, SeveralRootsMatchHandComputation) {
  Fixture f;
  std::vector<Transformd> object(f.parents.size());
  local_to_object<double>(f.parents, f.local, object);
  // Chain 1: the root's 90° turn maps +x to +y and +y to -x.
  expect_near(object[0], f.local[0], 1e-15);
  expect_near(object[1], make(about_z(kPi / 2), {10, 1, 0}), 1e-14);
  expect_near(object[2], make(about_z(kPi / 2), {8, 1, 0}), 1e-14);
  // Chain 2: scale 2 doubles child offsets and carries down.
  expect_near(object[3], f.local[3], 1e-15);
  expect_near(object[4], make(about_z(kPi / 2), {2, 2, 5}, {2, 2, 2}), 1e-14);
  expect_near(object[5], make(about_z(kPi / 2), {2, 4, 5}, {2, 2, 2}), 1e-14);
  // A root is its local transform.
  expect_near(object[6], f.local[6], 0.0);
}

TEST(Hierarchy, FloatMatchesDouble) {
  Fixture f;
  std::vector<Transformd> object(f.parents.size());
  local_to_object<double>(f.parents, f.local, object);
  std::vector<Transformf> local_f, object_f(f.parents.size());
  for (const Transformd& t : f.local) local_f.emplace_back(t);
  local_to_object<float>(f.parents, local_f, object_f);
  for (size_t i = 0; i < object.size(); ++i) expect_near(Transformd(object_f[i]), object[i], 1e-5);
}

TEST(Hierarchy, PartialRangeUsesEarlierObjects) {
  Fixture f;
  std::vector<Transformd> full(f.parents.size()), partial(f.parents.size());
  local_to_object<double>(f.parents, f.local, full);
  // First the first chain, then the rest from index 3; then one joint alone.
  local_to_object<double>(f.parents, f.local, partial, 0, 3);
  EXPECT_EQ(partial[3].translation.z, 0.0) << "count must stop the range";
  local_to_object<double>(f.parents, f.local, partial, 3);
  for (size_t i = 0; i < full.size(); ++i) expect_near(partial[i], full[i], 0.0);
  partial[5] = Transformd();
  local_to_object<double>(f.parents, f.local, partial, 5, 1);
  expect_near(partial[5], full[5], 0.0);
  // An empty or out-of-range request does nothing.
  local_to_object<double>(f.parents, f.local, partial, 7, 3);
  local_to_object<double>(f.parents, f.local, partial, 2, 0);
}

// Random deep chains: the object position of a joint equals its offsets rotated by
// the product of its ancestors' rotations (uniform scale 1).
TEST(Hierarchy, RandomChainsMatchNaiveProducts) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 50; ++trial) {
    const size_t count = 40;
    std::vector<int32_t> parents(count);
    std::vector<Transformd> local(count), object(count);
    for (size_t i = 0; i < count; ++i) {
      parents[i] = (i == 0 || rng() % 7 == 0) ? kNoParent : int32_t(rng() % i);
      local[i] = make(normalize(Quatd{n(rng), n(rng), n(rng), n(rng)}), {n(rng), n(rng), n(rng)});
    }
    local_to_object<double>(parents, local, object);
    for (size_t i = 0; i < count; ++i) {
      // Walk up to the root applying each ancestor to the point and rotation.
      Vec3d position{0, 0, 0};
      Quatd rotation = Quatd::identity();
      for (int32_t j = int32_t(i); j != kNoParent; j = parents[size_t(j)]) {
        position = rotate(local[size_t(j)].rotation, position) + local[size_t(j)].translation;
        rotation = local[size_t(j)].rotation * rotation;
      }
      EXPECT_LT(distance(object[i].translation, position), 1e-11);
      EXPECT_LT(std::min(length(object[i].rotation - rotation), length(object[i].rotation + rotation)),
                1e-12);
    }
  }
}

}  // namespace
}  // namespace vela
