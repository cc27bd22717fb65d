// The expmap codec's constants that its scalar decoder (codec/expmap_codec.cpp) and
// the batched key lanes (simd/key_lanes_impl.h) share: a rotation vector v and
// v − 2π·v̂ are the same rotation, and a segment interpolates between the
// representatives of its two keys that lie nearest each other.
#pragma once

namespace vela::codec {

inline constexpr double kExpmapTwoPi = 6.28318530717958647692;
// A vector this short or shorter has no other representative used.
inline constexpr double kExpmapShortest = 1e-9;

}  // namespace vela::codec
