// `vela export IN -o OUT.acl.sjson|OUT.bvh [--drop-scale] [--json]`: writes the
// decoded clip (sampled with vela::sample_reference at every source sample) in a
// format other tools read, so they can check vela's output. IN may also be a raw
// .acl.sjson or .bvh clip (a plain format conversion).
#include <cstdio>
#include <string>

#include "cli/command.h"
#include "cli/json.h"
#include "io/atomic_file.h"
#include "vela/error.h"
#include "vela/readers.h"
#include "vela/vela_file.h"
#include "vela/writers.h"

namespace vela::cli {
namespace {

RawClip read_input(const std::string& path) {
  if (is_vela_path(path)) return decode_to_raw(load_vela(path));
  return read_clip(path);
}

int run_export(Args& args) {
  const bool json = args.take_flag("--json");
  const bool drop_scale = args.take_flag("--drop-scale");
  const auto output = args.take_value("-o");
  if (!output) throw Error("missing -o OUT.acl.sjson or -o OUT.bvh");
  const std::string input = args.take_positional("IN (a .vela file)");
  args.finish();
  const bool bvh = ends_with(*output, ".bvh");
  if (!bvh && !ends_with(*output, ".sjson"))
    throw Error(*output + ": unknown output format (use .acl.sjson or .bvh)");
  io::check_output_is_not_input(input, *output);

  const RawClip clip = read_input(input);
  const bool dropped = bvh && drop_scale && has_non_unit_scale(clip);
  if (bvh) {
    write_bvh(clip, *output, drop_scale);
  } else {
    write_acl_sjson(clip, *output);
  }
  if (dropped) std::fprintf(stderr, "vela export: warning: BVH has no scale; the clip's scale was dropped\n");
  if (json) {
    JsonObject o;
    o.add("input", input).add("output", *output).add("format", bvh ? "bvh" : "acl.sjson");
    o.add("joints", double(clip.num_joints())).add("samples", double(clip.num_samples));
    o.add_bool("scale_dropped", dropped);
    std::printf("%s\n", o.str().c_str());
  } else {
    std::printf("%s: %zu joints, %u samples -> %s\n", input.c_str(), clip.num_joints(), clip.num_samples,
                output->c_str());
  }
  return 0;
}

const Register kExport(
    "export",
    "export IN.vela -o OUT.acl.sjson|OUT.bvh [--drop-scale] [--json]   decoded clip for other tools",
    run_export);

}  // namespace
}  // namespace vela::cli
