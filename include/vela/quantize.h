// vela/quantize.h — precise quantization schemes and a bit stream.
//
// Every encoder has a decoder that the compressor and the runtime both call, so
// what is measured at compression time is exactly what plays back. Bounds are
// documented per scheme (docs/quantization.md derives them) and checked by
// tests/test_quantize_*.cpp. h below is 2^(bits-1) - 1. Bad bit counts and
// non-finite inputs throw vela::Error; inputs outside a range are clamped.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "vela/math.h"

namespace vela::quant {

// ---- fixed point ----------------------------------------------------------
// x in [0, 1] -> integer in [0, 2^bits - 1] (round to nearest); bits in [1, 32].
// |decode(encode(x)) - x| <= 1 / (2·(2^bits - 1)).
uint32_t encode_unorm(double x, int bits);
double decode_unorm(uint32_t code, int bits);
// x in [-1, 1] with bits in [2, 32], symmetric (0 is exact): code = round(x·h) + h,
// the top code is unused. |decode(encode(x)) - x| <= 1 / (2h).
uint32_t encode_snorm(double x, int bits);
double decode_snorm(uint32_t code, int bits);

// Range reduction: a value in [min, min + extent] stored in `bits`;
// |decode(encode(x)) - x| <= extent / (2·(2^bits - 1)) plus a few ulps.
// make_range guarantees every value lies in [min, min + extent].
struct Range {
  double min = 0;
  double extent = 0;  // 0: every value decodes to min
};
Range make_range(std::span<const double> values);
uint32_t encode_in_range(double value, const Range& range, int bits);
double decode_in_range(uint32_t code, const Range& range, int bits);

// ---- octahedral unit vectors (Narkowicz 2014) -------------------------------
// bits in [4, 24] per coordinate, symmetric mapping (codes 0..2h), so the six
// axis directions are exact. Angular error: plain <= 3/(√2·h), precise <= √2/h.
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
// Rotation error <= √6/h (first order). Decoded unit to rounding (normalized only
// when the kept squares sum past 1: some 2-bit codes, codes no encoder wrote).
uint64_t encode_smallest_three(Quatd q, int bits);
Quatd decode_smallest_three(uint64_t code, int bits);
// Same code layout and decoder; tries the 3x3x3 neighbouring codes and keeps the
// one that decodes nearest to q (for compression, not playback). Rotation error
// <= 1.45/h (measured 1.33-1.37/h; plain rounding reaches 2.14-2.23/h).
uint64_t encode_smallest_three_precise(Quatd q, int bits);
// Plain four components in [-1, 1], `bits` each, renormalized on decode (bits ≤ 16).
// Rotation error <= 2·asin(1/h).
uint64_t encode_quat_fixed4(Quatd q, int bits);
Quatd decode_quat_fixed4(uint64_t code, int bits);
// Exp-map: three components of log(q) in [-π, π], `bits` each (bits ≤ 21).
// Rotation error <= √3·π/(2h).
uint64_t encode_expmap3(Quatd q, int bits);
Quatd decode_expmap3(uint64_t code, int bits);
// Axis-angle: octahedral axis (`axis_bits` per component) + angle in [0, π]
// (`angle_bits`). Total 2·axis_bits + angle_bits <= 64, axis_bits in [4, 24].
// Rotation error <= π/(2·(2^angle_bits - 1)) + 2·√2/h_axis (first order).
uint64_t encode_axis_angle(Quatd q, int axis_bits, int angle_bits);
Quatd decode_axis_angle(uint64_t code, int axis_bits, int angle_bits);

// ---- bit stream (LSB first) ---------------------------------------------------
class BitWriter {
 public:
  void write(uint64_t value, int bits);  // bits in [0, 64]
  uint64_t bit_size() const { return bit_size_; }
  std::vector<uint8_t>& bytes() { return bytes_; }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
  uint64_t bit_size_ = 0;
};

// Reads never go past `bytes`: a read beyond the end throws vela::Error.
// read() is inline because the runtime calls it whenever playback crosses a key:
// one bounds check, one unaligned 64-bit load when 8 bytes remain.
class BitReader {
 public:
  explicit BitReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  uint64_t read(uint64_t bit_offset, int bits) const;
  // The `bits` at bit_offset in the low bits, the bits above them unspecified (for a
  // caller that masks each field of a packed read anyway): up to 56 bits, one
  // unaligned load where 8 bytes remain; otherwise read() (which throws as it does).
  uint64_t read_unmasked(uint64_t bit_offset, int bits) const;

 private:
  [[noreturn]] void fail_read(uint64_t bit_offset, int bits) const;  // throws vela::Error
  uint64_t read_tail(uint64_t first_byte, int shift) const;          // fewer than 8 bytes left

  std::span<const uint8_t> bytes_;
};

inline uint64_t BitReader::read(uint64_t bit_offset, int bits) const {
  const uint64_t size_bits = uint64_t(bytes_.size()) * 8;
  if (bits < 0 || bits > 64 || bit_offset > size_bits || uint64_t(bits) > size_bits - bit_offset) [[unlikely]]
    fail_read(bit_offset, bits);
  if (bits == 0) return 0;
  const uint64_t first = bit_offset >> 3;
  const int shift = int(bit_offset & 7);
  uint64_t value;
  if (bytes_.size() - first >= 8) [[likely]] {
    const uint8_t* p = bytes_.data() + first;
    std::memcpy(&value, p, sizeof value);
    if constexpr (std::endian::native == std::endian::big) value = __builtin_bswap64(value);
    value >>= shift;
    // A value straddling the 64-bit word takes up to 7 bits from the next byte,
    // which the bounds check above proved to exist.
    if (bits > 64 - shift) value |= uint64_t(p[8]) << (64 - shift);
  } else {
    value = read_tail(first, shift);
  }
  return bits == 64 ? value : value & ((uint64_t(1) << bits) - 1);
}

inline uint64_t BitReader::read_unmasked(uint64_t bit_offset, int bits) const {
  const uint64_t first = bit_offset >> 3;
  // (bits + the shift ≤ 63: the 8 bytes at `first` hold them all.)
  if (bits >= 0 && bits <= 56 && first < bytes_.size() && bytes_.size() - first >= 8) [[likely]] {
    uint64_t value;
    std::memcpy(&value, bytes_.data() + first, sizeof value);
    if constexpr (std::endian::native == std::endian::big) value = __builtin_bswap64(value);
    return value >> (bit_offset & 7);
  }
  return read(bit_offset, bits);
}

}  // namespace vela::quant
