// vela_bench: Google Benchmark suite of the vela runtime and compressor, with a
// summary of ratios at the end (see bench/README.md).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench/bench_common.h"

namespace {

// Smoke mode: $VELA_BENCH_QUICK (anything but "0"), or a tiny --benchmark_min_time as CI passes.
bool wants_quick_mode(int argc, char** argv) {
  if (const char* env = std::getenv("VELA_BENCH_QUICK"); env && *env) return std::strcmp(env, "0") != 0;
  const std::string flag = "--benchmark_min_time=";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind(flag, 0) == 0) return std::atof(arg.c_str() + flag.size()) < 0.01;
  }
  return false;
}

std::string display_format(int argc, char** argv) {
  const std::string flag = "--benchmark_format=";
  std::string format = "console";
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind(flag, 0) == 0) format = argv[i] + flag.size();
  return format;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vela::bench;
  set_quick_mode(wants_quick_mode(argc, argv));
  const std::string format = display_format(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  load_clips();
  std::string isas;
  for (const vela::Isa isa : supported_isas())
    isas += std::string(isas.empty() ? "" : ",") + vela::isa_name(isa);
  benchmark::AddCustomContext("vela_isas", isas);
  benchmark::AddCustomContext("vela_quick_mode", quick_mode() ? "yes" : "no");
  std::fprintf(stderr, "vela_bench: %zu clips, ISAs %s%s\n", clips().size(), isas.c_str(),
               quick_mode() ? ", quick (smoke) mode" : "");

  register_playback_benchmarks();
  register_crowd_benchmarks();
  register_local_to_object_benchmarks();
  register_compression_benchmarks();

  SummaryReporter reporter(format);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_summary();
  benchmark::Shutdown();
  return 0;
}
