// Playback timing: warm-up, calibrated batches, median and spread (see playback_timing.h).
#include "vela/playback_timing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <random>
#include <span>
#include <vector>

#include "vela/error.h"
#include "vela/seek_index.h"
#include "vela/segment_table.h"

namespace vela {

const char* playback_mode_name(PlaybackMode mode) {
  switch (mode) {
    case PlaybackMode::sequential:
      return "sequential";
    case PlaybackMode::random:
      return "random";
    case PlaybackMode::cold:
      return "cold";
  }
  return "unknown";
}

PlaybackMode parse_playback_mode(const std::string& name) {
  for (const PlaybackMode mode : {PlaybackMode::sequential, PlaybackMode::random, PlaybackMode::cold})
    if (name == playback_mode_name(mode)) return mode;
  throw Error("unknown playback mode '" + name + "' (expected sequential, random or cold)");
}

namespace {

// Seconds on the chosen clock. Thread CPU time is read with clock_gettime (a
// system call, ~0.1-0.5 us): negligible against batches of >= min_batch_seconds.
class Stopwatch {
 public:
  explicit Stopwatch(TimingClock clock) : clock_(clock) {}
  double now() const {
    if (clock_ == TimingClock::wall)
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  }

 private:
  TimingClock clock_;
};

// Where a pose goes: an array of transforms, or SoA streams in one pool with a
// small gap between streams (streams 4 KiB apart alias in the L1 cache).
class PoseBuffer {
 public:
  PoseBuffer(size_t joints, PoseLayout layout) : layout_(layout), transforms_(joints) {
    if (layout != PoseLayout::soa) return;
    const size_t padded = (joints + 15) / 16 * 16;
    size_t stride = padded + 16;
    if (stride % 1024 == 0) stride += 16;
    pool_.assign(stride * 10 + 16, 0.0f);
    // Align the first stream to 64 bytes; every stride is a multiple of 16 floats.
    const auto address = reinterpret_cast<uintptr_t>(pool_.data());
    float* base = pool_.data() + ((64 - address % 64) % 64) / sizeof(float);
    for (int c = 0; c < 4; ++c) soa_.rotation[c] = base + stride * size_t(c);
    for (int c = 0; c < 3; ++c) soa_.translation[c] = base + stride * size_t(4 + c);
    for (int c = 0; c < 3; ++c) soa_.scale[c] = base + stride * size_t(7 + c);
    soa_.capacity = padded;
  }

  void sample_into(Context& context, double time) {
    if (layout_ == PoseLayout::soa)
      sample(context, time, soa_);
    else
      sample(context, time, std::span<Transformf>(transforms_));
  }

 private:
  PoseLayout layout_;
  std::vector<Transformf> transforms_;
  std::vector<float> pool_;
  PoseSoA soa_;
};

// Samples poses in the chosen mode; run(n) returns the seconds spent sampling
// n poses, excluding any set-up (context construction in cold mode).
class PlaybackRunner {
 public:
  PlaybackRunner(const CompressedClip& clip, const PlaybackTimingSettings& settings)
      : clip_(clip),
        settings_(settings),
        buffer_(clip.num_joints(), settings.layout),
        duration_(clip.duration()),
        step_(1.0 / settings.playback_rate),
        watch_(settings.clock) {
    std::mt19937 rng(settings.seed);
    std::uniform_real_distribution<double> uniform(0.0, duration_);
    random_times_.resize(kRandomTimes);
    for (double& t : random_times_) t = uniform(rng);
    if (settings.mode != PlaybackMode::cold) persistent_.push_back(make_context());
  }

  Context make_context() const {
    if (settings_.segment_table) return Context(*settings_.segment_table, settings_.isa);
    return Context(clip_, settings_.variant, settings_.isa, settings_.seek_index);
  }

  // Cold mode builds this many contexts between timed stretches.
  size_t chunk() const { return settings_.mode == PlaybackMode::cold ? cold_pool_size() : 1; }

  double run(uint64_t poses) {
    switch (settings_.mode) {
      case PlaybackMode::sequential:
        return run_sequential(poses);
      case PlaybackMode::random:
        return run_random(poses);
      case PlaybackMode::cold:
        return run_cold(poses);
    }
    return 0;
  }

 private:
  static constexpr size_t kRandomTimes = 1024;  // a power of two: the index wraps by mask

  size_t cold_pool_size() const { return std::clamp<size_t>(16384 / clip_.num_joints(), 8, 128); }

  double next_random_time() { return random_times_[next_random_++ & (kRandomTimes - 1)]; }

  double run_sequential(uint64_t poses) {
    Context& context = persistent_.front();
    const double start = watch_.now();
    for (uint64_t i = 0; i < poses; ++i) {
      buffer_.sample_into(context, time_);
      time_ += step_;
      if (time_ > duration_) time_ = 0;  // loop: the next pose starts the clip again
    }
    return watch_.now() - start;
  }

  double run_random(uint64_t poses) {
    Context& context = persistent_.front();
    const double start = watch_.now();
    for (uint64_t i = 0; i < poses; ++i) buffer_.sample_into(context, next_random_time());
    return watch_.now() - start;
  }

