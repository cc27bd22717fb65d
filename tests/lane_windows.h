// Shared by the tests of a Context's frame steps (SegmentTable, keys decoded ahead):
// whether a context's windows of fresh frames are what another's lanes say.
#pragma once

#include <tuple>

#include "runtime/context_state.h"
#include "simd/kernels.h"

namespace vela::testing {

// Each channel's window of fresh frames in `x` is what the lanes of `y` (a context at the
// same time whose frames are the segments': one that searched every lane) say (simd
// frame_window): no wider (a stale lane would be played), no narrower (a refresh would
// search for nothing).
inline bool windows_match_lanes(const Context::State& x, const Context::State& y) {
  bool all = true;
  for (const auto& [fresh, frame0, frame1] :
       {std::tuple{x.fresh_rotation, y.rotation.frame0, y.rotation.frame1},
        std::tuple{x.fresh_translation, y.translation.frame0, y.translation.frame1},
        std::tuple{x.fresh_scale, y.scale.frame0, y.scale.frame1}}) {
    const simd::FrameWindow w = y.kernels->frame_window(frame0, frame1, y.padded);
    all = all && fresh.from == w.from && fresh.until == w.until;
  }
  return all;
}

}  // namespace vela::testing
