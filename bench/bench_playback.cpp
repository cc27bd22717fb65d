// Playback of one instance: sequential (60 Hz, looping), no_crossing (the kernels
// alone; no_crossing_soa: writing PoseSoA streams), random access and cold, for every clip × codec × variant
// × ISA; random and cold again with a SeekIndex (random_indexed, cold_indexed) for velocity_chained's default
// decoder, and sequential, random and cold from a SegmentTable (sequential_table, sequential_table_soa,
// random_table, cold_table) for each codec's default decoder and the velocity codecs' slerp180-sincos. One
// iteration is one whole local pose (rotation, translation and scale of every joint) written.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "bench/bench_common.h"
#include "vela/error.h"
#include "vela/seek_index.h"
#include "vela/segment_table.h"

namespace vela::bench {
namespace {

constexpr double kPlaybackRate = 60.0;
constexpr size_t kRandomTimes = 4096;  // a power of two: the index wraps by mask

// What a benchmark's contexts are given: a SeekIndex, a SegmentTable, or neither.
struct Aids {
  const SeekIndex* index = nullptr;
  const SegmentTable* table = nullptr;
  // (A table was built for one variant: `variant`.)
  Context context(const CompressedClip& clip, Variant variant, Isa isa) const {
    return table ? Context(*table, isa) : Context(clip, variant, isa, index);
  }
};

std::vector<double> random_times(double duration, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, duration);
  std::vector<double> times(kRandomTimes);
  for (double& t : times) t = uniform(rng);
  return times;
}

// SoA output streams in one pool with a 64-byte gap between them (streams a
// multiple of 4 KiB apart alias in the L1 cache and slow every ISA down), each on a
// cache line (unaligned, the kernels' whole-vector stores split lines: up to 1.8×
// slower, bench/README.md). As vela bench's PoseBuffer (playback_timing.cpp).
struct SoaPool {
  explicit SoaPool(size_t joints) {
    const size_t padded = (joints + 15) / 16 * 16;
    size_t stride = padded + 16;  // (a multiple of 16 floats: every stream stays aligned)
    if (stride % 1024 == 0) stride += 16;
    floats.assign(stride * 10 + 16, 0.0f);
    const auto address = reinterpret_cast<uintptr_t>(floats.data());
    float* base = floats.data() + ((64 - address % 64) % 64) / sizeof(float);
    for (int c = 0; c < 4; ++c) pose.rotation[c] = base + stride * size_t(c);
    for (int c = 0; c < 3; ++c) pose.translation[c] = base + stride * size_t(4 + c);
    for (int c = 0; c < 3; ++c) pose.scale[c] = base + stride * size_t(7 + c);
    pose.capacity = padded;
  }
  std::vector<float> floats;
  PoseSoA pose;
};

void run_sequential(benchmark::State& state, const CompressedClip& clip, Variant variant, Isa isa, bool soa,
                    const Aids& aids) {
  Context context = aids.context(clip, variant, isa);
  std::vector<Transformf> out(clip.num_joints());
  SoaPool pool(clip.num_joints());
  const double duration = clip.duration();
  const double step = 1.0 / kPlaybackRate;
  double time = 0;
  for (auto _ : state) {
    if (soa)
      sample(context, time, pool.pose);
    else
      sample(context, time, std::span<Transformf>(out));
    benchmark::ClobberMemory();
    time += step;
    if (time > duration) time = 0;  // looping
  }
}

// Times inside one source frame interval: no track crosses a key, so nothing is
// refreshed and the figure is the kernels' alone (arithmetic, loads, stores), written
// as transforms or, with `soa`, as PoseSoA streams (no transpose).
void run_no_crossing(benchmark::State& state, const CompressedClip& clip, Variant variant, Isa isa,
                     bool soa) {
  Context context(clip, variant, isa);
  std::vector<Transformf> out(clip.num_joints());
  SoaPool pool(clip.num_joints());
  const double frame = 1.0 / clip.sample_rate;
  const double start = clip.num_samples > 2 ? std::floor(double(clip.num_samples / 2)) * frame : 0.0;
  sample(context, start, std::span<Transformf>(out));  // the one refresh, untimed
  uint32_t i = 0;
  for (auto _ : state) {
    const double time = start + frame * (0.05 + 0.9 * double(i++ & 15) / 16.0);
    if (soa)
      sample(context, time, pool.pose);
    else
      sample(context, time, std::span<Transformf>(out));
    benchmark::ClobberMemory();
  }
}

// The clip's SeekIndex (the default spacing), built once.
const SeekIndex& seek_index_of(const CompressedClip& clip) {
  static std::map<const CompressedClip*, std::unique_ptr<SeekIndex>> indexes;
  std::unique_ptr<SeekIndex>& index = indexes[&clip];
  if (!index) index = std::make_unique<SeekIndex>(clip);
  return *index;
}

// The clip's SegmentTable for a decoder variant, built once.
const SegmentTable& segment_table_of(const CompressedClip& clip, Variant variant) {
  static std::map<std::pair<const CompressedClip*, Variant>, std::unique_ptr<SegmentTable>> tables;
  std::unique_ptr<SegmentTable>& table = tables[{&clip, variant}];
  if (!table) table = std::make_unique<SegmentTable>(clip, variant);
  return *table;
}

void run_random(benchmark::State& state, const CompressedClip& clip, Variant variant, Isa isa,
                const Aids& aids) {
  Context context = aids.context(clip, variant, isa);
  std::vector<Transformf> out(clip.num_joints());
  const std::vector<double> times = random_times(clip.duration(), 7);
  size_t next = 0;
  for (auto _ : state) {
    sample(context, times[next++ & (kRandomTimes - 1)], std::span<Transformf>(out));
    benchmark::ClobberMemory();
  }
}

// A fresh context every iteration. Contexts are built in pools with the timer
// paused (pausing costs a few hundred ns, amortized over the pool), so the time
// is the first sample of a new context: every joint's segment searched and refreshed.
void run_cold(benchmark::State& state, const CompressedClip& clip, Variant variant, Isa isa,
              const Aids& aids) {
  const size_t pool_size = std::clamp<size_t>(16384 / clip.num_joints(), 8, 128);
  std::vector<Context> pool;
  pool.reserve(pool_size);
  std::vector<Transformf> out(clip.num_joints());
  const std::vector<double> times = random_times(clip.duration(), 11);
  size_t next = 0, used = pool_size;
  for (auto _ : state) {
    if (used == pool_size) {
      state.PauseTiming();
      pool.clear();
      for (size_t i = 0; i < pool_size; ++i) pool.push_back(aids.context(clip, variant, isa));
      used = 0;
      state.ResumeTiming();
    }
    sample(pool[used++], times[next++ & (kRandomTimes - 1)], std::span<Transformf>(out));
    benchmark::ClobberMemory();
  }
}

void run_playback(benchmark::State& state, const BenchInfo& info) {
  const Variant v = info.variant;
  const Isa isa = info.isa;
  const CompressedClip* clip = nullptr;
  const Aids none;
  Aids indexed, tabled;  // (built for the modes that use them only)
  try {
    clip = &compressed(info.clip, info.codec).clip;
    if (info.mode.find("_indexed") != std::string::npos) indexed.index = &seek_index_of(*clip);
    if (info.mode.find("_table") != std::string::npos) tabled.table = &segment_table_of(*clip, v);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    for (auto _ : state) {
    }
    return;
  }
  if (info.mode == "sequential") run_sequential(state, *clip, v, isa, false, none);
  if (info.mode == "sequential_soa") run_sequential(state, *clip, v, isa, true, none);
  if (info.mode == "sequential_table") run_sequential(state, *clip, v, isa, false, tabled);
  if (info.mode == "sequential_table_soa") run_sequential(state, *clip, v, isa, true, tabled);
  if (info.mode == "no_crossing") run_no_crossing(state, *clip, v, isa, false);
  if (info.mode == "no_crossing_soa") run_no_crossing(state, *clip, v, isa, true);
  if (info.mode == "random") run_random(state, *clip, v, isa, none);
  if (info.mode == "cold") run_cold(state, *clip, v, isa, none);
  if (info.mode == "random_indexed") run_random(state, *clip, v, isa, indexed);
  if (info.mode == "cold_indexed") run_cold(state, *clip, v, isa, indexed);
  if (info.mode == "random_table") run_random(state, *clip, v, isa, tabled);
  if (info.mode == "cold_table") run_cold(state, *clip, v, isa, tabled);
  set_pose_counters(state, 1.0, clip->num_joints());
}

void register_one(const BenchInfo& info) {
  const std::string name = "playback/" + info.mode + "/" + clips()[info.clip].name + "/" +
                           codec_name(info.codec) + "/" + variant_name(info.variant) + "/" +
                           isa_name(info.isa);
  registry()[name] = info;
  benchmark::RegisterBenchmark(name.c_str(), [info](benchmark::State& state) { run_playback(state, info); });
}

}  // namespace