  double run_cold(uint64_t poses) {
    double seconds = 0;
    std::vector<Context> pool;
    pool.reserve(cold_pool_size());
    while (poses > 0) {
      const size_t n = size_t(std::min<uint64_t>(poses, cold_pool_size()));
      pool.clear();
      for (size_t i = 0; i < n; ++i) pool.push_back(make_context());
      const double start = watch_.now();
      for (Context& context : pool) buffer_.sample_into(context, next_random_time());
      seconds += watch_.now() - start;
      poses -= n;
    }
    return seconds;
  }

  const CompressedClip& clip_;
  PlaybackTimingSettings settings_;
  PoseBuffer buffer_;
  double duration_;
  double step_;
  double time_ = 0;
  std::vector<double> random_times_;
  size_t next_random_ = 0;
  std::vector<Context> persistent_;
  Stopwatch watch_;
};

void check_settings(const CompressedClip& clip, const PlaybackTimingSettings& s) {
  const std::string where = "time_playback(" + clip.name + "): ";
  if (clip.num_joints() == 0) throw Error(where + "the clip has no joints");
  if (!variant_supports(clip.codec, s.variant))
    throw Error(where + "variant " + variant_name(s.variant) + " cannot play codec " +
                codec_name(clip.codec));
  if (!isa_supported(s.isa))
    throw Error(where + "instruction set " + isa_name(s.isa) + " is not supported here");
  if (s.repetitions == 0 || s.repetitions > 100000) throw Error(where + "repetitions must be in [1, 100000]");
  if (s.min_batch_poses == 0) throw Error(where + "min_batch_poses must be at least 1");
  if (!(s.playback_rate > 0) || !std::isfinite(s.playback_rate))
    throw Error(where + "playback_rate must be a positive number");
  if (!(s.min_batch_seconds >= 0 && s.min_batch_seconds <= 60) ||
      !(s.warmup_seconds >= 0 && s.warmup_seconds <= 60))
    throw Error(where + "min_batch_seconds and warmup_seconds must be in [0, 60]");
  if (s.segment_table && s.seek_index) throw Error(where + "give a seek index or a segment table, not both");
  if (s.segment_table && &s.segment_table->clip() != &clip)
    throw Error(where + "the segment table was built for clip '" + s.segment_table->clip().name +
                "' at another address");
  if (s.segment_table && s.segment_table->variant() != s.variant)
    throw Error(where + "the segment table was built for decoder variant " +
                variant_name(s.segment_table->variant()) + ", not " + variant_name(s.variant));
}

// Poses per timed batch: enough for min_batch_seconds at the warm-up's speed,
// at least min_batch_poses, a whole number of chunks.
uint64_t calibrate_and_warm_up(PlaybackRunner& runner, const PlaybackTimingSettings& s, uint64_t& poses) {
  poses = 0;
  double seconds = 0;
  const Stopwatch watch(s.clock);
  const double start = watch.now();
  do {
    seconds += runner.run(runner.chunk());
    poses += runner.chunk();
  } while (watch.now() - start < s.warmup_seconds);
  const double per_pose = seconds / double(poses);
  uint64_t batch = s.min_batch_poses;
  if (per_pose > 0) batch = std::max<uint64_t>(batch, uint64_t(std::ceil(s.min_batch_seconds / per_pose)));
  const uint64_t chunk = runner.chunk();
  return (batch + chunk - 1) / chunk * chunk;
}

// Quantile q of sorted values, interpolating linearly between neighbours.
double quantile_of_sorted(const std::vector<double>& v, double q) {
  const double at = q * double(v.size() - 1);
  const size_t below = size_t(at);
  if (below + 1 >= v.size()) return v.back();
  return v[below] + (at - double(below)) * (v[below + 1] - v[below]);
}

}  // namespace

PlaybackTiming time_playback(const CompressedClip& clip, const PlaybackTimingSettings& settings) {
  check_settings(clip, settings);
  PlaybackRunner runner(clip, settings);
  uint64_t warmup_poses = 0;
  const uint64_t batch = calibrate_and_warm_up(runner, settings, warmup_poses);

  std::vector<double> ns_per_pose(settings.repetitions);
  for (double& ns : ns_per_pose) ns = runner.run(batch) * 1e9 / double(batch);
  std::sort(ns_per_pose.begin(), ns_per_pose.end());

  PlaybackTiming result;
  result.mode = settings.mode;
  result.variant = settings.variant;
  result.isa = settings.isa;
  result.layout = settings.layout;
  result.joints = clip.num_joints();
  result.repetitions = settings.repetitions;
  result.poses_per_repetition = batch;
  result.warmup_poses = warmup_poses;
  result.ns_per_pose = quantile_of_sorted(ns_per_pose, 0.5);
  result.ns_per_joint = result.ns_per_pose / double(result.joints);
  result.ns_per_pose_min = ns_per_pose.front();
  result.ns_per_pose_max = ns_per_pose.back();
  const double iqr = quantile_of_sorted(ns_per_pose, 0.75) - quantile_of_sorted(ns_per_pose, 0.25);
  result.spread = result.ns_per_pose > 0 ? iqr / result.ns_per_pose : 0;
  result.clock = settings.clock;
  result.seek_index_keys = settings.seek_index ? settings.seek_index->every_keys() : 0;
  result.segment_table = settings.segment_table != nullptr;
  if (settings.mode == PlaybackMode::cold)
    result.note = "fresh contexts built in pools outside the timed region; clip data warm in cache";
  return result;
}

}  // namespace vela
