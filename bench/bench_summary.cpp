// The summary printed after the runs: for each clip and playback mode a table of
// codec/variant × ISA with each variant's speed against the scalar straightforward
// decoder and each ISA's against scalar (all from this run), the issue-5 goals,
// then the crowd, hierarchy and compression figures. Markdown, so it pastes into
// bench/README.md.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "bench/bench_common.h"

namespace vela::bench {
namespace {

// Per registered name: the medians of what each repetition measured.
struct Measured {
  BenchInfo info;
  double ns_per_pose = 0;
  double ns_per_joint = 0;
  double ns_per_iteration = 0;  // the benchmark's own time (CPU, or real for UseRealTime)
  std::map<std::string, double> counters;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double counter(const benchmark::BenchmarkReporter::Run& run, const char* name) {
  const auto it = run.counters.find(name);
  return it == run.counters.end() ? 0.0 : double(it->second.value);
}

std::vector<Measured> collect(const std::vector<benchmark::BenchmarkReporter::Run>& runs) {
  std::map<std::string, std::vector<const benchmark::BenchmarkReporter::Run*>> by_name;
  std::vector<std::string> order;
  for (const auto& run : runs) {
    if (run.run_type != benchmark::BenchmarkReporter::Run::RT_Iteration || run.error_occurred) continue;
    const std::string& name = run.run_name.function_name;
    if (!registry().count(name)) continue;
    if (by_name[name].empty()) order.push_back(name);
    by_name[name].push_back(&run);
  }
  std::vector<Measured> out;
  for (const std::string& name : order) {
    Measured m;
    m.info = registry()[name];
    std::vector<double> pose, joint, real;
    std::map<std::string, std::vector<double>> others;
    for (const auto* run : by_name[name]) {
      pose.push_back(counter(*run, "per_pose") * 1e9);
      joint.push_back(counter(*run, "per_joint") * 1e9);
      const double seconds =
          run->run_name.time_type.empty() ? run->cpu_accumulated_time : run->real_accumulated_time;
      real.push_back(seconds * 1e9 / double(std::max<int64_t>(run->iterations, 1)));
      for (const auto& [key, c] : run->counters) others[key].push_back(double(c.value));
    }
    m.ns_per_pose = median(pose);
    m.ns_per_joint = median(joint);
    m.ns_per_iteration = median(real);
    for (const auto& [key, values] : others) m.counters[key] = median(values);
    out.push_back(std::move(m));
  }
  return out;
}

using PlaybackKey = std::tuple<size_t, std::string, Codec, Variant, Isa>;  // clip, mode, codec, variant, isa

std::string fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v >= 100 ? "%.0f" : (v >= 10 ? "%.1f" : "%.2f"), v);
  return buf;
}

class Summary {
 public:
  explicit Summary(std::vector<Measured> measured, FILE* out) : all_(std::move(measured)), out_(out) {
    for (const Measured& m : all_)
      if (m.info.kind == "playback")
        playback_[{m.info.clip, m.info.mode, m.info.codec, m.info.variant, m.info.isa}] = &m;
  }

  void print() const {
    if (all_.empty()) return;
    std::fprintf(out_, "\n# vela_bench summary\n\n");
    std::fprintf(out_,
                 "Cells: time, then `×a` = speed-up against the scalar straightforward decoder (same clip, "
                 "mode and run; velocity_chained data for the expmap and keyframe codecs' rows when the "
                 "codec has no straightforward decoder; for the *_indexed and *_table modes, the same mode "
                 "without the SeekIndex or SegmentTable), `×b` = speed-up of this ISA against scalar for the "
                 "same decoder.\n");
    for (size_t clip = 0; clip < clips().size(); ++clip)
      for (const char* mode : {"sequential", "sequential_soa", "sequential_table", "sequential_table_soa",
                               "no_crossing", "no_crossing_soa", "random", "random_indexed", "random_table",
                               "cold", "cold_indexed", "cold_table"})
        print_playback(clip, mode);
    print_goals();
    print_others("crowd", "Crowd (1000 instances, 60 Hz each)");
    print_others("local_to_object", "Local-to-object, one whole pose (float)");
    print_others("compress", "Compression (0.01 units at 3 units, each codec's default decoder)");
  }

 private:
  const Measured* find(size_t clip, const std::string& mode, Codec codec, Variant variant, Isa isa) const {
    const auto it = playback_.find({clip, mode, codec, variant, isa});
    return it == playback_.end() ? nullptr : it->second;
  }

  // The scalar straightforward decoder of the same codec, else of velocity_chained, else
  // velocity; for the *_indexed and *_table modes, without the index or table (what
  // they gain).
  const Measured* baseline(size_t clip, const std::string& mode, Codec codec) const {
    std::string plain = mode.substr(0, mode.find("_indexed"));
    plain = plain.substr(0, plain.find("_table"));
    for (const Codec c : {codec, Codec::velocity_chained, Codec::velocity})
      if (const Measured* m = find(clip, plain, c, Variant::straightforward, Isa::scalar)) return m;
    return nullptr;
  }

