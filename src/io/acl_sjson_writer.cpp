// Writer of ACL `.acl.sjson` clips (version 5, binary-exact numbers), the
// counterpart of acl_sjson_reader.cpp.
#include <bit>
#include <cinttypes>
#include <cstdio>
#include <string>

#include "io/atomic_file.h"
#include "vela/writers.h"

namespace vela {
namespace {

// A sample or bind value as ACL's is_binary_exact stores it: its 64 bits in hexadecimal, quoted.
std::string exact(double v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "\"%016" PRIx64 "\"", std::bit_cast<uint64_t>(v));
  return buf;
}

// Scalars stay plain numbers, as ACL writes them; 17 digits round-trip a double.
std::string decimal(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string array(std::initializer_list<double> values) {
  std::string out = "[ ";
  bool first = true;
  for (const double v : values) {
    out += (first ? "" : ", ") + exact(v);
    first = false;
  }
  return out + " ]";
}

std::string quat(const Quatd& q) { return array({q.x, q.y, q.z, q.w}); }
std::string vec(const Vec3d& v) { return array({v.x, v.y, v.z}); }

void write_bones(std::string& out, const RawClip& clip) {
  const Skeleton& s = clip.skeleton;
  out += "bones =\n[\n";
  for (size_t j = 0; j < clip.num_joints(); ++j) {
    const Transformd& b = s.bind_pose[j];
    out += "\t{\n\t\tname = " + quoted(s.names[j]) + "\n";
    out += "\t\tparent = " + quoted(s.parents[j] == kNoParent ? "" : s.names[size_t(s.parents[j])]) + "\n";
    out += "\t\tvertex_distance = " + decimal(s.vertex_distance[j]) + "\n";
    out += "\t\tbind_rotation = " + quat(b.rotation) + "\n";
    out += "\t\tbind_translation = " + vec(b.translation) + "\n";
    out += "\t\tbind_scale = " + vec(b.scale) + "\n\t}\n";
  }
  out += "]\n\n";
}

template <class T, class Format>
void write_samples(std::string& out, const char* key, const std::vector<T>& samples, Format format) {
  out += std::string("\t\t") + key + " =\n\t\t[\n";
  for (const T& v : samples) out += "\t\t\t" + format(v) + "\n";
  out += "\t\t]\n";
}

void write_tracks(std::string& out, const RawClip& clip) {
  out += "tracks =\n[\n";
  for (size_t j = 0; j < clip.num_joints(); ++j) {
    out += "\t{\n\t\tname = " + quoted(clip.skeleton.names[j]) + "\n";
    if (clip.has_rotation[j]) write_samples(out, "rotations", clip.rotations[j], quat);
    if (clip.has_translation[j]) write_samples(out, "translations", clip.translations[j], vec);
    if (clip.has_scale[j]) write_samples(out, "scales", clip.scales[j], vec);
    out += "\t}\n";
  }
  out += "]\n";
}

}  // namespace

std::string format_acl_sjson(const RawClip& clip) {
  clip.validate(clip.name.empty() ? "clip" : clip.name);
  std::string out = "version = 5\n\nclip =\n{\n";
  out += "\tname = " + quoted(clip.name) + "\n";
  out += "\tnum_samples = " + std::to_string(clip.num_samples) + "\n";
  out += "\tsample_rate = " + decimal(clip.sample_rate) + "\n";
  out += "\tis_binary_exact = true\n}\n\n";
  write_bones(out, clip);
  write_tracks(out, clip);
  return out;
}

void write_acl_sjson(const RawClip& clip, const std::string& path) {
  const std::string text = format_acl_sjson(clip);
  io::write_file_atomically(path, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
}

}  // namespace vela
