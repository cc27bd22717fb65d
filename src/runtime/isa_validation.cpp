// Runs every ISA × variant over the clip and compares it with the double-precision
// reference: the evidence behind every accuracy claim vela makes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "vela/error_metric.h"
#include "vela/validation.h"

namespace vela {
namespace {

constexpr Variant kAllVariants[] = {
    Variant::straightforward, Variant::slerp180_sincos, Variant::slerp180_poly5, Variant::slerp180_poly7,
    Variant::onlerp,          Variant::expmap_poly,     Variant::expmap_sincos,  Variant::nlerp};
constexpr Isa kAllIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};

std::vector<double> probe_times(const CompressedClip& clip, const ValidationSettings& settings) {
  std::vector<double> times;
  for (uint32_t i = 0; i < clip.num_samples; ++i) times.push_back(i / clip.sample_rate);
  std::mt19937 rng(settings.seed);
  std::uniform_real_distribution<double> any_time(0.0, clip.duration());
  for (uint32_t i = 0; i < settings.random_times; ++i) times.push_back(any_time(rng));
  return times;
}

double max_abs_difference(Vec3d a, Vec3d b) {
  return std::max({std::fabs(a.x - b.x), std::fabs(a.y - b.y), std::fabs(a.z - b.z)});
}

// Deviation of one ISA × variant from the reference at the given times.
void compare_with_reference(const CompressedClip& clip, const std::vector<double>& times,
                            ValidationResult& r) {
  Context context(clip, r.variant, r.isa);
  const size_t n = clip.num_joints();
  std::vector<Transformf> lossy(n);
  std::vector<Transformd> exact(n);
  for (const double t : times) {
    sample(context, t, lossy);
    sample_reference(clip, t, exact);
    for (size_t j = 0; j < n; ++j) {
      const Quatd q(lossy[j].rotation);
      r.max_angle = std::max(r.max_angle, angle_between(normalize(q), exact[j].rotation));
      r.max_translation =
          std::max({r.max_translation, max_abs_difference(Vec3d(lossy[j].translation), exact[j].translation),
                    max_abs_difference(Vec3d(lossy[j].scale), exact[j].scale)});
    }
  }
}

double error_vs_source(const CompressedClip& clip, const RawClip& source, Isa isa, Variant variant) {
  Context context(clip, variant, isa);
  std::vector<Transformf> lossy(clip.num_joints());
  const PoseSampler sampler = [&](double t, std::span<Transformd> out) {
    sample(context, t, lossy);
    for (size_t j = 0; j < lossy.size(); ++j) out[j] = Transformd(lossy[j]);
  };
  return measure_error(source, sampler, clip.shell_distance).max_error;
}

}  // namespace

std::vector<ValidationResult> validate_runtime(const CompressedClip& clip, const RawClip* source,
                                               const ValidationSettings& settings) {
  const std::vector<double> times = probe_times(clip, settings);
  std::vector<ValidationResult> results;
  for (const Isa isa : kAllIsas) {
    if (!isa_supported(isa)) continue;
    for (const Variant variant : kAllVariants) {
      if (!variant_supports(clip.codec, variant)) continue;
      ValidationResult r;
      r.isa = isa;
      r.variant = variant;
      compare_with_reference(clip, times, r);
      r.max_error_vs_source =
          source ? error_vs_source(clip, *source, isa, variant) : std::numeric_limits<double>::quiet_NaN();
      results.push_back(r);
    }
  }
  return results;
}

double variant_angle_bound(Variant variant) {
  switch (variant) {
    case Variant::slerp180_poly5:
      return 3e-4;
    case Variant::onlerp:
      return 1e-3;
    default:
      return 2e-6;
  }
}

}  // namespace vela
