// `vela info FILE [--json]`: what a clip holds, and which of its tracks move.
//
// A source clip (.acl.sjson, .bvh): a track is "constant" when every sample equals the
// first within kConstantEpsilon per component (quaternions compared up to sign, since q
// and -q are the same rotation); otherwise "animated". This is a description of the
// data, not the codec's own (error-driven) decision.
//
// A compressed clip (.vela): its codec, decoder and guarantee, its size against the raw
// clip's, its keys, and its tracks as the compressor kept them (animated, constant, or
// the bind pose's).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "cli/command.h"
#include "cli/json.h"
#include "vela/compress.h"
#include "vela/compressed_clip.h"
#include "vela/raw_clip.h"
#include "vela/readers.h"
#include "vela/vela_file.h"

namespace vela::cli {
namespace {

constexpr double kConstantEpsilon = 1e-6;

double max_abs_difference(Vec3d a, Vec3d b) {
  return std::max({std::fabs(a.x - b.x), std::fabs(a.y - b.y), std::fabs(a.z - b.z)});
}
double max_abs_difference(Quatd a, Quatd b) {
  const auto diff = [](Quatd p, Quatd q) {
    return std::max({std::fabs(p.x - q.x), std::fabs(p.y - q.y), std::fabs(p.z - q.z), std::fabs(p.w - q.w)});
  };
  return std::min(diff(a, b), diff(a, -b));
}

template <class T>
bool is_constant(const std::vector<T>& samples) {
  for (const T& s : samples)
    if (max_abs_difference(s, samples.front()) > kConstantEpsilon) return false;
  return true;
}

struct TrackCounts {
  size_t animated = 0;
  size_t constant = 0;
};

template <class T>
TrackCounts count_tracks(const std::vector<std::vector<T>>& tracks) {
  TrackCounts c;
  for (const auto& t : tracks) ++(is_constant(t) ? c.constant : c.animated);
  return c;
}

// What every clip has, source or compressed: JSON fields and the text lines.
template <class Clip>
void add_clip_fields(JsonObject& o, const std::string& path, const Clip& clip) {
  o.add("file", path)
      .add("name", clip.name)
      .add("joints", double(clip.num_joints()))
      .add("roots", double(clip.skeleton.num_roots()))
      .add("samples", double(clip.num_samples))
      .add("sample_rate", clip.sample_rate)
      .add("duration", clip.duration());
}
template <class Clip>
void print_clip_lines(const std::string& path, const char* what, const Clip& clip) {
  std::printf("%s: %s '%s'\n", path.c_str(), what, clip.name.c_str());
  std::printf("  joints       %zu (%zu root%s)\n", clip.num_joints(), clip.skeleton.num_roots(),
              clip.skeleton.num_roots() == 1 ? "" : "s");
  std::printf("  samples      %u at %g Hz, %.6g s\n", clip.num_samples, clip.sample_rate, clip.duration());
}

struct HeaderCounts {
  size_t animated = 0, constant = 0, bind = 0;
};

HeaderCounts count_headers(const std::vector<TrackHeader>& tracks) {
  HeaderCounts c;
  for (const TrackHeader& t : tracks)
    ++(t.kind == TrackKind::animated ? c.animated : t.kind == TrackKind::constant ? c.constant : c.bind);
  return c;
}

int info_of_compressed(const std::string& path, bool json) {
  const CompressedClip clip = load_vela(path);
  const uint64_t raw = clip.raw_bytes();
  const uint64_t bytes = compressed_size(clip);
  const double ratio = bytes ? double(raw) / double(bytes) : 0.0;
  const HeaderCounts r = count_headers(clip.rotations), t = count_headers(clip.translations),
                     s = count_headers(clip.scales);
  if (json) {
    JsonObject o;
    add_clip_fields(o, path, clip);
    o.add("codec", codec_name(clip.codec))
        .add("variant", variant_name(clip.variant))
        .add("error_tolerance", clip.error_tolerance)
        .add("shell_distance", clip.shell_distance)
        .add("raw_bytes", double(raw))
        .add("compressed_bytes", double(bytes))
        .add("ratio", ratio)
        .add("keys", double(clip.total_keys()))
        .add("anchors", double(clip.anchor_keys.size()));
    for (const auto& [kind, c] :
         {std::pair{"rotations", r}, std::pair{"translations", t}, std::pair{"scales", s}}) {
      o.add(std::string("animated_") + kind, double(c.animated));
      o.add(std::string("constant_") + kind, double(c.constant));
      o.add(std::string("bind_") + kind, double(c.bind));
    }
    std::printf("%s\n", o.str().c_str());
    return 0;
  }
  print_clip_lines(path, "compressed clip", clip);
  std::printf("  codec        %s, decoder %s\n", codec_name(clip.codec), variant_name(clip.variant));
  if (clip.shell_distance > 0)
    std::printf("  guarantee    error <= %g at %g units from each joint\n", clip.error_tolerance,
                clip.shell_distance);
  else
    std::printf("  guarantee    error <= %g at each joint's vertex distance\n", clip.error_tolerance);
  std::printf("  size         %llu bytes, %.2f:1 of the raw %llu\n", static_cast<unsigned long long>(bytes),
              ratio, static_cast<unsigned long long>(raw));
  std::printf("  keys         %llu (%zu anchors)\n", static_cast<unsigned long long>(clip.total_keys()),
              clip.anchor_keys.size());
  std::printf("  tracks       animated / constant / bind pose\n");
  std::printf("    rotation     %zu / %zu / %zu\n", r.animated, r.constant, r.bind);
  std::printf("    translation  %zu / %zu / %zu\n", t.animated, t.constant, t.bind);
  std::printf("    scale        %zu / %zu / %zu\n", s.animated, s.constant, s.bind);
  return 0;
}

int run_info(Args& args) {
  const bool json = args.take_flag("--json");
  const std::string path = args.take_positional("FILE");
  args.finish();
  if (is_vela_path(path)) return info_of_compressed(path, json);
  const RawClip clip = read_clip(path);
  const TrackCounts r = count_tracks(clip.rotations);
  const TrackCounts t = count_tracks(clip.translations);
  const TrackCounts s = count_tracks(clip.scales);
  if (json) {
    JsonObject o;
    add_clip_fields(o, path, clip);
    o.add("raw_bytes", double(clip.raw_bytes()))
        .add("animated_rotations", double(r.animated))
        .add("constant_rotations", double(r.constant))
        .add("animated_translations", double(t.animated))
        .add("constant_translations", double(t.constant))
        .add("animated_scales", double(s.animated))
        .add("constant_scales", double(s.constant))
        .add("constant_threshold", kConstantEpsilon);
    std::printf("%s\n", o.str().c_str());
    return 0;
  }
  print_clip_lines(path, "clip", clip);
  std::printf("  raw size     %llu bytes\n", static_cast<unsigned long long>(clip.raw_bytes()));
  std::printf("  tracks       animated / constant (within %g)\n", kConstantEpsilon);
  std::printf("    rotation     %zu / %zu\n", r.animated, r.constant);
  std::printf("    translation  %zu / %zu\n", t.animated, t.constant);
  std::printf("    scale        %zu / %zu\n", s.animated, s.constant);
  return 0;
}

const Register kInfo("info",
                     "info FILE [--json]   joints, samples, rate, duration, animated tracks (FILE.vela: "
                     "also codec, decoder, size, keys)",
                     run_info);

}  // namespace
}  // namespace vela::cli
