// `vela validate FILE.vela --source IN [--json] [--random N]`: every available ISA ×
// every decoder variant of the clip's codec, against the double-precision reference
// (max_angle, max_translation over every source sample and N random times) and
// against the source clip (ACL's error metric with the clip's shell distance).
#include <cmath>
#include <cstdio>
#include <string>

#include "cli/command.h"
#include "cli/json.h"
#include "vela/error.h"
#include "vela/readers.h"
#include "vela/runtime.h"
#include "vela/validation.h"
#include "vela/vela_file.h"

namespace vela::cli {
namespace {

int run_validate(Args& args) {
  const bool json = args.take_flag("--json");
  const std::optional<std::string> source_path = args.take_value("--source");
  const double random = args.take_double("--random", 256);
  const std::string path = args.take_positional("FILE.vela");
  args.finish();
  if (!source_path) throw Error("validate needs --source IN (the clip that was compressed)");
  if (!(random >= 0 && random <= 1e6 && random == std::floor(random)))
    throw Error("--random must be a whole number of times in [0, 1000000]");
  const CompressedClip clip = load_vela(path);
  const RawClip source = read_clip(*source_path);
  if (source.num_joints() != clip.num_joints())
    throw Error(*source_path + ": " + std::to_string(source.num_joints()) + " joints, " + path + " has " +
                std::to_string(clip.num_joints()));
  ValidationSettings settings;
  settings.random_times = uint32_t(random);
  const std::vector<ValidationResult> results = validate_runtime(clip, &source, settings);
  const Isa dispatch = default_isa();
  if (json) {
    std::string list;
    for (const ValidationResult& r : results) {
      JsonObject o;
      o.add("isa", isa_name(r.isa))
          .add("variant", variant_name(r.variant))
          .add("max_angle", r.max_angle)
          .add("max_translation", r.max_translation)
          .add("max_error_vs_source", r.max_error_vs_source)
          .add("angle_bound", variant_angle_bound(r.variant))
          .add_bool("within_bound", r.max_angle <= variant_angle_bound(r.variant));
      list += (list.empty() ? "" : ", ") + o.str();
    }
    JsonObject top;
    top.add("file", path)
        .add("codec", codec_name(clip.codec))
        .add("compressed_for", variant_name(clip.variant))
        .add("error_tolerance", clip.error_tolerance)
        .add("dispatch", isa_name(dispatch))
        .raw("results", "[" + list + "]");
    std::printf("%s\n", top.str().c_str());
  } else {
    std::printf("%s: codec %s, compressed for %s (tolerance %g), dispatch %s\n", path.c_str(),
                codec_name(clip.codec), variant_name(clip.variant), clip.error_tolerance, isa_name(dispatch));
    std::printf("  %-7s %-16s %12s %15s %15s\n", "isa", "variant", "max_angle", "max_translation",
                "vs_source");
    for (const ValidationResult& r : results)
      std::printf("  %-7s %-16s %12.3g %15.3g %15.4g%s\n", isa_name(r.isa), variant_name(r.variant),
                  r.max_angle, r.max_translation, r.max_error_vs_source,
                  r.max_angle <= variant_angle_bound(r.variant) ? "" : "  (above the variant's bound)");
  }
  for (const ValidationResult& r : results)
    if (!(r.max_angle <= variant_angle_bound(r.variant))) return 1;
  return 0;
}

const Register kValidate("validate",
                         "validate FILE.vela --source IN [--json] [--random N]   every ISA x variant vs the "
                         "reference and the source",
                         run_validate);

}  // namespace
}  // namespace vela::cli
