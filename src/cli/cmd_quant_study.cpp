// `vela quant-study [--json] [--count N] [--seed S] [--data DIR] [--clip-stride K]`:
// how precise each rotation scheme is per bit.
//
// For total budgets of 16..48 bits per rotation (every 4 bits) it round-trips
// N uniform random rotations (Shoemake, fixed seed) and every animated rotation
// sample of the shared clips through each scheme, and reports the maximum and mean
// angle between the original and the decoded rotation. Bits are split per scheme:
// fixed4 budget/4 per component, smallest three (budget-2)/3 (plain rounding, and
// the precise encoder that searches the neighbouring codes), expmap3 budget/3,
// axis-angle the split of axis vs angle bits with the smallest maximum error on the
// first kSplitSearchCount random rotations (reported with the results).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/json.h"
#include "vela/error.h"
#include "vela/quantize.h"
#include "vela/raw_clip.h"
#include "vela/readers.h"

namespace vela::cli {
namespace {

constexpr int kMinBudget = 16, kMaxBudget = 48, kBudgetStep = 4;
constexpr size_t kSplitSearchCount = 20000;
constexpr uint64_t kMaxCount = 100'000'000;

enum class Kind { kFixed4, kSmallestThree, kSmallestThreePrecise, kExpmap3, kAxisAngle };

struct Scheme {
  Kind kind;
  int budget;    // the total the scheme was given
  int bits = 0;  // per component (axis component for axis-angle)
  int angle_bits = 0;

  const char* name() const {
    switch (kind) {
      case Kind::kFixed4:
        return "fixed4";
      case Kind::kSmallestThree:
        return "smallest_three";
      case Kind::kSmallestThreePrecise:
        return "smallest_three_precise";
      case Kind::kExpmap3:
        return "expmap3";
      case Kind::kAxisAngle:
        return "axis_angle";
    }
    return "?";
  }
  int bits_used() const {
    switch (kind) {
      case Kind::kFixed4:
        return 4 * bits;
      case Kind::kSmallestThree:
      case Kind::kSmallestThreePrecise:
        return 2 + 3 * bits;
      case Kind::kExpmap3:
        return 3 * bits;
      case Kind::kAxisAngle:
        return 2 * bits + angle_bits;
    }
    return 0;
  }
  Quatd round_trip(Quatd q) const {
    switch (kind) {
      case Kind::kFixed4:
        return quant::decode_quat_fixed4(quant::encode_quat_fixed4(q, bits), bits);
      case Kind::kSmallestThree:
        return quant::decode_smallest_three(quant::encode_smallest_three(q, bits), bits);
      case Kind::kSmallestThreePrecise:
        return quant::decode_smallest_three(quant::encode_smallest_three_precise(q, bits), bits);
      case Kind::kExpmap3:
        return quant::decode_expmap3(quant::encode_expmap3(q, bits), bits);
      case Kind::kAxisAngle:
        return quant::decode_axis_angle(quant::encode_axis_angle(q, bits, angle_bits), bits, angle_bits);
    }
    return q;
  }
};

struct Stats {
  double max_error = 0;
  double mean_error = 0;
};

Stats measure(const Scheme& scheme, const std::vector<Quatd>& rotations, size_t count) {
  count = std::min(count, rotations.size());
  Stats s;
  double sum = 0;
  for (size_t i = 0; i < count; ++i) {
    const double error = angle_between(rotations[i], scheme.round_trip(rotations[i]));
    s.max_error = std::max(s.max_error, error);
    sum += error;
  }
  s.mean_error = count ? sum / double(count) : 0.0;
  return s;
}

// Uniform random rotations (Shoemake 1992), from the raw 64-bit draws so that the
// set is the same with every standard library.
std::vector<Quatd> random_rotations(uint64_t count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&rng] { return double(rng() >> 11) * 0x1p-53; };
  std::vector<Quatd> out(count);
  for (Quatd& q : out) {
    const double u1 = uniform(), u2 = 2 * std::numbers::pi * uniform(), u3 = 2 * std::numbers::pi * uniform();
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    q = {a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)};
  }
  return out;
}

