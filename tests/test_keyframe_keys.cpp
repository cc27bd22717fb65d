// The batched keyframe keys (simd::KeyframeKeys) of every supported ISA against the
// scalar decoder, bit for bit: every code of every field width (a sample of the
// widest), and the exact-quotient step the FMA ISAs use for every field's division.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "simd/dispatch.h"
#include "simd/kernels.h"
#include "vela/math.h"
#include "vela/quantize.h"
#include "vela/runtime.h"

namespace vela {
namespace {

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};
constexpr size_t kLanes = simd::KeyframeKeys::kLanes;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

double half_range(int bits) { return double((uint64_t(1) << (bits - 1)) - 1); }

// A smallest-three code: the dropped index, then three fields of `bits`.
uint64_t code_of(uint32_t dropped, const uint32_t (&fields)[3], int bits) {
  uint64_t code = dropped;
  for (int k = 0; k < 3; ++k) code |= uint64_t(fields[k]) << (2 + k * bits);
  return code;
}

// The field values a width's test covers: every code up to 14 bits, else the edges
// and 6000 random codes.
std::vector<uint32_t> field_codes(int bits, std::mt19937& rng) {
  const uint32_t count = uint32_t(1) << bits;
  std::vector<uint32_t> codes;
  if (bits <= 14) {
    for (uint32_t c = 0; c < count; ++c) codes.push_back(c);
    return codes;
  }
  const uint32_t half = uint32_t(half_range(bits));
  for (const uint32_t c : {0u, 1u, half - 1, half, half + 1, 2 * half, count - 1}) codes.push_back(c);
  for (int i = 0; i < 6000; ++i) codes.push_back(uint32_t(rng()) & (count - 1));
  return codes;
}

// Decodes lanes of `codes` pairs with `kernels` and checks each against
// decode_smallest_three + align_to; returns the number of lanes that differ.
size_t mismatches_of(const simd::KernelTable& kernels, const char* what, simd::KeyframeKeys& lanes,
                     const std::vector<uint64_t>& first, const std::vector<uint64_t>& last, int bits) {
  size_t mismatches = 0;
  const uint64_t mask = (uint64_t(1) << bits) - 1;
  for (size_t begin = 0; begin < first.size(); begin += kLanes) {
    lanes.count = std::min(kLanes, first.size() - begin);
    for (size_t l = 0; l < lanes.count; ++l) {
      const uint64_t codes[2] = {first[begin + l], last[begin + l]};
      for (int which = 0; which < 2; ++which) {
        lanes.dropped[which][l] = double(codes[which] & 3);
        for (int k = 0; k < 3; ++k) lanes.kept[which][k][l] = double((codes[which] >> (2 + k * bits)) & mask);
      }
      lanes.half[l] = half_range(bits);
      lanes.inverse_half[l] = 1.0 / half_range(bits);
    }
    kernels.decode_keyframe_keys(lanes);
    for (size_t l = 0; l < lanes.count; ++l) {
      const Quatd q0 = quant::decode_smallest_three(first[begin + l], bits);
      const Quatd q1 = align_to(quant::decode_smallest_three(last[begin + l], bits), q0);
      bool same = true;
      for (int c = 0; c < 4; ++c)
        same = same && same_bits(lanes.a[c][l], float(q0[c])) && same_bits(lanes.b[c][l], float(q1[c]));
      if (!same && mismatches++ < 3) {
        std::string got, want;
        for (int c = 0; c < 4; ++c) {
          got += std::to_string(lanes.a[c][l]) + " ";
          want += std::to_string(float(q0[c])) + " ";
        }
        for (int c = 0; c < 4; ++c) {
          got += " " + std::to_string(lanes.b[c][l]);
          want += " " + std::to_string(float(q1[c]));
        }
        ADD_FAILURE() << what << ", " << bits << " bits, codes " << first[begin + l] << ", "
                      << last[begin + l] << ": a b " << got << " vs " << want;
      }
    }
  }
  return mismatches;
}

TEST(KeyframeKeys, EveryIsaDecodesEveryFieldAsTheScalarDecoder) {
  int isas = 0;
  auto lanes = std::make_unique<simd::KeyframeKeys>();
  std::memset(lanes.get(), 0, sizeof *lanes);  // (lanes past a count are computed: finite)
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    ++isas;
    const simd::KernelTable& kernels = simd::kernels_for(isa);
    ASSERT_NE(kernels.decode_keyframe_keys, nullptr) << isa_name(isa);
    std::mt19937 rng(23);
    size_t mismatches = 0, lanes_checked = 0;
    for (int bits = 2; bits <= 20; ++bits) {
      // Each covered code in each field position, the others and the dropped index
      // random (so every placement of the rebuilt component is taken).
      std::vector<uint64_t> first, last;
      const uint32_t mask = (uint32_t(1) << bits) - 1;
      for (const uint32_t code : field_codes(bits, rng)) {
        uint32_t fields[3] = {uint32_t(rng()) & mask, uint32_t(rng()) & mask, uint32_t(rng()) & mask},
                 others[3];
        fields[code % 3] = code;
        for (uint32_t& f : others) f = uint32_t(rng()) & mask;
        others[(code + 1) % 3] = code;
        first.push_back(code_of(uint32_t(rng()) & 3, fields, bits));
        last.push_back(code_of(uint32_t(rng()) & 3, others, bits));
      }
      mismatches += mismatches_of(kernels, isa_name(isa), *lanes, first, last, bits);
      lanes_checked += first.size();
    }
    EXPECT_EQ(mismatches, 0u) << isa_name(isa) << " (" << lanes_checked << " lanes)";
  }
  EXPECT_GE(isas, 1);
}

// The FMA ISAs divide a field by its half range as q = x·inverse corrected by one
// residual step (Markstein): the correctly rounded quotient for every field value of
// every width, as the division gives it.
TEST(KeyframeKeys, TheResidualStepRoundsEveryFieldQuotientAsADivision) {
  size_t mismatches = 0, checked = 0;
  for (int bits = 2; bits <= 20; ++bits) {
    const double half = half_range(bits), inverse = 1.0 / half;
    for (double x = -half; x <= half; x += 1.0) {
      const double q = x * inverse;
      const double corrected = std::fma(std::fma(-q, half, x), inverse, q);
      ++checked;
      if (!same_bits(corrected, x / half) && mismatches++ < 3)
        ADD_FAILURE() << bits << " bits, x = " << x << ": " << corrected << " vs " << x / half;
    }
  }
  EXPECT_EQ(mismatches, 0u) << checked << " quotients";
  EXPECT_GT(checked, size_t(1) << 20);
}

}  // namespace
}  // namespace vela
