// `vela sample FILE.vela --time T [--isa X] [--variant V] [--json]`: the local pose
// of every joint at time T (seconds, clamped to the clip).
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/json.h"
#include "vela/error.h"
#include "vela/runtime.h"
#include "vela/vela_file.h"

namespace vela::cli {
namespace {

std::string json_array(std::initializer_list<float> values) {
  std::string s = "[";
  for (const float v : values) s += (s.size() > 1 ? ", " : "") + json_number(v);
  return s + "]";
}

int run_sample(Args& args) {
  const bool json = args.take_flag("--json");
  const std::optional<std::string> time_text = args.take_value("--time");
  const std::optional<std::string> isa_text = args.take_value("--isa");
  const std::optional<std::string> variant_text = args.take_value("--variant");
  const std::string path = args.take_positional("FILE.vela");
  args.finish();
  if (!time_text) throw Error("sample needs --time T (seconds)");
  Args time_args({"--time", *time_text});
  const double time = time_args.take_double("--time", 0);
  const CompressedClip clip = load_vela(path);
  const Isa isa = isa_text ? parse_isa(*isa_text) : default_isa();
  const Variant variant = variant_text ? parse_variant(*variant_text) : clip.variant;
  Context context(clip, variant, isa);
  std::vector<Transformf> pose(clip.num_joints());
  sample(context, time, pose);
  if (json) {
    std::string joints;
    for (size_t j = 0; j < pose.size(); ++j) {
      const Transformf& x = pose[j];
      JsonObject o;
      o.add("name", clip.skeleton.names[j])
          .raw("rotation", json_array({x.rotation.x, x.rotation.y, x.rotation.z, x.rotation.w}))
          .raw("translation", json_array({x.translation.x, x.translation.y, x.translation.z}))
          .raw("scale", json_array({x.scale.x, x.scale.y, x.scale.z}));
      joints += (joints.empty() ? "" : ", ") + o.str();
    }
    JsonObject top;
    top.add("file", path).add("time", time).add("isa", isa_name(isa)).add("variant", variant_name(variant));
    top.raw("joints", "[" + joints + "]");
    std::printf("%s\n", top.str().c_str());
    return 0;
  }
  std::printf("%s at t=%g s (isa %s, variant %s)\n", path.c_str(), time, isa_name(isa),
              variant_name(variant));
  std::printf("  %-24s %-44s %-32s %s\n", "joint", "rotation (x y z w)", "translation", "scale");
  for (size_t j = 0; j < pose.size(); ++j) {
    const Transformf& x = pose[j];
    std::printf("  %-24s % .6f % .6f % .6f % .6f   % .5g % .5g % .5g   %.5g %.5g %.5g\n",
                clip.skeleton.names[j].c_str(), x.rotation.x, x.rotation.y, x.rotation.z, x.rotation.w,
                x.translation.x, x.translation.y, x.translation.z, x.scale.x, x.scale.y, x.scale.z);
  }
  return 0;
}

const Register kSample("sample",
                       "sample FILE.vela --time T [--isa X] [--variant V] [--json]   local pose at T",
                       run_sample);

}  // namespace
}  // namespace vela::cli
