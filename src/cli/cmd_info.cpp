// `vela info FILE [--json]`: what a clip holds, and which of its tracks move.
//
// A track is "constant" when every sample equals the first within kConstantEpsilon
// per component (quaternions compared up to sign, since q and -q are the same
// rotation); otherwise "animated". This is a description of the data, not the
// codec's own (error-driven) decision.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cli/command.h"
#include "cli/json.h"
#include "vela/raw_clip.h"
#include "vela/readers.h"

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

int run_info(Args& args) {
  const bool json = args.take_flag("--json");
  const std::string path = args.take_positional("FILE");
  args.finish();
  const RawClip clip = read_clip(path);
  const TrackCounts r = count_tracks(clip.rotations);
  const TrackCounts t = count_tracks(clip.translations);
  const TrackCounts s = count_tracks(clip.scales);
  if (json) {
    JsonObject o;
    o.add("file", path)
        .add("name", clip.name)
        .add("joints", double(clip.num_joints()))
        .add("roots", double(clip.skeleton.num_roots()))
        .add("samples", double(clip.num_samples))
        .add("sample_rate", clip.sample_rate)
        .add("duration", clip.duration())
        .add("raw_bytes", double(clip.raw_bytes()))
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
  std::printf("%s: clip '%s'\n", path.c_str(), clip.name.c_str());
  std::printf("  joints       %zu (%zu root%s)\n", clip.num_joints(), clip.skeleton.num_roots(),
              clip.skeleton.num_roots() == 1 ? "" : "s");
  std::printf("  samples      %u at %g Hz, %.6g s\n", clip.num_samples, clip.sample_rate, clip.duration());
  std::printf("  raw size     %llu bytes\n", static_cast<unsigned long long>(clip.raw_bytes()));
  std::printf("  tracks       animated / constant (within %g)\n", kConstantEpsilon);
  std::printf("    rotation     %zu / %zu\n", r.animated, r.constant);
  std::printf("    translation  %zu / %zu\n", t.animated, t.constant);
  std::printf("    scale        %zu / %zu\n", s.animated, s.constant);
  return 0;
}

const Register kInfo("info", "info FILE [--json]   joints, samples, rate, duration, animated tracks",
                     run_info);

}  // namespace
}  // namespace vela::cli
