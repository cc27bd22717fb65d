// Every shared ACL clip, compressed with each codec's default variant, sampled on
// every supported ISA with every variant of that codec, against sample_reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "data_dir.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/readers.h"
#include "vela/runtime.h"

namespace vela {
namespace {

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};
constexpr Variant kVariants[] = {
    Variant::straightforward, Variant::slerp180_sincos, Variant::slerp180_poly5, Variant::slerp180_poly7,
    Variant::onlerp,          Variant::expmap_poly,     Variant::expmap_sincos,  Variant::nlerp};

double bound(Variant v) {
  if (v == Variant::slerp180_poly5) return 3e-4;
  if (v == Variant::onlerp) return 1e-3;
  return 2e-6;
}

// Clips with a transform track list (not a skeleton) are not clips vela reads.
bool is_skeletal(const std::string& path) {
  return path.find("track_list") == std::string::npos && path.find("no_output") == std::string::npos &&
         path.find("format_reference") == std::string::npos;
}

TEST(RuntimeSharedClips, EveryIsaAndVariantMatchesTheReference) {
  VELA_REQUIRE_DATA();
  size_t clips = 0;
  for (const std::string& path : testing::data_files("acl", ".acl.sjson")) {
    if (!is_skeletal(path)) continue;
    const RawClip raw = read_clip(path);
    for (const Codec codec : {Codec::velocity_chained, Codec::expmap, Codec::keyframe}) {
      // Compression dominates the run time: the long clips only with the default codec.
      if (raw.num_samples > 100 && codec != Codec::velocity_chained) continue;
      CompressSettings settings;
      settings.codec = codec;
      settings.variant = default_variant(codec);
      CompressedClip clip;
      try {
        clip = compress(raw, settings).clip;
      } catch (const Error& e) {  // e.g. the clip with infinite error values: nothing to sample
        std::printf("[ skipped ] %s (%s): %s\n", path.c_str(), codec_name(codec), e.what());
        continue;
      }
      ++clips;
      // Every sample and a few random times, sparsely on the long clips.
      std::vector<double> times;
      const uint32_t step = clip.num_samples > 100 ? 7 : 1;
      for (uint32_t i = 0; i < clip.num_samples; i += step) times.push_back(i / clip.sample_rate);
      std::mt19937 rng(4);
      std::uniform_real_distribution<double> any(0.0, clip.duration());
      for (int i = 0; i < 16; ++i) times.push_back(any(rng));
      std::vector<Transformd> exact(clip.num_joints());
      std::vector<std::vector<Transformd>> reference;
      for (const double t : times) {
        sample_reference(clip, t, exact);
        reference.push_back(exact);
      }
      for (const Isa isa : kIsas) {
        if (!isa_supported(isa)) continue;
        for (const Variant variant : kVariants) {
          if (!variant_supports(codec, variant)) continue;
          Context context(clip, variant, isa);
          std::vector<Transformf> pose(clip.num_joints());
          double max_angle = 0, max_vector = 0;
          for (size_t k = 0; k < times.size(); ++k) {
            sample(context, times[k], pose);
            for (size_t j = 0; j < pose.size(); ++j) {
              const Transformd& e = reference[k][j];
              max_angle = std::max(max_angle, angle_between(normalize(Quatd(pose[j].rotation)), e.rotation));
              for (int c = 0; c < 3; ++c) {
                max_vector = std::max(max_vector, std::fabs(pose[j].translation[c] - e.translation[c]) /
                                                      std::max(1.0, std::fabs(e.translation[c])));
                max_vector = std::max(max_vector, std::fabs(pose[j].scale[c] - e.scale[c]) /
                                                      std::max(1.0, std::fabs(e.scale[c])));
              }
            }
          }
          EXPECT_LE(max_angle, bound(variant))
              << path << " " << isa_name(isa) << " " << variant_name(variant);
          EXPECT_LE(max_vector, 1e-5) << path << " " << isa_name(isa) << " " << variant_name(variant);
        }
      }
    }
  }
  EXPECT_GT(clips, 10u);
}

}  // namespace
}  // namespace vela
