// Shared state of the vela benchmark suite: the clips, their compressed forms
// (compressed once per codec, on first use, then cached), the codec / variant /
// ISA lists, and a registry of what each benchmark measures (for the summary).
#pragma once

#include <benchmark/benchmark.h>

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vela/compress.h"
#include "vela/compressed_clip.h"
#include "vela/raw_clip.h"
#include "vela/runtime.h"

namespace vela::bench {

struct BenchClip {
  std::string name;  // "104_30", "131_01", "synthetic_256"
  RawClip raw;
  bool synthetic = false;
};

// Quick (smoke) mode: fewer clips and fewer compression iterations. On when
// $VELA_BENCH_QUICK is set to anything but "0", or --benchmark_min_time < 0.01.
bool quick_mode();
void set_quick_mode(bool quick);

// Loads the shared clips ($VELA_DATA_DIR, else VELA_DEFAULT_DATA_DIR) and makes the
// synthetic ones; says on stderr what is missing and carries on without it.
void load_clips();
const std::vector<BenchClip>& clips();

// The clip compressed with `codec` (its default variant, 0.01 units at 3 units),
// compressed on first use. Throws vela::Error if compression fails.
const CompressResult& compressed(size_t clip_index, Codec codec);

std::vector<Codec> all_codecs();
std::vector<Variant> variants_of(Codec codec);
std::vector<Isa> supported_isas();  // in order scalar → avx512, only those this machine runs

// What a benchmark measures, keyed by its registered name.
struct BenchInfo {
  std::string kind;  // "playback", "crowd", "local_to_object", "compress"
  std::string mode;  // playback: sequential, sequential_soa, random, cold
  size_t clip = 0;
  Codec codec = Codec::velocity;
  Variant variant = Variant::straightforward;
  Isa isa = Isa::scalar;
  unsigned threads = 1;
};
std::map<std::string, BenchInfo>& registry();

// Poses per iteration → counters per_pose and per_joint: seconds of the
// benchmark's time (CPU time of the benchmark thread; real time for the crowd)
// per pose and per joint (inverted iteration-invariant rates).
void set_pose_counters(benchmark::State& state, double poses_per_iteration, size_t joints);

// Registration, one function per benchmark file.
void register_playback_benchmarks();
void register_crowd_benchmarks();
void register_local_to_object_benchmarks();
void register_compression_benchmarks();

// Collects every run and prints the ratio tables at the end (bench_summary.cpp).
class SummaryReporter : public benchmark::BenchmarkReporter {
 public:
  explicit SummaryReporter(const std::string& format);
  ~SummaryReporter() override;
  bool ReportContext(const Context& context) override;
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;
  // Ratio tables in Markdown, to stdout (stderr when the display format is JSON or CSV).
  void print_summary() const;

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
  bool machine_readable_ = false;
  std::vector<Run> runs_;
};

}  // namespace vela::bench