Scheme best_axis_angle_split(int budget, const std::vector<Quatd>& rotations) {
  Scheme best{Kind::kAxisAngle, budget};
  double best_max = INFINITY;
  for (int axis_bits = 4; axis_bits <= 24; ++axis_bits) {
    const int angle_bits = budget - 2 * axis_bits;
    if (angle_bits < 1 || angle_bits > 32) continue;
    const Scheme candidate{Kind::kAxisAngle, budget, axis_bits, angle_bits};
    const double max_error = measure(candidate, rotations, kSplitSearchCount).max_error;
    if (max_error < best_max) best = candidate, best_max = max_error;
  }
  return best;
}

std::vector<Scheme> schemes_for(int budget, const std::vector<Quatd>& random) {
  return {Scheme{Kind::kFixed4, budget, budget / 4}, Scheme{Kind::kSmallestThree, budget, (budget - 2) / 3},
          Scheme{Kind::kSmallestThreePrecise, budget, (budget - 2) / 3},
          Scheme{Kind::kExpmap3, budget, budget / 3}, best_axis_angle_split(budget, random)};
}

struct ClipSet {
  std::vector<Quatd> rotations;
  std::vector<std::string> files_read;
  std::vector<std::string> skipped;  // "file: reason"
};

// Every animated rotation sample of the clips (every `stride`-th with --clip-stride);
// files the readers reject (the ACL track lists) are listed as skipped.
ClipSet load_clip_rotations(const std::filesystem::path& data_dir, uint64_t stride) {
  ClipSet set;
  std::vector<std::string> files = files_with_suffix((data_dir / "acl").string(), ".acl.sjson");
  for (std::string& f : files_with_suffix((data_dir / "bvh").string(), ".bvh")) files.push_back(std::move(f));
  for (const std::string& file : files) {
    RawClip clip;
    try {
      clip = read_clip(file);
    } catch (const Error& e) {
      set.skipped.push_back(std::filesystem::path(file).filename().string() + ": " + e.what());
      continue;
    }
    set.files_read.push_back(std::filesystem::path(file).filename().string());
    for (size_t joint = 0; joint < clip.num_joints(); ++joint)
      if (clip.has_rotation[joint])
        for (size_t i = 0; i < clip.rotations[joint].size(); i += stride)
          set.rotations.push_back(normalize(clip.rotations[joint][i]));
  }
  return set;
}

std::filesystem::path data_dir_from(Args& args) {
  if (const auto dir = args.take_value("--data")) return *dir;
  if (const char* env = std::getenv("VELA_DATA_DIR"); env && *env) return env;
  return VELA_DEFAULT_DATA_DIR;
}

struct Row {
  Scheme scheme;
  Stats random, clips;
};

// Joins with `separator`, appending in place (GCC 12 warns falsely on chains of
// operator+ with literals under -Werror=restrict).
std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += items[i];
  }
  return out;
}

std::string split_text(const Scheme& s) {
  const std::string component = std::to_string(s.bits);
  switch (s.kind) {
    case Kind::kFixed4:
      return join({component, component, component, component}, "+");
    case Kind::kSmallestThree:
    case Kind::kSmallestThreePrecise:
      return join({"2", component, component, component}, "+");
    case Kind::kExpmap3:
      return join({component, component, component}, "+");
    case Kind::kAxisAngle:
      return join({component, component, std::to_string(s.angle_bits)}, "+");
  }
  return component;
}

std::string row_json(const Row& row, const Stats& stats) {
  JsonObject o;
  o.add("scheme", row.scheme.name()).add("bits", row.scheme.budget).add("bits_used", row.scheme.bits_used());
  if (row.scheme.kind == Kind::kAxisAngle)
    o.add("axis_bits", row.scheme.bits).add("angle_bits", row.scheme.angle_bits);
  else
    o.add("component_bits", row.scheme.bits);
  o.add("max_error", stats.max_error).add("mean_error", stats.mean_error);
  return o.str();
}

std::string string_array(const std::vector<std::string>& items) {
  std::vector<std::string> quoted;
  for (const std::string& item : items) quoted.push_back(json_string(item));
  std::string out = "[";
  out += join(quoted, ", ");
  out += "]";
  return out;
}

