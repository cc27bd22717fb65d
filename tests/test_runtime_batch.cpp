// sample_batch: a crowd of instances gives, for every thread count, exactly what
// sampling each instance alone gives.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "runtime_test_clips.h"
#include "vela/error.h"
#include "vela/runtime.h"

namespace vela {
namespace {

TEST(RuntimeBatch, IdenticalAcrossThreadCountsAndRuns) {
  const CompressedClip& a = testing::compressed_synthetic(Codec::velocity_chained);
  const CompressedClip& b = testing::compressed_synthetic(Codec::expmap);
  constexpr size_t kInstances = 23;
  std::vector<double> times(kInstances);
  for (size_t i = 0; i < kInstances; ++i) times[i] = 0.037 * double(i * 7 % kInstances);

  // Expected: each instance alone, with its own fresh context.
  std::vector<std::vector<Transformf>> expected(kInstances);
  for (size_t i = 0; i < kInstances; ++i) {
    const CompressedClip& clip = i % 2 ? b : a;
    Context c(clip, default_variant(clip.codec), best_isa());
    expected[i].resize(clip.num_joints());
    sample(c, times[i], expected[i]);
  }
  for (const unsigned threads : {1u, 2u, 4u, 3u}) {
    for (int run = 0; run < 2; ++run) {
      std::vector<Context> contexts;
      std::vector<std::vector<Transformf>> out(kInstances);
      for (size_t i = 0; i < kInstances; ++i) {
        const CompressedClip& clip = i % 2 ? b : a;
        contexts.emplace_back(clip, default_variant(clip.codec), best_isa());
        out[i].assign(clip.num_joints(), Transformf());
      }
      std::vector<Instance> crowd(kInstances);
      for (size_t i = 0; i < kInstances; ++i) crowd[i] = {&contexts[i], times[i], out[i]};
      sample_batch(crowd, threads);
      for (size_t i = 0; i < kInstances; ++i)
        ASSERT_EQ(std::memcmp(out[i].data(), expected[i].data(), out[i].size() * sizeof(Transformf)), 0)
            << "instance " << i << ", " << threads << " threads";
    }
  }
}

TEST(RuntimeBatch, RejectsBadInstancesBeforeSampling) {
  const CompressedClip& clip = testing::compressed_synthetic(Codec::velocity);
  Context c(clip, Variant::slerp180_poly7, Isa::scalar);
  std::vector<Transformf> small(clip.num_joints() - 1);
  std::vector<Instance> crowd = {{&c, 0.0, small}};
  EXPECT_THROW(sample_batch(crowd, 2), Error);
  crowd = {{nullptr, 0.0, {}}};
  EXPECT_THROW(sample_batch(crowd, 2), Error);
}

}  // namespace
}  // namespace vela
