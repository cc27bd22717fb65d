// A crowd: 1000 instances of several clips at different times, each advancing
// at 60 Hz, sampled by sample_batch on 1 and 2 threads. Reports poses per second.
// For each codec's default decoder, and for velocity_chained again with every
// instance playing from its clip's SegmentTable (one table per clip, shared).
#include <map>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "bench/bench_common.h"
#include "vela/segment_table.h"

namespace vela::bench {
namespace {

constexpr size_t kInstances = 1000;

// The real clips when there are any (their joint counts are a game's), else the synthetic ones.
std::vector<size_t> crowd_clips() {
  std::vector<size_t> real, synthetic;
  for (size_t i = 0; i < clips().size(); ++i) (clips()[i].synthetic ? synthetic : real).push_back(i);
  if (!real.empty()) return real;
  return {synthetic.front()};
}

struct Crowd {
  std::vector<const CompressedClip*> clip_of;                             // per instance
  std::map<const CompressedClip*, std::unique_ptr<SegmentTable>> tables;  // with_tables: one per clip
  std::vector<Context> contexts;
  std::vector<std::vector<Transformf>> poses;
  std::vector<Instance> instances;
  size_t joints_total = 0;
};

Crowd make_crowd(Codec codec, Variant variant, Isa isa, bool with_tables) {
  Crowd crowd;
  const std::vector<size_t> sources = crowd_clips();
  std::mt19937 rng(3);
  crowd.contexts.reserve(kInstances);
  crowd.poses.reserve(kInstances);
  for (size_t i = 0; i < kInstances; ++i) {
    const CompressedClip& clip = compressed(sources[i % sources.size()], codec).clip;
    crowd.clip_of.push_back(&clip);
    std::unique_ptr<SegmentTable>& table = crowd.tables[&clip];
    if (with_tables && !table) table = std::make_unique<SegmentTable>(clip, variant);
    crowd.contexts.push_back(table ? Context(*table, isa) : Context(clip, variant, isa));
    crowd.poses.emplace_back(clip.num_joints());
    crowd.joints_total += clip.num_joints();
  }
  for (size_t i = 0; i < kInstances; ++i) {
    std::uniform_real_distribution<double> start(0.0, crowd.clip_of[i]->duration());
    crowd.instances.push_back({&crowd.contexts[i], start(rng), std::span<Transformf>(crowd.poses[i])});
  }
  return crowd;
}

void run_crowd(benchmark::State& state, const BenchInfo& info) {
  Crowd crowd;
  try {
    crowd = make_crowd(info.codec, info.variant, info.isa, info.mode == "sequential_table");
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    for (auto _ : state) {
    }
    return;
  }
  const double step = 1.0 / 60.0;
  // Warm-up, untimed: each instance's first sample is a seek from a fresh context (for
  // velocity_chained up to 50 µs per pose), which would otherwise dominate a short run
  // of what is meant to be steady 60 Hz playback.
  sample_batch(crowd.instances, info.threads);
  for (auto _ : state) {
    sample_batch(crowd.instances, info.threads);
    benchmark::ClobberMemory();
    for (size_t i = 0; i < kInstances; ++i) {
      double& t = crowd.instances[i].time;
      t += step;
      if (t > crowd.clip_of[i]->duration()) t = 0;
    }
  }
  using benchmark::Counter;
  state.counters["poses_per_s"] = Counter(double(kInstances), Counter::kIsIterationInvariantRate);
  set_pose_counters(state, double(kInstances), crowd.joints_total / kInstances);
}

}  // namespace

void register_crowd_benchmarks() {
  std::string clip_names;
  for (const size_t i : crowd_clips()) clip_names += (clip_names.empty() ? "" : "+") + clips()[i].name;
  const Isa best = supported_isas().back();
  const auto add = [&](Codec codec, const char* mode, const std::string& suffix) {
    for (const unsigned threads : {1u, 2u}) {
      const BenchInfo info{"crowd", mode, 0, codec, default_variant(codec), best, threads};
      const std::string name = "crowd/" + std::to_string(kInstances) + "x" + clip_names + "/" +
                               codec_name(codec) + suffix + "/" + variant_name(info.variant) + "/" +
                               isa_name(best) + "/threads:" + std::to_string(threads);
      registry()[name] = info;
      benchmark::RegisterBenchmark(name.c_str(), [info](benchmark::State& state) { run_crowd(state, info); })
          ->UseRealTime()
          ->MeasureProcessCPUTime()
          ->Unit(benchmark::kMicrosecond);
    }
  };
  for (const Codec codec : all_codecs()) add(codec, "sequential", "");
  add(Codec::velocity_chained, "sequential_table", "+table");
}

}  // namespace vela::bench