void print_json(const std::vector<Row>& rows, const ClipSet& clips, size_t random_count, uint64_t seed,
                uint64_t clip_stride) {
  std::vector<std::string> random, real;
  for (const Row& row : rows) {
    random.push_back(row_json(row, row.random));
    if (!clips.rotations.empty()) real.push_back(row_json(row, row.clips));
  }
  std::string random_json = "[", real_json = "[";
  random_json += join(random, ", ");
  random_json += "]";
  real_json += join(real, ", ");
  real_json += "]";
  JsonObject o;
  o.raw("random", random_json).raw("clips", real_json);
  o.add("rotations_random", double(random_count)).add("rotations_clips", double(clips.rotations.size()));
  o.add("seed", double(seed))
      .add("clip_stride", double(clip_stride))
      .add("error", "angle between original and decoded rotation, radians");
  o.raw("clip_files", string_array(clips.files_read)).raw("skipped_files", string_array(clips.skipped));
  std::printf("%s\n", o.str().c_str());
}

void print_table(const std::vector<Row>& rows, const ClipSet& clips, size_t random_count, uint64_t seed) {
  std::printf("rotation quantization study: angle between original and decoded rotation (radians)\n");
  std::printf(
      "random: %zu uniform rotations (seed %llu); clips: %zu animated rotation samples from %zu files\n",
      random_count, static_cast<unsigned long long>(seed), clips.rotations.size(), clips.files_read.size());
  for (const std::string& s : clips.skipped) std::printf("  skipped %s\n", s.c_str());
  std::printf("\n%6s  %-22s %-12s %4s  %11s %11s  %11s %11s\n", "budget", "scheme", "split", "used",
              "random max", "random mean", "clips max", "clips mean");
  int last_budget = 0;
  for (const Row& r : rows) {
    if (last_budget && r.scheme.budget != last_budget) std::printf("\n");
    last_budget = r.scheme.budget;
    std::printf("%6d  %-22s %-12s %4d  %11.4e %11.4e", r.scheme.budget, r.scheme.name(),
                split_text(r.scheme).c_str(), r.scheme.bits_used(), r.random.max_error, r.random.mean_error);
    if (clips.rotations.empty())
      std::printf("  %11s %11s\n", "-", "-");
    else
      std::printf("  %11.4e %11.4e\n", r.clips.max_error, r.clips.mean_error);
  }
}

int run_quant_study(Args& args) {
  const bool json = args.take_flag("--json");
  const uint64_t count = args.take_whole("--count", 1, kMaxCount).value_or(1'000'000);
  const uint64_t seed = args.take_whole("--seed", 0, ~uint64_t(0)).value_or(1);
  const uint64_t clip_stride = args.take_whole("--clip-stride", 1, kMaxCount).value_or(1);
  const std::filesystem::path data_dir = data_dir_from(args);
  args.finish();

  const std::vector<Quatd> random = random_rotations(count, seed);
  const ClipSet clips = load_clip_rotations(data_dir, clip_stride);
  if (clips.files_read.empty())
    std::fprintf(stderr, "vela quant-study: warning: no clips found under '%s' (set VELA_DATA_DIR)\n",
                 data_dir.string().c_str());
  std::vector<Row> rows;
  for (int budget = kMinBudget; budget <= kMaxBudget; budget += kBudgetStep) {
    for (const Scheme& scheme : schemes_for(budget, random)) {
      rows.push_back({scheme, measure(scheme, random, random.size()),
                      measure(scheme, clips.rotations, clips.rotations.size())});
    }
  }
  if (json)
    print_json(rows, clips, random.size(), seed, clip_stride);
  else
    print_table(rows, clips, random.size(), seed);
  return 0;
}

const Register kQuantStudy("quant-study",
                           "quant-study [--json] [--count N] [--seed S] [--data DIR] [--clip-stride K]   "
                           "rotation schemes' max/mean error per bit budget",
                           run_quant_study);

}  // namespace
}  // namespace vela::cli
