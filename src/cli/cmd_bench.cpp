// `vela bench FILE.vela [--isa all|X] [--variant all|V] [--mode all|M] [--repetitions N] [--poses N]
// [--layout transforms|soa] [--seek-index K | --segment-table] [--wall] [--json]`: a quick, honest playback
// measurement on the user's own clip (see vela/playback_timing.h): warm-up, repeated batches, the median and
// the spread of ns per pose and per joint.
//
// Defaults: the instruction set vela would dispatch to ($VELA_ISA or the widest) and
// the decoder the clip was compressed for; `all` measures every supported one.
// Times are thread CPU time (a busy machine's preemptions do not count), or wall
// time with --wall. `--poses N` times exactly one batch of N poses after a one-pose
// (cold: one pool) warm-up, for instruction counting under valgrind --tool=callgrind
// (see tools/callgrind_pose.sh; timings there mean nothing). `--seek-index K` gives
// every context a SeekIndex of the clip, kept every K keys (vela/seek_index.h);
// `--segment-table` plays every context from a SegmentTable of the clip, one for each
// decoder variant measured (vela/segment_table.h).
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/json.h"
#include "vela/error.h"
#include "vela/playback_timing.h"
#include "vela/runtime.h"
#include "vela/seek_index.h"
#include "vela/segment_table.h"
#include "vela/vela_file.h"

