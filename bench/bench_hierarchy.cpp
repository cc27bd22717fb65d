// Local-to-object composition of one whole pose (parents before children), float.
#include <span>
#include <vector>

#include "bench/bench_common.h"
#include "vela/hierarchy.h"

namespace vela::bench {
namespace {

void run_local_to_object(benchmark::State& state, size_t clip_index) {
  const RawClip& raw = clips()[clip_index].raw;
  const size_t joints = raw.num_joints();
  std::vector<Transformf> local(joints), object(joints);
  for (size_t j = 0; j < joints; ++j) local[j] = Transformf(raw.local(j, raw.num_samples / 2));
  const std::span<const int32_t> parents(raw.skeleton.parents);
  for (auto _ : state) {
    local_to_object<float>(parents, local, object);
    benchmark::ClobberMemory();
  }
  set_pose_counters(state, 1.0, joints);
}

}  // namespace

void register_local_to_object_benchmarks() {
  for (size_t clip = 0; clip < clips().size(); ++clip) {
    const std::string name = "local_to_object/" + clips()[clip].name;
    registry()[name] =
        BenchInfo{"local_to_object", "", clip, Codec::velocity, Variant::straightforward, Isa::scalar, 1};
    benchmark::RegisterBenchmark(name.c_str(),
                                 [clip](benchmark::State& state) { run_local_to_object(state, clip); });
  }
}

}  // namespace vela::bench
