// Argument checks shared by the quantization schemes: a bad bit count or a
// non-finite input is a caller's bug, reported as vela::Error naming the function.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "vela/error.h"
#include "vela/math.h"

namespace vela::quant::detail {

[[noreturn]] [[gnu::noinline, gnu::cold]] inline void fail_bits(const char* function, int bits, int min_bits,
                                                                int max_bits) {
  throw Error(std::string("vela::quant::") + function + ": bits = " + std::to_string(bits) + " is outside [" +
              std::to_string(min_bits) + ", " + std::to_string(max_bits) + "]");
}

// (The check sits on every decode of a key: its failure path is kept out of line.)
inline void check_bits(const char* function, int bits, int min_bits, int max_bits) {
  if (bits < min_bits || bits > max_bits) [[unlikely]]
    fail_bits(function, bits, min_bits, max_bits);
}

inline void check_finite(const char* function, double x) {
  if (!std::isfinite(x)) throw Error(std::string("vela::quant::") + function + ": input is not finite");
}

// 2^bits - 1 as a double, exact for bits <= 53.
inline double max_code(int bits) { return double((uint64_t(1) << bits) - 1); }

// The largest code of the symmetric snorm mapping: codes 0 .. 2·half_range, centre = half_range.
inline double snorm_half_range(int bits) { return double((uint64_t(1) << (bits - 1)) - 1); }

// decode_unorm's and decode_snorm's values of `code` for scale = max_code(bits) and
// half = snorm_half_range(bits), without the bits check (inline for the key decoders,
// which check their bits once a key).
inline double unorm_value(uint32_t code, double scale) { return std::min(double(code), scale) / scale; }
inline double snorm_value(uint32_t code, double half) { return std::min(double(code) - half, half) / half; }

}  // namespace vela::quant::detail

namespace vela::quant::detail {

// Packs fields into one 64-bit code, the first field in the lowest bits.
class FieldPacker {
 public:
  void put(uint64_t value, int bits) {
    code_ |= value << shift_;
    shift_ += bits;
  }
  uint64_t code() const { return code_; }

 private:
  uint64_t code_ = 0;
  int shift_ = 0;
};

class FieldUnpacker {
 public:
  explicit FieldUnpacker(uint64_t code) : code_(code) {}
  uint32_t take(int bits) {
    const uint64_t value = (code_ >> shift_) & ((uint64_t(1) << bits) - 1);
    shift_ += bits;
    return uint32_t(value);
  }

 private:
  uint64_t code_;
  int shift_ = 0;
};

inline void check_quat(const char* function, Quatd q) {
  if (!is_finite(q) || !(dot(q, q) > 0))
    throw Error(std::string("vela::quant::") + function + ": the quaternion is not finite and non-zero");
}

}  // namespace vela::quant::detail
