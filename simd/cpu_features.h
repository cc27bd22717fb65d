// simd/cpu_features.h — what this CPU and its operating system support, from CPUID
// and XGETBV directly (xsimd 8.1's detection misses the OS check and misreports AVX
// on some CPUs).
#pragma once

namespace vela::simd {

struct CpuFeatures {
  bool sse2 = false;
  bool sse41 = false;
  bool avx2_fma = false;  // AVX2 + FMA, and the OS saves YMM state
  bool avx512 = false;    // AVX-512 F, CD, BW, DQ, VL, and the OS saves ZMM and opmask state
};

// Detected once, then cached.
const CpuFeatures& cpu_features();

}  // namespace vela::simd
