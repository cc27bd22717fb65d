// `vela compress IN -o OUT.vela [--codec C] [--decoder VARIANT] [--error E] [--shell D]
//  [--anchor-keys N] [--anchor-seconds S] [--json]`: compress a clip within an error
// bound and write it as a .vela file. The anchor options (velocity-chained) trade size
// for the length of a seek (vela/compress.h).
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "cli/command.h"
#include "cli/json.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/readers.h"
#include "vela/vela_file.h"

namespace vela::cli {
namespace {

// True if both paths name the same file (or would, once `output` exists).
bool same_file(const std::string& input, const std::string& output) {
  std::error_code ec;
  if (std::filesystem::exists(output, ec) && std::filesystem::equivalent(input, output, ec)) return true;
  const auto a = std::filesystem::weakly_canonical(input, ec);
  const auto b = std::filesystem::weakly_canonical(output, ec);
  return !ec && a == b;
}

int run_compress(Args& args) {
  const bool json = args.take_flag("--json");
  const auto output = args.take_value("-o");
  CompressSettings settings;
  if (const auto codec = args.take_value("--codec")) settings.codec = parse_codec(*codec);
  settings.variant = default_variant(settings.codec);
  if (const auto variant = args.take_value("--decoder")) settings.variant = parse_variant(*variant);
  settings.error = args.take_double("--error", settings.error);
  settings.shell = args.take_double("--shell", settings.shell);
  settings.anchor_keys =
      uint32_t(args.take_whole("--anchor-keys", 1, 1000000).value_or(settings.anchor_keys));
  settings.anchor_seconds = args.take_double("--anchor-seconds", settings.anchor_seconds);
  if (!(settings.anchor_seconds > 0)) throw Error("option --anchor-seconds: must be more than 0 seconds");
  const std::string input = args.take_positional("input clip");
  args.finish();
  if (!output) throw Error("missing -o OUT.vela");
  if (same_file(input, *output))
    throw Error("output '" + *output + "' is the input file: refusing to overwrite it");

  const RawClip source = read_clip(input);
  const CompressResult result = compress(source, settings);
  save_vela(*output, result.clip);
  const uint64_t file_bytes = std::filesystem::file_size(*output);
  const double ratio = double(result.raw_bytes) / double(result.compressed_bytes);
  const std::string worst_joint =
      result.error.worst_joint >= 0 ? source.skeleton.names[size_t(result.error.worst_joint)] : std::string();
  if (json) {
    JsonObject o;
    o.add("input", input).add("output", *output).add("codec", codec_name(settings.codec));
    o.add("variant", variant_name(settings.variant))
        .add("error", settings.error)
        .add("shell", settings.shell)
        .add("anchor_keys", double(settings.anchor_keys))
        .add("anchor_seconds", settings.anchor_seconds);
    o.add("raw_bytes", double(result.raw_bytes)).add("compressed_bytes", double(result.compressed_bytes));
    o.add("file_bytes", double(file_bytes)).add("ratio", ratio);
    o.add("max_error", result.error.max_error).add("mean_error", result.error.mean_error);
    o.add("worst_joint", worst_joint).add("worst_time", result.error.worst_time);
    o.add("keys", double(result.clip.total_keys())).add("seconds", result.seconds);
    std::printf("%s\n", o.str().c_str());
  } else {
    std::printf("%s -> %s: %s (%s), %llu -> %llu bytes (%.2f:1), file %llu bytes\n", input.c_str(),
                output->c_str(), codec_name(settings.codec), variant_name(settings.variant),
                (unsigned long long)result.raw_bytes, (unsigned long long)result.compressed_bytes, ratio,
                (unsigned long long)file_bytes);
    std::printf("max error %.6g (joint '%s' at %.4g s), mean %.3g, %llu keys, %.3f s\n",
                result.error.max_error, worst_joint.c_str(), result.error.worst_time, result.error.mean_error,
                (unsigned long long)result.clip.total_keys(), result.seconds);
  }
  return 0;
}

const Register kRegister("compress",
                         "compress IN -o OUT.vela [--codec velocity|velocity-chained|expmap|keyframe] "
                         "[--decoder VARIANT] [--error E] [--shell D] [--anchor-keys N] [--anchor-seconds S] "
                         "[--json]",
                         run_compress);

}  // namespace
}  // namespace vela::cli