  static bool per_joint(const std::string& mode) {
    return mode.rfind("sequential", 0) == 0 || mode.rfind("no_crossing", 0) == 0;
  }
  static double value(const Measured& m, const std::string& mode) {
    return per_joint(mode) ? m.ns_per_joint : m.ns_per_pose;
  }

  void print_playback(size_t clip, const std::string& mode) const {
    std::vector<std::pair<Codec, Variant>> rows;
    for (const Codec codec : all_codecs())
      for (const Variant variant : variants_of(codec))
        for (const Isa isa : supported_isas())
          if (find(clip, mode, codec, variant, isa)) {
            rows.emplace_back(codec, variant);
            break;
          }
    if (rows.empty()) return;
    std::fprintf(out_, "\n## %s, %s (%zu joints): %s\n\n| codec / variant |", clips()[clip].name.c_str(),
                 mode.c_str(), clips()[clip].raw.num_joints(),
                 per_joint(mode) ? "ns per joint" : "ns per pose");
    for (const Isa isa : supported_isas()) std::fprintf(out_, " %s |", isa_name(isa));
    std::fprintf(out_, "\n|---|");
    for (size_t i = 0; i < supported_isas().size(); ++i) std::fprintf(out_, "---|");
    std::fprintf(out_, "\n");
    for (const auto& [codec, variant] : rows) {
      std::fprintf(out_, "| %s / %s |", codec_name(codec), variant_name(variant));
      const Measured* base = baseline(clip, mode, codec);
      const Measured* scalar = find(clip, mode, codec, variant, Isa::scalar);
      for (const Isa isa : supported_isas()) {
        const Measured* m = find(clip, mode, codec, variant, isa);
        if (!m) {
          std::fprintf(out_, " — |");
          continue;
        }
        std::string cell = fixed(value(*m, mode));
        if (base) cell += " ×" + fixed(value(*base, mode) / value(*m, mode));
        if (scalar && isa != Isa::scalar) cell += " ×" + fixed(value(*scalar, mode) / value(*m, mode));
        std::fprintf(out_, " %s |", cell.c_str());
      }
      std::fprintf(out_, "\n");
    }
  }

  // The best decoder on `isa` in `mode` for the clip: the lowest time.
  const Measured* best(size_t clip, const std::string& mode, Isa isa) const {
    const Measured* out = nullptr;
    for (const auto& [key, m] : playback_)
      if (std::get<0>(key) == clip && std::get<1>(key) == mode && std::get<4>(key) == isa &&
          (!out || m->ns_per_pose < out->ns_per_pose))
        out = m;
    return out;
  }

  void print_goal(const char* what, const Measured* m, double figure, const char* unit, double goal) const {
    if (!m) return;
    std::fprintf(out_, "| %s | %s / %s / %s | %s %s | %s %s | %s |\n", what, codec_name(m->info.codec),
                 variant_name(m->info.variant), isa_name(m->info.isa), fixed(figure).c_str(), unit,
                 fixed(goal).c_str(), unit, figure <= goal ? "met" : "MISSED");
  }

  void print_goals() const {
    std::fprintf(out_,
                 "\n## Issue-5 goals, best decoder per clip\n\n| goal | best decoder | measured | goal | |\n"
                 "|---|---|---|---|---|\n");
    for (size_t clip = 0; clip < clips().size(); ++clip) {
      const std::string name = clips()[clip].name;
      const std::string seq = name + ": AVX-512 sequential", seq2 = name + ": AVX2 sequential";
      const std::string rnd = name + ": random access";
      if (const Measured* m = best(clip, "sequential", Isa::avx512))
        print_goal(seq.c_str(), m, m->ns_per_joint, "ns/joint", 1.0);
      if (const Measured* m = best(clip, "sequential", Isa::avx2))
        print_goal(seq2.c_str(), m, m->ns_per_joint, "ns/joint", 1.5);
      if (const Measured* m = best(clip, "random", supported_isas().back()))
        print_goal(rnd.c_str(), m, m->ns_per_pose, "ns/pose", 300.0);
      const std::string rnd_i = name + ": random access, velocity_chained with a SeekIndex";
      if (const Measured* m = best(clip, "random_indexed", supported_isas().back()))
        print_goal(rnd_i.c_str(), m, m->ns_per_pose, "ns/pose", 300.0);
      const std::string seq_t = name + ": AVX-512 sequential from a SegmentTable";
      if (const Measured* m = best(clip, "sequential_table", Isa::avx512))
        print_goal(seq_t.c_str(), m, m->ns_per_joint, "ns/joint", 1.0);
      const std::string seq_ts = name + ": AVX-512 sequential from a SegmentTable, PoseSoA";
      if (const Measured* m = best(clip, "sequential_table_soa", Isa::avx512))
        print_goal(seq_ts.c_str(), m, m->ns_per_joint, "ns/joint", 1.0);
      const std::string seq_t2 = name + ": AVX2 sequential from a SegmentTable";
      if (const Measured* m = best(clip, "sequential_table", Isa::avx2))
        print_goal(seq_t2.c_str(), m, m->ns_per_joint, "ns/joint", 1.5);
      const std::string rnd_t = name + ": random access from a SegmentTable";
      if (const Measured* m = best(clip, "random_table", supported_isas().back()))
        print_goal(rnd_t.c_str(), m, m->ns_per_pose, "ns/pose", 300.0);
      print_slowest_simd_ratio(clip);
    }
  }

