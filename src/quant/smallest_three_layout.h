// The smallest-three layout's one constant, shared by its scalar decoder
// (quant/smallest_three.cpp) and the batched key lanes (simd/key_lanes_impl.h).
#pragma once

namespace vela::quant {

// The kept components lie in [-1/√2, 1/√2]: two above it would make |q| > 1.
inline constexpr double kSmallestThreeLimit = 0.70710678118654752440;

}  // namespace vela::quant
