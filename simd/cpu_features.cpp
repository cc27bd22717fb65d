#include "simd/cpu_features.h"

#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace vela::simd {
namespace {

#if defined(__x86_64__) || defined(__i386__)

struct Registers {
  uint32_t eax = 0, ebx = 0, ecx = 0, edx = 0;
};

Registers cpuid(uint32_t leaf, uint32_t subleaf) {
  Registers r;
  if (!__get_cpuid_count(leaf, subleaf, &r.eax, &r.ebx, &r.ecx, &r.edx)) return {};
  return r;
}

// XCR0: which register state the OS saves on a context switch. Only valid when
// CPUID reports OSXSAVE. (Inline assembly: _xgetbv would need -mxsave here.)
uint64_t xcr0() {
  uint32_t lo = 0, hi = 0;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (uint64_t(hi) << 32) | lo;
}

bool bit(uint32_t reg, int n) { return (reg >> n) & 1u; }

CpuFeatures detect() {
  CpuFeatures f;
  const uint32_t max_leaf = cpuid(0, 0).eax;
  if (max_leaf < 1) return f;
  const Registers l1 = cpuid(1, 0);
  f.sse2 = bit(l1.edx, 26);
  f.sse41 = f.sse2 && bit(l1.ecx, 19);
  const bool osxsave = bit(l1.ecx, 27), avx = bit(l1.ecx, 28), fma = bit(l1.ecx, 12);
  if (!osxsave || !avx || max_leaf < 7) return f;
  const uint64_t xcr = xcr0();
  const bool ymm_state = (xcr & 0x6) == 0x6;    // XMM and YMM
  const bool zmm_state = (xcr & 0xe6) == 0xe6;  // + opmask, ZMM0-15 upper, ZMM16-31
  const Registers l7 = cpuid(7, 0);
  f.avx2_fma = ymm_state && fma && bit(l7.ebx, 5);
  const bool avx512 =
      bit(l7.ebx, 16) && bit(l7.ebx, 17) && bit(l7.ebx, 28) && bit(l7.ebx, 30) && bit(l7.ebx, 31);
  f.avx512 = f.avx2_fma && zmm_state && avx512;
  return f;
}

#else

CpuFeatures detect() { return {}; }

#endif

}  // namespace

const CpuFeatures& cpu_features() {
  static const CpuFeatures features = detect();
  return features;
}

}  // namespace vela::simd
