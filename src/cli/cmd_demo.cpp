// `vela demo`: the main job in one command — compress a real clip, check that it
// loads back bit-exactly, validate every ISA × variant against the scalar
// reference, and print size, error and sampling speed. Every figure printed is
// computed here, in this run.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "cli/command.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/playback_timing.h"
#include "vela/readers.h"
#include "vela/runtime.h"
#include "vela/segment_table.h"
#include "vela/synthetic.h"
#include "vela/validation.h"
#include "vela/vela_file.h"

namespace vela::cli {
namespace {

std::string data_dir() {
  if (const char* env = std::getenv("VELA_DATA_DIR"); env && *env) return env;
  return VELA_DEFAULT_DATA_DIR;
}

// The real clip to use, or a synthetic one (saying which).
RawClip demo_clip(const std::string& requested) {
  if (!requested.empty()) {
    std::printf("clip: %s\n", requested.c_str());
    return read_clip(requested);
  }
  const std::filesystem::path path = std::filesystem::path(data_dir()) / "acl" / "49_09.acl.sjson";
  if (std::filesystem::exists(path)) {
    std::printf("clip: %s (real CMU motion capture, from VELA_DATA_DIR=%s)\n", path.string().c_str(),
                data_dir().c_str());
    return read_clip(path.string());
  }
  std::printf("clip: no shared data at '%s' (set VELA_DATA_DIR): using a built-in synthetic clip\n",
              data_dir().c_str());
  return make_synthetic_clip({});
}

void print_compression(const RawClip& clip, const CompressResult& r, uint64_t file_bytes) {
  const ErrorReport& e = r.error;
  std::printf("\ncompression (%s, decoder %s, tolerance %.4g at shell %.3g)\n", codec_name(r.clip.codec),
              variant_name(r.clip.variant), r.clip.error_tolerance, r.clip.shell_distance);
  std::printf("  joints %zu, samples %u at %.6g Hz, duration %.3f s\n", clip.num_joints(), clip.num_samples,
              clip.sample_rate, clip.duration());
  std::printf("  raw %llu B -> compressed %llu B (file %llu B): ratio %.2f:1\n",
              (unsigned long long)r.raw_bytes, (unsigned long long)r.compressed_bytes,
              (unsigned long long)file_bytes, double(r.raw_bytes) / double(r.compressed_bytes));
  const std::string worst = e.worst_joint >= 0 ? clip.skeleton.names[size_t(e.worst_joint)] : "-";
  std::printf("  error vs source: max %.6g (joint %s at %.4f s), mean %.3g; %llu keys; %.2f s\n", e.max_error,
              worst.c_str(), e.worst_time, e.mean_error, (unsigned long long)r.clip.total_keys(), r.seconds);
}

// Saves, loads and checks that the loaded clip samples bit-for-bit like the original.
uint64_t check_round_trip(const CompressedClip& clip) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "vela_demo.vela";
  save_vela(path.string(), clip);
  const uint64_t bytes = std::filesystem::file_size(path);
  const CompressedClip loaded = load_vela(path.string());
  std::filesystem::remove(path);
  Context a(clip), b(loaded);
  std::vector<Transformf> pa(clip.num_joints()), pb(clip.num_joints());
  for (uint32_t i = 0; i < clip.num_samples; ++i) {
    sample(a, i / clip.sample_rate, pa);
    sample(b, i / clip.sample_rate, pb);
    if (std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(Transformf)) != 0)
      throw Error("demo: the saved and reloaded clip does not sample identically (sample " +
                  std::to_string(i) + ")");
  }
  return bytes;
}

void print_round_trip(const CompressedClip& clip, uint64_t file_bytes) {
  std::printf("\nfile: saved %llu B, loaded back, samples bit-identical at all %u source samples\n",
              (unsigned long long)file_bytes, clip.num_samples);
}

bool print_validation(const CompressedClip& clip, const RawClip& source) {
  std::printf(
      "\nvalidation against the double-precision reference (every source sample + 256 random times)\n");
  std::printf("  %-7s %-16s %12s %12s %10s %14s\n", "isa", "variant", "max_angle", "bound", "max_transl",
              "error_vs_src");
  bool all_pass = true;
  for (const ValidationResult& r : validate_runtime(clip, &source)) {
    const bool pass = r.max_angle <= variant_angle_bound(r.variant);
    all_pass = all_pass && pass;
    std::printf("  %-7s %-16s %12.3g %12.3g %10.3g %14.6g %s\n", isa_name(r.isa), variant_name(r.variant),
                r.max_angle, variant_angle_bound(r.variant), r.max_translation, r.max_error_vs_source,
                pass ? "ok" : "OUT OF BOUND");
  }
  return all_pass;
}

