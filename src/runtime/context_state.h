// Context::State: one instance's cached segment constants, in one aligned pool of
// structure-of-arrays streams that the kernels read directly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "runtime/frame_position.h"
#include "runtime/segment_fetch.h"
#include "simd/kernels.h"
#include "vela/runtime.h"
#include "vela/segment.h"
#include "vela/segment_table.h"

namespace vela {

namespace runtime {
class ChainCrossingBatch;
template <class Segment>
class KeyBatch;
template <class Segment>
class AheadSteps;

// 64-byte aligned bytes, freed with the matching aligned delete.
struct AlignedDelete {
  void operator()(std::byte* p) const;
};
using AlignedBytes = std::unique_ptr<std::byte[], AlignedDelete>;
AlignedBytes allocate_aligned(size_t bytes);

// A frame as the frame0/frame1 streams hold it: past int32 (kForever) is "never".
inline constexpr int32_t kNeverFrame = std::numeric_limits<int32_t>::max();
inline int32_t stream_frame(uint32_t frame) {
  return frame >= uint32_t(kNeverFrame) ? kNeverFrame : int32_t(frame);
}

// Writable views of one track kind's streams (the kernels get const views). A
// SegmentTable context's frame1 may be behind (step_row, runtime/context.cpp), and a
// decoding context's while it steps from segments decoded ahead (runtime/ahead_steps.h,
// which writes it back before any search): only a refresh's find_stale and frame_window
// may read it.
struct RotationStore {
  float* a[4];
  float* b[4];
  float* c[3];
  float* d[3];
  float* rate;
  int32_t* frame0;
  int32_t* frame1;
};
struct VectorStore {
  float* value[3];
  float* velocity[3];
  int32_t* frame0;
  int32_t* frame1;
};

// The frames [from, until) for which no lane of a channel is stale: the
// intersection of its lanes' [frame0, frame1), recomputed after each refresh (from a
// SegmentTable or segments decoded ahead, moved on by each frame step instead, whose
// lanes' frame1 is then behind: runtime/context.cpp, step_row; runtime/ahead_steps.h). A
// frame inside it needs no search (on a 24 Hz clip played at 60 Hz, most poses).
struct FreshFrames {
  int32_t from = 1, until = 0;  // empty: stale for every frame
  uint32_t until_step = 0;      // from a SegmentTable: the step_frames entry at `until`, if known
  bool contains(int32_t frame) const { return frame >= from && frame < until; }
};

}  // namespace runtime

struct Context::State {
  const CompressedClip* clip = nullptr;
  Variant variant = Variant::slerp180_poly7;
  Isa isa = Isa::scalar;
  const simd::KernelTable* kernels = nullptr;
  size_t joints = 0;
  size_t padded = 0;         // joints rounded up to simd::kBlock
  uint32_t num_samples = 0;  // the clip's, here for prepare() (one load fewer before the kernel)
  double sample_rate = 0;

  runtime::AlignedBytes pool;
  runtime::RotationStore rotation{};
  runtime::VectorStore translation{}, scale{};
  simd::SampleArgs args;  // streams bound once; frame and outputs set per call

  runtime::TrackViews views;  // validated once, at construction
  runtime::FreshFrames fresh_rotation, fresh_translation, fresh_scale;
  // Per joint, what each animated track's last fetch left (segment, chained cursor
  // slot; a bind or constant track's stays blank: its lanes are written directly), and
  // the cursors of the animated velocity_chained tracks (sized once: the caches
  // point into them).
  std::vector<runtime::RotationCache> rotation_caches;
  std::vector<runtime::VectorCache> translation_caches, scale_caches;
  std::vector<std::optional<codec::RotationChainCursor>> rotation_chains;
  std::vector<std::optional<codec::VectorChainCursor>> translation_chains, scale_chains;
  // With a SegmentTable: its rows, and each channel's streams in the order its rows'
  // slots name them (the frames are written from the track's key frames).
  const SegmentTable::Rows* table = nullptr;
  std::vector<float*> rotation_slots, translation_slots, scale_slots;
  std::vector<uint32_t> stale_lanes;  // scratch of find_stale
  uint64_t table_steps = 0;  // channel refreshes from the table's frame steps, unsearched (for tests)
  std::unique_ptr<runtime::ChainCrossingBatch> crossings;  // the chained tracks' queued steps
  // The other codecs' queued keys: rotations, and translations or scales (one refresh
  // after the other).
  std::unique_ptr<runtime::KeyBatch<RotationSegment>> rotation_keys;
  std::unique_ptr<runtime::KeyBatch<VectorSegment>> vector_keys;
  // Playing forward, each channel's lanes stepped from segments decoded ahead (where a
  // KeyBatch decodes every animated track of it).
  std::unique_ptr<runtime::AheadSteps<RotationSegment>> rotation_ahead;
  std::unique_ptr<runtime::AheadSteps<VectorSegment>> translation_ahead, scale_ahead;

  // Sets args.frame/frac for `time` and refreshes every stale lane: inline up to the
  // check that none is (most poses), so that the kernel's inputs are ready soon.
  void prepare(double time) {
    const runtime::FramePosition pos = runtime::frame_position(num_samples, sample_rate, time);
    const int32_t frame = int32_t(pos.frame);
    args.frame = frame;
    args.frac = float(pos.frac);
    if (fresh_rotation.contains(frame) && fresh_translation.contains(frame) && fresh_scale.contains(frame))
      return;
    refresh_stale(pos.frame);
  }
  // The refresh of prepare(): every stale lane for the segment lookup frame.
  void refresh_stale(uint32_t lookup_frame);
  // The same, copying the table's rows.
  void prepare_from_table(uint32_t frame);
  // Marks every joint stale.
  void invalidate();
  // Forgets the key crossings and keys queued by a refresh that failed.
  void abandon_queued();

  State();
  ~State();
};

}  // namespace vela
