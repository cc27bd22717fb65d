// vela/quantize.h — precise quantization schemes and a bit stream.
//
// Every encoder has a decoder that the compressor and the runtime both call, so
// what is measured at compression time is exactly what plays back. Bounds are
// documented per scheme and proven by tests/test_quantize_*.cpp.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "vela/math.h"

namespace vela::quant {

// ---- fixed point ----------------------------------------------------------
// x in [0, 1] -> integer in [0, 2^bits - 1] (round to nearest); bits in [1, 32].
uint32_t encode_unorm(double x, int bits);
double decode_unorm(uint32_t code, int bits);
// x in [-1, 1] with bits in [2, 32], symmetric (0 is exact).
uint32_t encode_snorm(double x, int bits);
double decode_snorm(uint32_t code, int bits);

// Range reduction: a value in [min, min + extent] stored in `bits`.
struct Range {
  double min = 0;
  double extent = 0;  // 0: every value decodes to min
};
Range make_range(std::span<const double> values);
uint32_t encode_in_range(double value, const Range& range, int bits);
double decode_in_range(uint32_t code, const Range& range, int bits);

// ---- octahedral unit vectors (Narkowicz 2014) -------------------------------
struct OctCode {
  uint32_t u = 0, v = 0;  // each in [0, 2^bits - 1]
};
OctCode encode_octahedral(Vec3d unit, int bits);
// Tries the neighbouring codes and keeps the one that decodes nearest to `unit`.
OctCode encode_octahedral_precise(Vec3d unit, int bits);
Vec3d decode_octahedral(OctCode code, int bits);  // unit length

// ---- quaternions ------------------------------------------------------------
// Smallest three (Fiedler): 2 bits for the dropped component's index, then three
// components in [-1/√2, 1/√2] with `bits` each. Total 2 + 3·bits (bits ≤ 20).
uint64_t encode_smallest_three(Quatd q, int bits);
Quatd decode_smallest_three(uint64_t code, int bits);
// Plain four components in [-1, 1], `bits` each, renormalized on decode (bits ≤ 16).
uint64_t encode_quat_fixed4(Quatd q, int bits);
Quatd decode_quat_fixed4(uint64_t code, int bits);
// Exp-map: three components of log(q) in [-π, π], `bits` each (bits ≤ 21).
uint64_t encode_expmap3(Quatd q, int bits);
Quatd decode_expmap3(uint64_t code, int bits);
// Axis-angle: octahedral axis (`axis_bits` per component) + angle in [0, π]
// (`angle_bits`). Total 2·axis_bits + angle_bits.
uint64_t encode_axis_angle(Quatd q, int axis_bits, int angle_bits);
Quatd decode_axis_angle(uint64_t code, int axis_bits, int angle_bits);

// ---- bit stream (LSB first) ---------------------------------------------------
class BitWriter {
 public:
  void write(uint64_t value, int bits);  // bits in [0, 64]
  uint64_t bit_size() const { return bit_size_; }
  std::vector<uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
  uint64_t bit_size_ = 0;
};

// Reads never go past `bytes`: a read beyond the end throws vela::Error.
class BitReader {
 public:
  explicit BitReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  uint64_t read(uint64_t bit_offset, int bits) const;

 private:
  std::span<const uint8_t> bytes_;
};

}  // namespace vela::quant
