// Field-by-field comparison of two compressed clips, bit-exact for floats: what
// "saving and loading loses nothing" means, checked by serialize_vela and the tests.
#include <bit>
#include <string>
#include <vector>

#include "vela/vela_file.h"

namespace vela {
namespace {

std::string show(double v) {
  return std::to_string(v) + " (bits " + std::to_string(std::bit_cast<uint64_t>(v)) + ")";
}

bool same(double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); }

class Differ {
 public:
  const std::string& result() const { return first_; }
  bool done() const { return !first_.empty(); }

  template <class T>
  void integer(const std::string& field, T a, T b) {
    if (!done() && a != b) first_ = field + ": " + std::to_string(a) + " vs " + std::to_string(b);
  }
  void real(const std::string& field, double a, double b) {
    if (!done() && !same(a, b)) first_ = field + ": " + show(a) + " vs " + show(b);
  }
  void text(const std::string& field, const std::string& a, const std::string& b) {
    if (!done() && a != b) first_ = field + ": '" + a + "' vs '" + b + "'";
  }
  void transform(const std::string& field, const Transformd& a, const Transformd& b) {
    for (int i = 0; i < 4; ++i)
      real(field + ".rotation[" + std::to_string(i) + "]", a.rotation[i], b.rotation[i]);
    for (int i = 0; i < 3; ++i) {
      real(field + ".translation[" + std::to_string(i) + "]", a.translation[i], b.translation[i]);
      real(field + ".scale[" + std::to_string(i) + "]", a.scale[i], b.scale[i]);
    }
  }
  void track(const std::string& field, const TrackHeader& a, const TrackHeader& b) {
    integer(field + ".kind", int(a.kind), int(b.kind));
    for (int i = 0; i < 4; ++i)
      integer(field + ".bits[" + std::to_string(i) + "]", int(a.bits[i]), int(b.bits[i]));
    integer(field + ".key_bits", a.key_bits, b.key_bits);
    integer(field + ".num_keys", a.num_keys, b.num_keys);
    integer(field + ".first_key", a.first_key, b.first_key);
    integer(field + ".first_param", a.first_param, b.first_param);
    integer(field + ".num_params", a.num_params, b.num_params);
    integer(field + ".bit_offset", a.bit_offset, b.bit_offset);
    integer(field + ".first_anchor", a.first_anchor, b.first_anchor);
    integer(field + ".num_anchors", a.num_anchors, b.num_anchors);
  }
  template <class T, class Compare>
  void list(const std::string& field, const std::vector<T>& a, const std::vector<T>& b, Compare element) {
    integer(field + ".size()", a.size(), b.size());
    for (size_t i = 0; i < a.size() && !done(); ++i)
      element(field + "[" + std::to_string(i) + "]", a[i], b[i]);
  }

 private:
  std::string first_;
};

}  // namespace

std::string clip_difference(const CompressedClip& a, const CompressedClip& b) {
  Differ d;
  d.text("name", a.name, b.name);
  const Skeleton& sa = a.skeleton;
  const Skeleton& sb = b.skeleton;
  d.list("skeleton.names", sa.names, sb.names,
         [&](const std::string& f, auto& x, auto& y) { d.text(f, x, y); });
  d.list("skeleton.parents", sa.parents, sb.parents,
         [&](const std::string& f, auto x, auto y) { d.integer(f, x, y); });
  d.list("skeleton.bind_pose", sa.bind_pose, sb.bind_pose,
         [&](const std::string& f, auto& x, auto& y) { d.transform(f, x, y); });
  d.list("skeleton.vertex_distance", sa.vertex_distance, sb.vertex_distance,
         [&](const std::string& f, auto x, auto y) { d.real(f, x, y); });
  d.real("sample_rate", a.sample_rate, b.sample_rate);
  d.integer("num_samples", a.num_samples, b.num_samples);
  d.integer("codec", int(a.codec), int(b.codec));
  d.integer("variant", int(a.variant), int(b.variant));
  d.real("error_tolerance", a.error_tolerance, b.error_tolerance);
  d.real("shell_distance", a.shell_distance, b.shell_distance);
  const auto track = [&](const std::string& f, auto& x, auto& y) { d.track(f, x, y); };
  d.list("rotations", a.rotations, b.rotations, track);
  d.list("translations", a.translations, b.translations, track);
  d.list("scales", a.scales, b.scales, track);
  const auto integer = [&](const std::string& f, auto x, auto y) { d.integer(f, x, y); };
  d.list("key_frames", a.key_frames, b.key_frames, integer);
  d.list("anchor_keys", a.anchor_keys, b.anchor_keys, integer);
  // float -> double is exact and keeps distinct bit patterns distinct.
  d.list("params", a.params, b.params, [&](const std::string& f, float x, float y) { d.real(f, x, y); });
  d.list("payload", a.payload, b.payload, integer);
  return d.result();
}

}  // namespace vela
