// Bit allocation: narrow each animated track's fields one bit at a time, round
// robin over tracks (so no track takes the whole error budget first), keeping a
// narrowing only if the whole clip stays within the target. A track is
// re-encoded for every trial, since its fits depend on its decoded values.
#include <algorithm>
#include <vector>

#include "codec/compressor.h"

namespace vela::codec {

void Compressor::allocate_bits(double target) {
  poses_.refresh();
  if (poses_.max_error() > target) return;
  struct Field {
    TrackType type;
    uint32_t joint;
    int index;
  };
  std::vector<Field> open;
  for (size_t t = 0; t < 3; ++t) {
    const FieldBits lowest = min_bits(TrackType(t)), highest = max_bits(TrackType(t));
    for (uint32_t j = 0; j < num_joints(); ++j) {
      if (plan(TrackType(t), j).kind != TrackKind::animated) continue;
      for (int i = 0; i < 3; ++i)
        if (highest.b[i] > 0 && plan(TrackType(t), j).bits.b[i] > lowest.b[i])
          open.push_back({TrackType(t), j, i});
    }
  }
  // Coarse steps first (fewer trials), then single bits; every field is tried
  // again at each smaller step.
  for (const int step : {4, 2, 1}) {
    std::vector<Field> active = open;
    while (!active.empty()) {
      std::vector<Field> next;
      for (const Field& f : active) {
        TrackPlan& p = plan(f.type, f.joint);
        const int before = p.bits.b[f.index];
        if (before - step < min_bits(f.type).b[f.index]) continue;
        p.bits.b[f.index] = uint8_t(before - step);
        update(f.type, f.joint);
        poses_.refresh();
        if (poses_.max_error() <= target) {
          next.push_back(f);
          continue;
        }
        p.bits.b[f.index] = uint8_t(before);
        update(f.type, f.joint);
        poses_.refresh();
      }
      active = std::move(next);
    }
  }
}

}  // namespace vela::codec
