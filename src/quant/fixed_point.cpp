// Fixed point: unorm, snorm and range-reduced values, rounded to nearest.
//
// Bound (proven in tests/test_quantize_fixed_point.cpp): for x inside the range,
//   unorm:  |decode(encode(x)) - x| <= 1 / (2·(2^bits - 1))
//   snorm:  |decode(encode(x)) - x| <= 1 / (2·(2^(bits-1) - 1))   (0 and ±1 exact)
//   range:  |decode(encode(x)) - x| <= extent / (2·(2^bits - 1))  (+ a few ulps)
#include <algorithm>
#include <cmath>

#include "quant/checks.h"
#include "vela/quantize.h"

namespace vela::quant {

uint32_t encode_unorm(double x, int bits) {
  detail::check_bits("encode_unorm", bits, 1, 32);
  detail::check_finite("encode_unorm", x);
  const double scale = detail::max_code(bits);
  return uint32_t(std::round(std::clamp(x, 0.0, 1.0) * scale));
}

double decode_unorm(uint32_t code, int bits) {
  detail::check_bits("decode_unorm", bits, 1, 32);
  return detail::unorm_value(code, detail::max_code(bits));
}

// Symmetric: code = round(x·h) + h with h = 2^(bits-1) - 1, so 0 and ±1 are exact
// and the top code 2^bits - 1 is unused (it decodes to +1).
uint32_t encode_snorm(double x, int bits) {
  detail::check_bits("encode_snorm", bits, 2, 32);
  detail::check_finite("encode_snorm", x);
  const double half = detail::snorm_half_range(bits);
  return uint32_t(std::round(std::clamp(x, -1.0, 1.0) * half) + half);
}

double decode_snorm(uint32_t code, int bits) {
  detail::check_bits("decode_snorm", bits, 2, 32);
  return detail::snorm_value(code, detail::snorm_half_range(bits));
}

Range make_range(std::span<const double> values) {
  if (values.empty()) return {};
  double lo = values[0], hi = values[0];
  for (const double v : values) {
    detail::check_finite("make_range", v);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double extent = hi - lo;
  // hi - lo is rounded: nudge it up so that every value lies in [min, min + extent].
  while (lo + extent < hi) extent = std::nextafter(extent, INFINITY);
  if (!std::isfinite(extent)) throw Error("vela::quant::make_range: the values' extent overflows a double");
  return {lo, extent};
}

uint32_t encode_in_range(double value, const Range& range, int bits) {
  detail::check_finite("encode_in_range", value);
  if (!(range.extent > 0)) {
    detail::check_bits("encode_in_range", bits, 1, 32);
    return 0;
  }
  return encode_unorm((value - range.min) / range.extent, bits);
}

// (On every key of most tracks: decode_unorm's arithmetic inline, the bits checked once.)
double decode_in_range(uint32_t code, const Range& range, int bits) {
  detail::check_bits("decode_in_range", bits, 1, 32);
  if (!(range.extent > 0)) return range.min;
  return range.min + range.extent * detail::unorm_value(code, detail::max_code(bits));
}

}  // namespace vela::quant
