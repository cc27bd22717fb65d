// simd/ops_scalar.h — the kernels' operations on plain floats: the scalar ISA
// (one joint per step). Included only by kernels_scalar.cpp.
#pragma once

#ifndef VELA_KERNEL_TU
#error "simd/ops_scalar.h is for the per-ISA kernel translation units only"
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace vela::simd {

struct ScalarOps {
  using F = float;
  using I = int32_t;
  static constexpr size_t width = 1;

  static F load(const float* p) { return *p; }
  static I load_int(const int32_t* p) { return *p; }
  static I max_int(I a, I b) { return a < b ? b : a; }
  static I min_int(I a, I b) { return b < a ? b : a; }
  template <bool kLargest>
  static int32_t reduce(I v) {
    return v;
  }
  static void store(float* p, F v) { *p = v; }
  static void store_aligned(float* p, F v) { *p = v; }
  // (Blocks of one joint are never partial.)
  static void store_first(float* p, F v, size_t n) {
    if (n > 0) *p = v;
  }
  static F splat(float v) { return v; }

  using D = double;
  static constexpr size_t double_width = 1;
  static D load_double(const double* p) { return *p; }
  static void store_double(double* p, D v) { *p = v; }
  static D splat_double(double v) { return v; }
  static D sqrt_double(D x) { return std::sqrt(x); }
  static D abs_double(D x) { return std::fabs(x); }
  static D select_positive(D x, D if_positive, D otherwise) { return x > 0.0 ? if_positive : otherwise; }
  static D quotient(D x, D y, D /*inverse*/) { return x / y; }
  static D select_less_double(D x, D y, D if_less, D otherwise) { return x < y ? if_less : otherwise; }
  static bool any_less_double(D x, D y) { return x < y; }
  static D select_equal_double(D x, double value, D if_equal, D otherwise) {
    return x == value ? if_equal : otherwise;
  }
  static void store_as_float(float* p, D v) { *p = float(v); }
  template <size_t N>
  static void unpack_fields(const uint64_t* code, uint64_t first, const uint64_t* const (&width)[N],
                            D (&out)[N]) {
    for (size_t k = 0; k < N; ++k) {
      out[k] = D((*code >> first) & ((uint64_t(1) << *width[k]) - 1));
      first += *width[k];
    }
  }
  static D low_field(const uint64_t* code, int bits) { return D(*code & ((uint64_t(1) << bits) - 1)); }
  static F fma(F a, F b, F c) { return a * b + c; }
  static F sqrt(F x) { return std::sqrt(x); }
  static F max(F a, F b) { return a > b ? a : b; }
  static F select_less(F x, float limit, F if_less, F otherwise) { return x < limit ? if_less : otherwise; }
  static void sincos(F x, F& s, F& c) {
    s = std::sin(x);
    c = std::cos(x);
  }
  static F frame_u(const int32_t* frame0, int32_t frame, F frac) { return float(frame - *frame0) + frac; }
  static uint32_t stale_mask(const int32_t* frame0, const int32_t* frame1, int32_t frame) {
    return frame < *frame0 || frame >= *frame1 ? 1u : 0u;
  }
  static void store_transforms(float* out, const F (&v)[10], size_t lanes) {
    if (lanes > 0)
      for (int k = 0; k < 10; ++k) out[k] = v[k];
  }
};

}  // namespace vela::simd
