// Writer of BVH motion capture, the counterpart of bvh_reader.cpp: every joint
// gets 6 channels (positions, then Z Y X rotations in degrees).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "vela/error.h"
#include "vela/writers.h"

namespace vela {
namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v == 0.0 ? 0.0 : v);  // no "-0"
  return buf;
}

// Euler angles (degrees) with q = Rz(z) · Ry(y) · Rx(x), the order of the channels.
Vec3d euler_zyx_degrees(Quatd q) {
  q = normalize(q);
  const double m00 = 1 - 2 * (q.y * q.y + q.z * q.z);
  const double m10 = 2 * (q.x * q.y + q.w * q.z);
  const double m20 = 2 * (q.x * q.z - q.w * q.y);
  const double m21 = 2 * (q.y * q.z + q.w * q.x);
  const double m22 = 1 - 2 * (q.x * q.x + q.y * q.y);
  const double cos_y = std::sqrt(m00 * m00 + m10 * m10);
  Vec3d angles;
  angles.y = std::atan2(-m20, cos_y);
  if (cos_y > 1e-12) {
    angles.z = std::atan2(m10, m00);
    angles.x = std::atan2(m21, m22);
  } else {  // gimbal lock: only z ± x is defined; put it all in z
    const double m01 = 2 * (q.x * q.y - q.w * q.z);
    const double m11 = 1 - 2 * (q.x * q.x + q.z * q.z);
    angles.z = std::atan2(-m01, m11);
    angles.x = 0;
  }
  return angles * (180.0 / std::numbers::pi);
}

void check_name(const std::string& name) {
  const bool bad = name.empty() || std::any_of(name.begin(), name.end(), [](char c) {
                     return std::isspace(static_cast<unsigned char>(c)) || c == '{' || c == '}';
                   });
  if (bad)
    throw Error("BVH export: joint name '" + name +
                "' is not a single word (spaces and braces are not allowed)");
}

void check_scale(const RawClip& clip) {
  for (size_t j = 0; j < clip.num_joints(); ++j)
    for (uint32_t i = 0; i < clip.num_samples; ++i) {
      const Vec3d s = clip.scales[j][i];
      if (s.x != 1.0 || s.y != 1.0 || s.z != 1.0)
        throw Error("BVH export: joint '" + clip.skeleton.names[j] + "' has scale (" + number(s.x) + ", " +
                    number(s.y) + ", " + number(s.z) + ") at sample " + std::to_string(i) +
                    "; BVH cannot store scale (export to .acl.sjson, or drop it: drop_scale, vela export "
                    "--drop-scale)");
    }
}

class HierarchyWriter {
 public:
  HierarchyWriter(const RawClip& clip, std::string& out) : clip_(clip), out_(out) {
    children_.resize(clip.num_joints());
    for (size_t j = 0; j < clip.num_joints(); ++j)
      if (clip.skeleton.parents[j] != kNoParent) children_[size_t(clip.skeleton.parents[j])].push_back(j);
  }

  // Joints in the order the file lists them (depth first): the order of the motion
  // values. Iterative, so a long chain of joints cannot overflow the stack.
  std::vector<size_t> write() {
    struct Step {
      size_t joint;
      int depth;
      bool close;
    };
    std::vector<Step> stack;
    for (size_t j = clip_.num_joints(); j-- > 0;)
      if (clip_.skeleton.parents[j] == kNoParent) stack.push_back({j, 0, false});
    while (!stack.empty()) {
      const Step step = stack.back();
      stack.pop_back();
      if (step.close) {
        close_joint(step.joint, step.depth);
        continue;
      }
      open_joint(step.joint, step.depth);
      stack.push_back({step.joint, step.depth, true});
      const auto& children = children_[step.joint];
      for (auto it = children.rbegin(); it != children.rend(); ++it)
        stack.push_back({*it, step.depth + 1, false});
    }
    return order_;
  }

 private:
  void line(int depth, const std::string& text) {
    out_.append(size_t(depth), '\t');
    out_ += text;
    out_ += '\n';
  }

  void open_joint(size_t j, int depth) {
    order_.push_back(j);
    const Vec3d offset = clip_.skeleton.bind_pose[j].translation;
    line(depth, std::string(depth == 0 ? "ROOT " : "JOINT ") + clip_.skeleton.names[j]);
    line(depth, "{");
    line(depth + 1, "OFFSET " + number(offset.x) + " " + number(offset.y) + " " + number(offset.z));
    line(depth + 1, "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation");
  }

  void close_joint(size_t j, int depth) {
    if (children_[j].empty()) {
      line(depth + 1, "End Site");
      line(depth + 1, "{");
      line(depth + 2, "OFFSET 0 0 0");
      line(depth + 1, "}");
    }
    line(depth, "}");
  }

  const RawClip& clip_;
  std::string& out_;
  std::vector<std::vector<size_t>> children_;
  std::vector<size_t> order_;
};

void write_motion(std::string& out, const RawClip& clip, const std::vector<size_t>& order) {
  out += "MOTION\nFrames: " + std::to_string(clip.num_samples) + "\n";
  out += "Frame Time: " + number(1.0 / clip.sample_rate) + "\n";
  for (uint32_t i = 0; i < clip.num_samples; ++i) {
    std::string row;
    for (const size_t j : order) {
      // The reader adds OFFSET to the position channels, which come before the rotations.
      const Vec3d p = clip.translations[j][i] - clip.skeleton.bind_pose[j].translation;
      const Vec3d r = euler_zyx_degrees(clip.rotations[j][i]);
      for (const double v : {p.x, p.y, p.z, r.z, r.y, r.x}) {
        if (!row.empty()) row += ' ';
        row += number(v);
      }
    }
    out += row + "\n";
  }
}

}  // namespace

bool has_non_unit_scale(const RawClip& clip) {
  for (const auto& track : clip.scales)
    for (const Vec3d& s : track)
      if (s.x != 1.0 || s.y != 1.0 || s.z != 1.0) return true;
  return false;
}

std::string format_bvh(const RawClip& clip, bool drop_scale) {
  clip.validate(clip.name.empty() ? "clip" : clip.name);
  for (const std::string& name : clip.skeleton.names) check_name(name);
  if (!drop_scale) check_scale(clip);
  std::string out = "HIERARCHY\n";
  const std::vector<size_t> order = HierarchyWriter(clip, out).write();
  write_motion(out, clip, order);
  return out;
}

void write_bvh(const RawClip& clip, const std::string& path, bool drop_scale) {
  const std::string text = format_bvh(clip, drop_scale);
  io::write_file_atomically(path, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
}

}  // namespace vela
