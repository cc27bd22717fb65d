// Instruction-set detection and dispatch: names round-trip, support is nested, and
// every ISA's kernel table has its width.
#include <gtest/gtest.h>

#include "simd/cpu_features.h"
#include "simd/dispatch.h"
#include "vela/error.h"
#include "vela/runtime.h"

namespace vela {
namespace {

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};

TEST(Dispatch, NamesRoundTrip) {
  for (const Isa isa : kIsas) EXPECT_EQ(parse_isa(isa_name(isa)), isa);
  try {
    parse_isa("neon");
    FAIL() << "accepted 'neon'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scalar|sse2|sse41|avx2|avx512"), std::string::npos) << e.what();
  }
}

TEST(Dispatch, SupportIsNestedAndTheBestIsTheWidest) {
  const simd::CpuFeatures& f = simd::cpu_features();
#if defined(__x86_64__)
  EXPECT_TRUE(f.sse2);  // part of x86-64
#endif
  EXPECT_TRUE(!f.avx512 || f.avx2_fma);
  EXPECT_TRUE(!f.avx2_fma || f.sse41);
  EXPECT_TRUE(!f.sse41 || f.sse2);
  EXPECT_TRUE(isa_supported(Isa::scalar));
  const Isa best = best_isa();
  EXPECT_TRUE(isa_supported(best));
  for (const Isa isa : kIsas) {
    if (isa_supported(isa)) {
      EXPECT_LE(isa_width(isa), isa_width(best)) << isa_name(isa);
    }
  }
}

TEST(Dispatch, EveryTableHasItsWidthAndEveryKernel) {
  for (const Isa isa : kIsas) {
    const simd::KernelTable& t = simd::kernels_for(isa);
    EXPECT_EQ(t.width, isa_width(isa)) << isa_name(isa);
    EXPECT_NE(t.find_stale, nullptr);
    for (size_t v = 0; v < simd::kNumVariants; ++v) {
      EXPECT_NE(t.soa[v], nullptr);
      EXPECT_NE(t.aos[v], nullptr);
    }
  }
}

}  // namespace
}  // namespace vela
