// The suite's clips and their cached compressed forms.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "bench/bench_common.h"
#include "vela/error.h"
#include "vela/readers.h"
#include "vela/synthetic.h"

namespace vela::bench {
namespace {

bool g_quick = false;
std::vector<BenchClip> g_clips;
struct CompressedSlot {
  std::unique_ptr<CompressResult> result;
  std::string error;  // why compression failed
};
std::map<std::pair<size_t, Codec>, CompressedSlot> g_compressed;

std::string data_dir() {
  if (const char* env = std::getenv("VELA_DATA_DIR"); env && *env) return env;
  return VELA_DEFAULT_DATA_DIR;
}

// The long ACL clips (the ones ACL and ozz figures are quoted on), then the BVH clips.
const char* const kAclClips[] = {"104_30", "13_07", "49_09", "49_15", "81_18"};
const char* const kBvhClips[] = {"131_01", "131_02"};

void load_shared_clip(const std::filesystem::path& path, const std::string& name) {
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "vela_bench: missing %s: benchmarks without it\n", path.string().c_str());
    return;
  }
  try {
    g_clips.push_back({name, read_clip(path.string()), false});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vela_bench: cannot read %s: %s\n", path.string().c_str(), e.what());
  }
}

void add_synthetic_clip(uint32_t joints) {
  SyntheticClipSettings settings;
  settings.joints = joints;
  settings.samples = 240;  // 8 s at 30 Hz
  settings.sample_rate = 30.0;
  settings.seed = joints;
  RawClip raw = make_synthetic_clip(settings);
  raw.name = "synthetic_" + std::to_string(joints);
  g_clips.push_back({raw.name, std::move(raw), true});
}

}  // namespace

bool quick_mode() { return g_quick; }
void set_quick_mode(bool quick) { g_quick = quick; }

void load_clips() {
  const std::filesystem::path dir = data_dir();
  if (!std::filesystem::is_directory(dir)) {
    std::fprintf(stderr,
                 "vela_bench: shared motion-capture data NOT FOUND at '%s' (set VELA_DATA_DIR to the folder "
                 "holding acl/ and bvh/): running on synthetic clips only\n",
                 dir.string().c_str());
  } else if (g_quick) {
    // Smoke pass: one real clip is enough to exercise the real-data path.
    load_shared_clip(dir / "acl" / "13_07.acl.sjson", "13_07");
  } else {
    for (const char* name : kAclClips)
      load_shared_clip(dir / "acl" / (std::string(name) + ".acl.sjson"), name);
    for (const char* name : kBvhClips) load_shared_clip(dir / "bvh" / (std::string(name) + ".bvh"), name);
  }
  add_synthetic_clip(256);
  if (!g_quick) add_synthetic_clip(1024);
}

const std::vector<BenchClip>& clips() { return g_clips; }

const CompressResult& compressed(size_t clip_index, Codec codec) {
  auto& slot = g_compressed[{clip_index, codec}];
  if (!slot.result && slot.error.empty()) {
    CompressSettings settings;
    settings.codec = codec;
    settings.variant = default_variant(codec);
    try {
      slot.result = std::make_unique<CompressResult>(compress(g_clips.at(clip_index).raw, settings));
    } catch (const std::exception& e) {
      // Remembered, so that every benchmark of this clip and codec fails at once
      // instead of compressing again.
      slot.error = e.what();
      std::fprintf(stderr, "vela_bench: %s / %s: compression failed: %s\n", g_clips[clip_index].name.c_str(),
                   codec_name(codec), e.what());
    }
  }
  if (!slot.result) throw Error(slot.error);
  return *slot.result;
}

std::vector<Codec> all_codecs() {
  return {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe};
}

std::vector<Variant> variants_of(Codec codec) {
  std::vector<Variant> out;
  for (int v = int(Variant::straightforward); v <= int(Variant::nlerp); ++v)
    if (variant_supports(codec, Variant(v))) out.push_back(Variant(v));
  return out;
}

std::vector<Isa> supported_isas() {
  std::vector<Isa> out;
  for (const Isa isa : {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512})
    if (isa_supported(isa)) out.push_back(isa);
  return out;
}

std::map<std::string, BenchInfo>& registry() {
  static std::map<std::string, BenchInfo> all;
  return all;
}

void set_pose_counters(benchmark::State& state, double poses_per_iteration, size_t joints) {
  using benchmark::Counter;
  const auto per_iteration = Counter::Flags(Counter::kIsIterationInvariantRate | Counter::kInvert);
  // value × iterations / seconds, inverted: seconds per pose (per joint); the
  // console shows them with SI prefixes ("39.4ns"), JSON in seconds.
  state.counters["per_pose"] = Counter(poses_per_iteration, per_iteration);
  state.counters["per_joint"] = Counter(poses_per_iteration * double(joints), per_iteration);
  state.counters["joints"] = Counter(double(joints));
}

}  // namespace vela::bench