  // "Every SIMD variant ≥ 10× the scalar straightforward decoder": the smallest ratio.
  void print_slowest_simd_ratio(size_t clip) const {
    const Measured* worst = nullptr;
    double worst_ratio = 0;
    for (const auto& [key, m] : playback_) {
      if (std::get<0>(key) != clip || std::get<1>(key) != "sequential" || std::get<4>(key) == Isa::scalar)
        continue;
      const Measured* base = baseline(clip, "sequential", std::get<2>(key));
      if (!base) continue;
      const double ratio = base->ns_per_pose / m->ns_per_pose;
      if (!worst || ratio < worst_ratio) worst = m, worst_ratio = ratio;
    }
    if (!worst) return;
    std::fprintf(out_,
                 "| %s: slowest SIMD decoder vs scalar straightforward (sequential) | %s / %s / %s | ×%s | "
                 "×10 | %s |\n",
                 clips()[clip].name.c_str(), codec_name(worst->info.codec), variant_name(worst->info.variant),
                 isa_name(worst->info.isa), fixed(worst_ratio).c_str(), worst_ratio >= 10 ? "met" : "MISSED");
  }

  void print_others(const std::string& kind, const char* title) const {
    bool header = false;
    for (const Measured& m : all_) {
      if (m.info.kind != kind) continue;
      if (!header) {
        std::fprintf(out_, "\n## %s\n\n", title);
        if (kind == "crowd")
          std::fprintf(
              out_, "| codec / variant / isa | threads | poses per s | ns per pose |\n|---|---|---|---|\n");
        else if (kind == "local_to_object")
          std::fprintf(out_, "| clip | ns per pose | ns per joint |\n|---|---|---|\n");
        else
          std::fprintf(out_,
                       "| clip | codec | ms | ratio | bytes | max error | key crossings per 60 Hz pose |\n"
                       "|---|---|---|---|---|---|---|\n");
        header = true;
      }
      const auto c = [&](const char* key) { return m.counters.count(key) ? m.counters.at(key) : 0.0; };
      if (kind == "crowd")
        std::fprintf(out_, "| %s%s / %s / %s | %u | %.3g | %s |\n", codec_name(m.info.codec),
                     m.info.mode == "sequential_table" ? " from a SegmentTable" : "",
                     variant_name(m.info.variant), isa_name(m.info.isa), m.info.threads, c("poses_per_s"),
                     fixed(m.ns_per_pose).c_str());
      else if (kind == "local_to_object")
        std::fprintf(out_, "| %s | %s | %s |\n", clips()[m.info.clip].name.c_str(),
                     fixed(m.ns_per_pose).c_str(), fixed(m.ns_per_joint).c_str());
      else
        std::fprintf(out_, "| %s | %s | %s | %s | %.0f | %.4g | %.2f |\n", clips()[m.info.clip].name.c_str(),
                     codec_name(m.info.codec), fixed(m.ns_per_iteration * 1e-6).c_str(),
                     fixed(c("ratio")).c_str(), c("bytes"), c("max_error"), c("crossings_per_pose"));
    }
  }

  std::vector<Measured> all_;
  FILE* out_;
  std::map<PlaybackKey, const Measured*> playback_;
};

std::unique_ptr<benchmark::BenchmarkReporter> make_display_reporter(const std::string& format) {
  if (format == "json") return std::make_unique<benchmark::JSONReporter>();
  if (format == "csv") {
    // Deprecated upstream, still what --benchmark_format=csv asks for.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
    return std::make_unique<benchmark::CSVReporter>();
#pragma GCC diagnostic pop
  }
  const bool color = isatty(STDOUT_FILENO);
  return std::make_unique<benchmark::ConsoleReporter>(color ? benchmark::ConsoleReporter::OO_Defaults
                                                            : benchmark::ConsoleReporter::OO_Tabular);
}

}  // namespace

SummaryReporter::SummaryReporter(const std::string& format)
    : inner_(make_display_reporter(format)), machine_readable_(format == "json" || format == "csv") {}

SummaryReporter::~SummaryReporter() = default;

bool SummaryReporter::ReportContext(const Context& context) { return inner_->ReportContext(context); }

void SummaryReporter::ReportRuns(const std::vector<Run>& runs) {
  inner_->ReportRuns(runs);
  runs_.insert(runs_.end(), runs.begin(), runs.end());
}

void SummaryReporter::Finalize() { inner_->Finalize(); }

void SummaryReporter::print_summary() const {
  std::fflush(stdout);
  Summary(collect(runs_), machine_readable_ ? stderr : stdout).print();
}

}  // namespace vela::bench
