#include "runtime/keyframe_keys.h"

#include <algorithm>
#include <array>

#include "quant/checks.h"
#include "runtime/lane_writers.h"

namespace vela::runtime {
namespace {

// 1 / snorm_half_range(bits) rounded to nearest, for bits 2-20 (computed by the compiler).
constexpr std::array<double, 21> kInverseHalfRange = [] {
  std::array<double, 21> inverse{};
  for (int bits = 2; bits < 21; ++bits) inverse[size_t(bits)] = 1.0 / double((uint64_t(1) << (bits - 1)) - 1);
  return inverse;
}();

}  // namespace

void KeyframeKeyBatch::add(const codec::TrackView& view, uint32_t key, size_t joint,
                           RotationSegment& segment) {
  // As codec::decode_keyframe_key reads them.
  const int bits = view.header.bits[0];
  quant::detail::check_bits("decode_smallest_three", bits, 2, 20);
  const quant::BitReader in = view.reader();
  const uint64_t offset = view.header.bit_offset + uint64_t(key) * view.header.key_bits;
  Pending p;
  p.codes[0] = in.read(offset, 2 + 3 * bits);
  p.codes[1] = in.read(offset + view.header.key_bits, 2 + 3 * bits);
  p.bits = bits;
  p.key = key;
  p.frame0 = view.frames[key];
  p.frame1 = view.frames[key + 1];
  p.joint = joint;
  p.segment = &segment;
  pending_.push_back(p);
}

// Lane l's inputs: the fields of both codes as the smallest-three layout orders them
// (LSB first: the dropped index, then the kept components in index order).
void KeyframeKeyBatch::stage(simd::KeyframeKeys& lanes, size_t l, const Pending& p) {
  const uint64_t mask = (uint64_t(1) << p.bits) - 1;
  for (int which = 0; which < 2; ++which) {
    const uint64_t code = p.codes[which];
    lanes.dropped[which][l] = double(code & 3);
    for (int k = 0; k < 3; ++k) lanes.kept[which][k][l] = double(uint32_t((code >> (2 + k * p.bits)) & mask));
  }
  lanes.half[l] = quant::detail::snorm_half_range(p.bits);
  lanes.inverse_half[l] = kInverseHalfRange[size_t(p.bits)];
}

void KeyframeKeyBatch::flush(const simd::KernelTable& kernels, RotationStore& out) {
  // One per thread, hot in cache whichever Context runs (lanes past `count` hold
  // what an earlier batch left, or zeros: computed and ignored).
  static thread_local simd::KeyframeKeys lanes{};
  constexpr size_t kLanes = simd::KeyframeKeys::kLanes;
  for (size_t begin = 0; begin < pending_.size(); begin += kLanes) {
    lanes.count = std::min(kLanes, pending_.size() - begin);
    for (size_t l = 0; l < lanes.count; ++l) stage(lanes, l, pending_[begin + l]);
    kernels.decode_keyframe_keys(lanes);
    for (size_t l = 0; l < lanes.count; ++l) {
      const Pending& p = pending_[begin + l];
      for (int c = 0; c < 4; ++c) {
        out.a[c][p.joint] = lanes.a[c][l];
        out.b[c][p.joint] = lanes.b[c][l];
      }
      // write_rotation's rate (a validated clip's frames are below 2^24: frame1 is
      // never kForever here).
      out.rate[p.joint] = keyframe_rate(p.frame0, p.frame1);
      out.frame0[p.joint] = stream_frame(p.frame0);
      out.frame1[p.joint] = stream_frame(p.frame1);
      p.segment->key = p.key;
      p.segment->frame0 = p.frame0;
      p.segment->frame1 = p.frame1;
    }
  }
  pending_.clear();
}

}  // namespace vela::runtime