void register_playback_benchmarks() {
  for (size_t clip = 0; clip < clips().size(); ++clip)
    for (const Codec codec : all_codecs())
      for (const Variant variant : variants_of(codec))
        for (const Isa isa : supported_isas()) {
          BenchInfo info{"playback", "", clip, codec, variant, isa, 1};
          for (const char* mode : {"sequential", "no_crossing", "no_crossing_soa", "random", "cold"}) {
            info.mode = mode;
            register_one(info);
          }
          // SoA output (no transpose to transforms) and playing from a SegmentTable,
          // for each codec's default decoder; from a table also the velocity codecs'
          // slerp180-sincos, their earlier default (bench/README.md's older figures).
          if (variant == default_variant(codec))
            for (const char* mode : {"sequential_soa", "sequential_table", "sequential_table_soa",
                                     "random_table", "cold_table"}) {
              info.mode = mode;
              register_one(info);
            }
          if (variant == Variant::slerp180_sincos)
            for (const char* mode : {"sequential_table", "sequential_table_soa", "random_table"}) {
              info.mode = mode;
              register_one(info);
            }
          if (variant == default_variant(codec) && codec == Codec::velocity_chained)
            for (const char* mode : {"random_indexed", "cold_indexed"}) {
              info.mode = mode;
              register_one(info);
            }
        }
}

}  // namespace vela::bench
