#include "vela/skeleton.h"

#include <cmath>
#include <string_view>
#include <unordered_map>

#include "vela/error.h"
#include "vela/readers.h"

namespace vela {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw Error(source + ": " + what);
}

std::string joint_label(const Skeleton& s, size_t i) {
  return "joint " + std::to_string(i) + " '" + s.names[i] + "'";
}

}  // namespace

size_t Skeleton::num_roots() const {
  size_t roots = 0;
  for (const int32_t p : parents) roots += p == kNoParent;
  return roots;
}

int32_t Skeleton::find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int32_t(i);
  return -1;
}

void Skeleton::validate(const std::string& source) const {
  const size_t n = names.size();
  if (parents.size() != n || bind_pose.size() != n || vertex_distance.size() != n)
    fail(source, "skeleton arrays differ in size (" + std::to_string(n) + " names, " +
                     std::to_string(parents.size()) + " parents, " + std::to_string(bind_pose.size()) +
                     " bind transforms, " + std::to_string(vertex_distance.size()) + " vertex distances)");
  if (n == 0) fail(source, "skeleton has no joints");
  if (n > kMaxJoints)
    fail(source, std::to_string(n) + " joints exceed the limit of " + std::to_string(kMaxJoints));
  std::unordered_map<std::string_view, size_t> seen;
  seen.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (names[i].empty()) fail(source, "joint " + std::to_string(i) + " has an empty name");
    const auto [it, fresh] = seen.emplace(names[i], i);
    if (!fresh)
      fail(source, joint_label(*this, i) + " repeats the name of joint " + std::to_string(it->second));
    const int32_t p = parents[i];
    if (p != kNoParent && (p < 0 || size_t(p) >= i))
      fail(source,
           joint_label(*this, i) + " has parent " + std::to_string(p) + ", which does not come before it");
    const Transformd& b = bind_pose[i];
    if (!is_finite(b.rotation) || !is_finite(b.translation) || !is_finite(b.scale))
      fail(source, joint_label(*this, i) + " has a non-finite bind transform");
    const double len = length(b.rotation);
    if (!(std::fabs(len - 1.0) <= kUnitQuatTolerance))
      fail(source, joint_label(*this, i) + " bind rotation is not a unit quaternion (length " +
                       std::to_string(len) + ")");
    if (!std::isfinite(vertex_distance[i]) || vertex_distance[i] < 0.0)
      fail(source, joint_label(*this, i) + " has a negative or non-finite vertex distance");
  }
}

}  // namespace vela
