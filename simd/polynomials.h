// simd/polynomials.h — minimax coefficients of the kernels' sine, sinc and cosine
// polynomials, and of the optimized-nlerp correction (fitted offline, Remez plus a
// direct search on the angle error; simd/README.md gives the measured bounds).
#pragma once

// (Namespace-scope constexpr: internal linkage, so each ISA object has its own copy and
// no shared symbol — see README, "One ISA's code stays in its own object".)
namespace vela::simd::poly {

// sin(x) ≈ x·(s1 + x²(s3 + x²·s5)) on [0, π/2]. The slerp180 kernels use the ratio
// sin(h) : sin(π/2 − h), so these minimise the *angle* error of that ratio (1.4e-5
// rad on the rotation); a common scale centres the quaternion's length on 1 (±1.3e-4).
constexpr float kSin5[3] = {9.9986375935e-01f, -1.6598608541e-01f, 7.6202112998e-03f};
// Degree 7: angle error 2.8e-7 rad, length within ±4.8e-6.
constexpr float kSin7[4] = {1.0000015150e+00f, -1.6665254484e-01f, 8.3106031927e-03f, -1.8517343573e-04f};

// sin(a)/a ≈ Σ c_k a^(2k) and cos(a) ≈ Σ c_k a^(2k) on [0, π/2], absolute minimax
// (4.3e-9 and 4.7e-8). The exp-map kernel evaluates them at a = |v|/4 and doubles
// the angle twice, so it is valid for |v| ≤ 2π.
constexpr float kSinc8[5] = {9.9999999573e-01f, -1.6666657992e-01f, 8.3330510635e-03f, -1.9809075292e-04f,
                             2.6052249175e-06f};
constexpr float kCos8[5] = {9.9999995347e-01f, -4.9999905347e-01f, 4.1663584693e-02f, -1.3853704309e-03f,
                            2.3153931665e-05f};

// The exp-map kernel evaluates those two in |v|² = 16a² (one multiply fewer on its
// dependent chain), the sinc's halved: coefficient k scaled by 16^−k (and ½), so that
// the results are those in a², halved, bit for bit (scaling by a power of two is exact).
template <unsigned N>
struct Coefficients {
  float c[N];
};
template <unsigned N>
constexpr Coefficients<N> scaled_for_theta2(const float (&c)[N], float scale) {
  Coefficients<N> out{};
  for (unsigned k = 0; k < N; ++k, scale /= 16.0f) out.c[k] = c[k] * scale;
  return out;
}
constexpr Coefficients<5> kHalfSinc8InTheta2 = scaled_for_theta2(kSinc8, 0.5f);
constexpr Coefficients<5> kCos8InTheta2 = scaled_for_theta2(kCos8, 1.0f);

// Optimized nlerp between q and e (90° apart in 4D): the blend weight
// t' = t + t(t − ½)(t − 1)·k(s), s = (t − ½)², k(s) = Σ c_k s^k. Kapoulkine's
// constants at dot = 0 (k = 0.848013 + 1.0904 s) give 7.8e-4 rad; this cubic in s
// gives 8e-6 rad on the rotation.
constexpr float kOnlerp[4] = {8.5835500111e-01f, 8.5603222720e-01f, 7.3346677753e-01f, 1.4934711222e+00f};

constexpr float kHalfPi = 1.57079632679489661923f;
constexpr float kTwoOverPi = 0.63661977236758134308f;

}  // namespace vela::simd::poly