namespace vela::cli {
namespace {

std::vector<Isa> chosen_isas(const std::string& text, std::vector<std::string>& skipped) {
  if (text.empty()) return {default_isa()};
  if (text != "all") {
    const Isa isa = parse_isa(text);
    if (!isa_supported(isa))
      throw Error(std::string("instruction set ") + isa_name(isa) + " is not supported by this CPU/OS");
    return {isa};
  }
  std::vector<Isa> out;
  for (const Isa isa : {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512}) {
    if (isa_supported(isa))
      out.push_back(isa);
    else
      skipped.push_back(isa_name(isa));
  }
  return out;
}

std::vector<Variant> chosen_variants(const std::string& text, const CompressedClip& clip) {
  if (text.empty()) return {clip.variant};
  if (text != "all") {
    const Variant variant = parse_variant(text);
    if (!variant_supports(clip.codec, variant))
      throw Error(std::string("variant ") + variant_name(variant) + " cannot play codec " +
                  codec_name(clip.codec));
    return {variant};
  }
  std::vector<Variant> out;
  for (int v = int(Variant::straightforward); v <= int(Variant::nlerp); ++v)
    if (variant_supports(clip.codec, Variant(v))) out.push_back(Variant(v));
  return out;
}

std::vector<PlaybackMode> chosen_modes(const std::string& text) {
  if (text.empty() || text == "all")
    return {PlaybackMode::sequential, PlaybackMode::random, PlaybackMode::cold};
  return {parse_playback_mode(text)};
}

// A whole number in [1, max] given as `name N`, or nothing if the option is absent.
std::optional<uint32_t> whole_number(Args& args, const std::string& name, uint32_t max) {
  const std::optional<uint64_t> value = args.take_whole(name, 1, max);
  return value ? std::optional<uint32_t>(uint32_t(*value)) : std::nullopt;
}

// The SegmentTable of each decoder variant measured (--segment-table).
using Tables = std::map<Variant, SegmentTable>;

std::string result_json(const PlaybackTiming& t, const Tables& tables) {
  JsonObject o;
  o.add("isa", isa_name(t.isa))
      .add("variant", variant_name(t.variant))
      .add("mode", playback_mode_name(t.mode))
      .add("ns_per_pose", t.ns_per_pose)
      .add("ns_per_joint", t.ns_per_joint)
      .add("joints", double(t.joints))
      .add("ns_per_pose_min", t.ns_per_pose_min)
      .add("ns_per_pose_max", t.ns_per_pose_max)
      .add("spread", t.spread)
      .add("repetitions", double(t.repetitions))
      .add("poses_per_repetition", double(t.poses_per_repetition))
      .add("warmup_poses", double(t.warmup_poses))
      .add("clock", t.clock == TimingClock::wall ? "wall" : "thread_cpu")
      .add("layout", t.layout == PoseLayout::soa ? "soa" : "transforms")
      .add("seek_index_keys", double(t.seek_index_keys))
      .add_bool("segment_table", t.segment_table)
      .add("segment_table_bytes", t.segment_table ? double(tables.at(t.variant).bytes()) : 0.0);
  if (!t.note.empty()) o.add("note", t.note);
  return o.str();
}

void print_table(const std::string& path, const CompressedClip& clip, const SeekIndex* index,
                 const Tables& tables, const std::vector<PlaybackTiming>& results,
                 const std::vector<std::string>& skipped) {
  const bool wall = !results.empty() && results.front().clock == TimingClock::wall;
  std::printf("%s: clip '%s', %zu joints, codec %s, %.6g s at %g Hz; median of %u batches, %s time\n",
              path.c_str(), clip.name.c_str(), clip.num_joints(), codec_name(clip.codec), clip.duration(),
              clip.sample_rate, results.empty() ? 0u : results.front().repetitions,
              wall ? "wall" : "thread CPU");
  if (index)
    std::printf("seek index: every %u keys, %zu snapshots, %zu bytes\n", index->every_keys(),
                index->snapshots(), index->bytes());
  for (const auto& [variant, table] : tables)
    std::printf("segment table for %s: %zu segments, %zu bytes (the clip's payload: %zu bytes)\n",
                variant_name(variant), table.segments(), table.bytes(), clip.payload.size());
  std::printf("%-7s %-16s %-11s %12s %12s %8s\n", "isa", "variant", "mode", "ns/pose", "ns/joint", "IQR");
  for (const PlaybackTiming& t : results)
    std::printf("%-7s %-16s %-11s %12.1f %12.3f %7.1f%%\n", isa_name(t.isa), variant_name(t.variant),
                playback_mode_name(t.mode), t.ns_per_pose, t.ns_per_joint, 100 * t.spread);
  for (const std::string& isa : skipped) std::printf("(%s: not supported here, skipped)\n", isa.c_str());
  for (const PlaybackTiming& t : results)
    if (t.mode == PlaybackMode::cold) {
      std::printf("cold: %s\n", t.note.c_str());
      break;
    }
}

int run_bench(Args& args) {
  const bool json = args.take_flag("--json");
  const std::string isa_text = args.take_value("--isa").value_or("");
  const std::string variant_text = args.take_value("--variant").value_or("");
  const std::string mode_text = args.take_value("--mode").value_or("");
  const bool wall = args.take_flag("--wall");
  const std::string layout = args.take_value("--layout").value_or("transforms");
  if (layout != "transforms" && layout != "soa")
    throw Error("option --layout: '" + layout + "' is not transforms or soa");
  const std::optional<uint32_t> poses = whole_number(args, "--poses", 1000000000);
  const uint32_t repetitions = whole_number(args, "--repetitions", 100000).value_or(11);
  const std::optional<uint32_t> seek_keys = whole_number(args, "--seek-index", 1000000);
  const bool with_table = args.take_flag("--segment-table");
  if (seek_keys && with_table) throw Error("options --seek-index and --segment-table: give one, not both");
  const std::string path = args.take_positional("FILE.vela");
  args.finish();

  const CompressedClip clip = load_vela(path);
  std::vector<std::string> skipped;
  const std::vector<Isa> isas = chosen_isas(isa_text, skipped);
  const std::vector<Variant> variants = chosen_variants(variant_text, clip);
  const std::vector<PlaybackMode> modes = chosen_modes(mode_text);
  std::optional<SeekIndex> index;
  if (seek_keys) index.emplace(clip, *seek_keys);
  Tables tables;
  if (with_table)
    for (const Variant variant : variants) tables.try_emplace(variant, clip, variant);

  PlaybackTimingSettings settings;
  settings.repetitions = repetitions;
  settings.clock = wall ? TimingClock::wall : TimingClock::thread_cpu;
  settings.layout = layout == "soa" ? PoseLayout::soa : PoseLayout::transforms;
  settings.seek_index = index ? &*index : nullptr;
  if (poses) {  // exactly one batch of `poses`, for instruction counting
    settings.repetitions = 1;
    settings.min_batch_poses = *poses;
    settings.min_batch_seconds = 0;
    settings.warmup_seconds = 0;
  }
  std::vector<PlaybackTiming> results;
  for (const Isa isa : isas)
    for (const Variant variant : variants)
      for (const PlaybackMode mode : modes) {
        settings.isa = isa;
        settings.variant = variant;
        settings.segment_table = with_table ? &tables.at(variant) : nullptr;
        settings.mode = mode;
        results.push_back(time_playback(clip, settings));
      }

  if (!json) {
    print_table(path, clip, settings.seek_index, tables, results, skipped);
    return 0;
  }
  std::string list;
  for (const PlaybackTiming& t : results) list += (list.empty() ? "" : ", ") + result_json(t, tables);
  std::string skipped_list;
  for (const std::string& isa : skipped)
    skipped_list += (skipped_list.empty() ? "" : ", ") + json_string(isa);
  JsonObject o;
  o.add("file", path)
      .add("clip", clip.name)
      .add("codec", codec_name(clip.codec))
      .add("joints", double(clip.num_joints()))
      .add("dispatch", isa_name(default_isa()))
      .raw("unsupported_isas", "[" + skipped_list + "]")
      .add("seek_index_keys", index ? double(index->every_keys()) : 0.0)
      .add("seek_index_bytes", index ? double(index->bytes()) : 0.0)
      .raw("results", "[" + list + "]");
  std::printf("%s\n", o.str().c_str());
  return 0;
}

const Register kBench("bench",
                      "bench FILE.vela [--isa all|ISA] [--variant all|V] [--mode all|sequential|random|cold] "
                      "[--layout transforms|soa] [--repetitions N] [--poses N] [--seek-index K | "
                      "--segment-table] [--wall] [--json]   "
                      "playback speed: median and spread",
                      run_bench);

}  // namespace
}  // namespace vela::cli
