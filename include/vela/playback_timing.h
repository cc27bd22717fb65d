// vela/playback_timing.h — an honest measurement of playback speed on one clip:
// warm-up, repeated timed batches, median and spread. Used by `vela bench` and
// `vela demo`; the Google Benchmark suite in bench/ measures the same modes.
#pragma once

#include <cstdint>
#include <string>

#include "vela/compressed_clip.h"
#include "vela/runtime.h"

namespace vela {

class SeekIndex;     // vela/seek_index.h
class SegmentTable;  // vela/segment_table.h

enum class PlaybackMode : uint8_t {
  sequential = 0,  // 60 Hz (playback_rate) forward, looping; one persistent context (the game case)
  random = 1,      // uniformly random times; one persistent context (a seek every call)
  cold = 2,        // a freshly constructed context every call (every joint refreshed)
};

const char* playback_mode_name(PlaybackMode mode);
PlaybackMode parse_playback_mode(const std::string& name);  // throws vela::Error listing the names

enum class PoseLayout : uint8_t {
  transforms = 0,  // std::span<Transformf>: rotation, translation and scale of every joint
  soa = 1,         // PoseSoA streams, padded to a multiple of 16 joints
};

enum class TimingClock : uint8_t {
  thread_cpu = 0,  // CPU time of the sampling thread: unaffected by being descheduled on a busy machine
  wall = 1,        // steady_clock: what a frame budget sees, including interruptions
};

struct PlaybackTimingSettings {
  PlaybackMode mode = PlaybackMode::sequential;
  Variant variant = Variant::slerp180_poly7;  // must be playable by the clip's codec
  Isa isa = Isa::scalar;                      // must be supported by this machine
  PoseLayout layout = PoseLayout::transforms;
  double playback_rate = 60.0;  // sequential: poses per second of clip time
  uint32_t repetitions = 11;    // timed batches; the median is reported
  // Each batch samples at least this many poses and lasts at least min_batch_seconds
  // (so that clock resolution is negligible).
  uint32_t min_batch_poses = 64;
  double min_batch_seconds = 0.002;
  double warmup_seconds = 0.01;  // untimed sampling first: caches, branch predictors, clocks
  uint32_t seed = 1;             // random mode: times are reproducible
  TimingClock clock = TimingClock::thread_cpu;
  const SeekIndex* seek_index = nullptr;  // of this clip, given to every context (null: none)
  // Of this clip and of `variant`: every context plays from it (null: none). Not
  // with a seek_index.
  const SegmentTable* segment_table = nullptr;
};

struct PlaybackTiming {
  PlaybackMode mode = PlaybackMode::sequential;
  Variant variant = Variant::slerp180_poly7;
  Isa isa = Isa::scalar;
  PoseLayout layout = PoseLayout::transforms;
  size_t joints = 0;
  uint32_t repetitions = 0;
  uint64_t poses_per_repetition = 0;
  uint64_t warmup_poses = 0;   // sampled untimed first (total sampled: warm-up + repetitions × batch)
  double ns_per_pose = 0;      // median over repetitions
  double ns_per_joint = 0;     // ns_per_pose / joints
  double ns_per_pose_min = 0;  // fastest repetition
  double ns_per_pose_max = 0;  // slowest repetition
  // Interquartile range / median over the repetitions: 0.05 means the middle half
  // of the batches agree within 5% (min and max above show the outliers).
  double spread = 0;
  TimingClock clock = TimingClock::thread_cpu;
  uint32_t seek_index_keys = 0;  // the contexts' SeekIndex spacing (0: none)
  bool segment_table = false;    // the contexts played from a SegmentTable
  // What a timed call includes beyond sampling (cold mode: the contexts are built
  // outside the timed region, in pools, so only the first-sample refresh is timed).
  std::string note;
};

// Throws vela::Error if the variant cannot play the clip's codec, the ISA is not
// supported here, the clip has no joints, a setting is out of range, the seek index
// or segment table is of another clip object (or both are given), or the table is
// of another decoder variant.
PlaybackTiming time_playback(const CompressedClip& clip, const PlaybackTimingSettings& settings);

}  // namespace vela
