// Internal: where the batched kernels' results go. For each kind of lanes (simd::KeyframeKeys,
// VelocityKeys, VectorKeys, ChainCrossings: simd/kernels.h), the one list of the streams of
// a RotationStore or VectorStore its results are written to: a lane's results into one lane
// of the streams (write), a whole batch's into consecutive lanes as vectors (write_run), and
// which streams those are (streams_written).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <tuple>
#include <type_traits>
#include <vector>

#include "runtime/context_state.h"
#include "runtime/segment_table_rows.h"
#include "simd/kernels.h"

namespace vela::runtime {

// Each stream of `out` a batch's results go to, with the lanes' array it takes, as
// copy(stream, lanes' array), as write_rotation, write_vector and write_chained_rotation
// write them (the keyframe codec's rate comes from the frames: key_batch.cpp's
// write_keyframe_rate). The one list of them: write(), write_run() and streams_written()
// follow it.
template <class Lanes, class Copy>
void for_each_pose_output(const Lanes& lanes, RotationStore& out, Copy copy) {
  for (int c = 0; c < 4; ++c) {
    copy(out.a[c], lanes.a[c]);
    copy(out.b[c], lanes.b[c]);
  }
}
template <class Copy>
void for_each_output(const simd::KeyframeKeys& lanes, RotationStore& out, Copy copy) {
  for_each_pose_output(lanes, out, copy);
}
template <class Lanes, class Copy>
void for_each_velocity_output(const Lanes& lanes, RotationStore& out, Copy copy) {
  for_each_pose_output(lanes, out, copy);
  for (int c = 0; c < 3; ++c) copy(out.c[c], lanes.c[c]);
  copy(out.rate, lanes.rate);
}
template <class Copy>
void for_each_output(const simd::VelocityKeys& lanes, RotationStore& out, Copy copy) {
  for_each_velocity_output(lanes, out, copy);
}
template <class Copy>
void for_each_output(const simd::ChainCrossings& lanes, RotationStore& out, Copy copy) {
  for_each_velocity_output(lanes, out, copy);
}
template <class Copy>
void for_each_output(const simd::VectorKeys& lanes, RotationStore& out, Copy copy) {  // expmap
  for (int c = 0; c < 3; ++c) {
    copy(out.c[c], lanes.v0[c]);
    copy(out.d[c], lanes.delta[c]);
  }
}
template <class Copy>
void for_each_output(const simd::VectorKeys& lanes, VectorStore& out, Copy copy) {
  for (int c = 0; c < 3; ++c) {
    copy(out.value[c], lanes.v0[c]);
    copy(out.velocity[c], lanes.delta[c]);
  }
}

// Lane l's results into joint j's lane of `out`.
template <class Lanes, class Store>
void write(const Lanes& lanes, size_t l, size_t j, Store& out) {
  for_each_output(lanes, out, [&](float* to, const float* from) { to[j] = from[l]; });
}

// A batch's results, lanes [0, kKeyLanes) of `lanes`, into lanes [at, at + kKeyLanes)
// of `out` as whole vectors (a run's lanes past its count are computed and ignored:
// runtime/ahead_steps.h).
static_assert(simd::ChainCrossings::kLanes == simd::kKeyLanes);
template <class Lanes, class Store>
void write_run(const Lanes& lanes, size_t at, Store& out) {
  for_each_output(lanes, out, [&](float* to, const float* from) {
    std::memcpy(to + at, from, simd::kKeyLanes * sizeof(float));
  });
}

// The lane_streams() indices for_each_output writes for Lanes, and the keyframe rate's.
template <class Store, class Lanes>
std::vector<uint8_t> streams_written(const Lanes& lanes) {
  Store store{};
  const auto slots = lane_stream_slots(store);
  std::array<float, std::tuple_size_v<std::remove_const_t<decltype(slots)>>>
      marks{};  // (stream k at marks[k])
  for (size_t k = 0; k < slots.size(); ++k) *slots[k] = &marks[k];
  std::vector<uint8_t> streams;
  for_each_output(lanes, store,
                  [&](float* to, const float*) { streams.push_back(uint8_t(to - marks.data())); });
  if constexpr (std::is_same_v<Lanes, simd::KeyframeKeys>) streams.push_back(kSlotRate);
  return streams;
}

}  // namespace vela::runtime
