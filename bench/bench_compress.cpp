// Compression time per clip and codec (a few iterations: this is the slow, offline side).
#include "bench/bench_common.h"

namespace vela::bench {
namespace {

// Key segments entered per pose when playing at 60 Hz, over every animated track:
// the joints whose cached constants a sequential sample must refresh.
double key_crossings_per_pose(const CompressedClip& clip) {
  if (clip.duration() <= 0) return 0;
  uint64_t segments = 0;
  for (const auto* tracks : {&clip.rotations, &clip.translations, &clip.scales})
    for (const TrackHeader& track : *tracks)
      if (track.kind == TrackKind::animated) segments += track.num_keys - 1;
  return double(segments) / (clip.duration() * 60.0);
}

void run_compress(benchmark::State& state, const BenchInfo& info) {
  CompressSettings settings;
  settings.codec = info.codec;
  settings.variant = info.variant;
  const RawClip& raw = clips()[info.clip].raw;
  CompressResult result;
  try {
    for (auto _ : state) {
      result = compress(raw, settings);
      benchmark::DoNotOptimize(result.compressed_bytes);
    }
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  using benchmark::Counter;
  state.counters["ratio"] =
      Counter(result.compressed_bytes ? double(result.raw_bytes) / double(result.compressed_bytes) : 0);
  state.counters["bytes"] = Counter(double(result.compressed_bytes));
  state.counters["max_error"] = Counter(result.error.max_error);
  state.counters["crossings_per_pose"] = Counter(key_crossings_per_pose(result.clip));
}

}  // namespace

void register_compression_benchmarks() {
  for (size_t clip = 0; clip < clips().size(); ++clip)
    for (const Codec codec : all_codecs()) {
      const BenchInfo info{"compress", "", clip, codec, default_variant(codec), Isa::scalar, 1};
      const std::string name = "compress/" + clips()[clip].name + "/" + codec_name(codec);
      registry()[name] = info;
      benchmark::RegisterBenchmark(name.c_str(),
                                   [info](benchmark::State& state) { run_compress(state, info); })
          ->Unit(benchmark::kMillisecond)
          ->Iterations(quick_mode() ? 1 : 3);
    }
}

}  // namespace vela::bench