PlaybackTiming time_sequential(const CompressedClip& clip, Isa isa, Variant variant) {
  PlaybackTimingSettings settings;
  settings.isa = isa;
  settings.variant = variant;
  return time_playback(clip, settings);
}

void print_speed(const CompressedClip& clip) {
  std::printf("\nsampling speed (whole local transform, sequential 60 Hz looping, median of repetitions)\n");
  const bool velocity = clip.codec == Codec::velocity || clip.codec == Codec::velocity_chained;
  const PlaybackTiming base =
      time_sequential(clip, Isa::scalar, velocity ? Variant::straightforward : clip.variant);
  for (const Isa isa : {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512}) {
    if (!isa_supported(isa)) {
      std::printf("  %-7s not supported by this CPU/OS: skipped\n", isa_name(isa));
      continue;
    }
    const PlaybackTiming t = time_sequential(clip, isa, clip.variant);
    std::printf("  %-7s %-16s %8.1f ns/pose %7.2f ns/joint (spread %4.1f%%)  %5.1fx scalar %s\n",
                isa_name(isa), variant_name(clip.variant), t.ns_per_pose, t.ns_per_joint, 100 * t.spread,
                base.ns_per_pose / t.ns_per_pose, variant_name(base.variant));
  }
}

PlaybackTiming time_mode(const CompressedClip& clip, PlaybackMode mode, const SegmentTable* table) {
  PlaybackTimingSettings settings;
  settings.isa = default_isa();
  settings.variant = clip.variant;
  settings.mode = mode;
  settings.segment_table = table;
  return time_playback(clip, settings);
}

// The opt-in SegmentTable: the same bits at a time inside each source frame interval,
// forward, its memory, and the speed it buys on the default ISA.
void print_segment_table(const CompressedClip& clip, uint64_t file_bytes) {
  const SegmentTable table(clip);
  Context plain(clip), tabled(table);
  std::vector<Transformf> a(clip.num_joints()), b(clip.num_joints());
  for (uint32_t i = 0; i < clip.num_samples; ++i) {
    const double t = (i + 0.5) / clip.sample_rate;
    sample(plain, t, a);
    sample(tabled, t, b);
    if (std::memcmp(a.data(), b.data(), a.size() * sizeof(Transformf)) != 0)
      throw Error("demo: a context playing from the segment table samples other bits (sample " +
                  std::to_string(i) + ")");
  }
  std::printf(
      "\nfrom a SegmentTable (every segment decoded once; %zu B in memory, %.1fx the file): the "
      "same bits inside each of the %u source frame intervals; %s, %s:\n",
      table.bytes(), double(table.bytes()) / double(file_bytes), clip.num_samples, isa_name(default_isa()),
      variant_name(clip.variant));
  for (const PlaybackMode mode : {PlaybackMode::sequential, PlaybackMode::random}) {
    const PlaybackTiming without = time_mode(clip, mode, nullptr), with = time_mode(clip, mode, &table);
    std::printf("  %-10s %9.1f ns/pose without, %9.1f with: %5.1fx\n", playback_mode_name(mode),
                without.ns_per_pose, with.ns_per_pose, without.ns_per_pose / with.ns_per_pose);
  }
}

int run_demo(Args& args) {
  const std::string clip_path = args.take_value("--clip").value_or("");
  args.finish();
  const RawClip source = demo_clip(clip_path);
  const CompressResult result = compress(source, CompressSettings{});
  const uint64_t file_bytes = check_round_trip(result.clip);
  print_compression(source, result, file_bytes);
  print_round_trip(result.clip, file_bytes);
  const bool valid = print_validation(result.clip, source);
  print_speed(result.clip);
  print_segment_table(result.clip, file_bytes);
  std::printf("\ndefault ISA here: %s\n", isa_name(default_isa()));
  if (!valid) std::printf("\nvalidation FAILED: a path is outside its documented bound\n");
  return valid ? 0 : 1;
}

const Register registered("demo", "demo [--clip FILE]", run_demo);

}  // namespace
}  // namespace vela::cli
