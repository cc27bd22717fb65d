// `vela compare FILE... [--codecs a,b,...] [--error E] [--shell D] [--markdown]`:
// compresses every clip with every codec and prints one row per pair (ratio,
// max error, keys, seconds), plus a total row per codec. The README's codec table
// is this command's --markdown output.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/readers.h"

namespace vela::cli {
namespace {

std::vector<Codec> parse_codec_list(const std::string& text) {
  std::vector<Codec> codecs;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) codecs.push_back(parse_codec(name));
  return codecs;
}

std::string clip_label(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  for (const char* suffix : {".acl.sjson", ".bvh"}) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      name.resize(name.size() - s.size());
  }
  return name;
}

struct Totals {
  uint64_t raw = 0, compressed = 0, keys = 0;
  double max_error = 0, seconds = 0;
};

void print_row(bool markdown, const std::string& clip, const char* codec, double ratio, double max_error,
               uint64_t keys, double seconds) {
  if (markdown)
    std::printf("| %s | %s | %.2f | %.5f | %llu | %.2f |\n", clip.c_str(), codec, ratio, max_error,
                (unsigned long long)keys, seconds);
  else
    std::printf("%-28s %-17s %8.2f %10.5f %8llu %8.2f\n", clip.c_str(), codec, ratio, max_error,
                (unsigned long long)keys, seconds);
}

int run_compare(Args& args) {
  const bool markdown = args.take_flag("--markdown");
  const std::vector<Codec> codecs =
      parse_codec_list(args.take_value("--codecs").value_or("velocity,velocity-chained,expmap,keyframe"));
  CompressSettings base;
  base.error = args.take_double("--error", base.error);
  base.shell = args.take_double("--shell", base.shell);
  std::vector<std::string> files;
  while (true) {
    try {
      files.push_back(args.take_positional("FILE"));
    } catch (const Error&) {
      break;
    }
  }
  args.finish();
  if (files.empty()) throw Error("compare: give at least one clip file");

  if (markdown)
    std::printf("| clip | codec | ratio | max error | keys | seconds |\n|---|---|---|---|---|---|\n");
  else
    std::printf("%-28s %-17s %8s %10s %8s %8s\n", "clip", "codec", "ratio", "max_error", "keys", "seconds");
  std::vector<Totals> totals(codecs.size());
  for (const std::string& file : files) {
    const RawClip clip = read_clip(file);
    for (size_t c = 0; c < codecs.size(); ++c) {
      CompressSettings settings = base;
      settings.codec = codecs[c];
      settings.variant = default_variant(codecs[c]);
      const CompressResult r = compress(clip, settings);
      print_row(markdown, clip_label(file), codec_name(codecs[c]),
                double(r.raw_bytes) / double(r.compressed_bytes), r.error.max_error, r.clip.total_keys(),
                r.seconds);
      Totals& t = totals[c];
      t.raw += r.raw_bytes;
      t.compressed += r.compressed_bytes;
      t.keys += r.clip.total_keys();
      t.max_error = std::max(t.max_error, r.error.max_error);
      t.seconds += r.seconds;
    }
  }
  for (size_t c = 0; c < codecs.size(); ++c) {
    const Totals& t = totals[c];
    print_row(markdown, "all (" + std::to_string(files.size()) + " clips)", codec_name(codecs[c]),
              double(t.raw) / double(t.compressed), t.max_error, t.keys, t.seconds);
  }
  return 0;
}

const Register registered("compare", "compare FILE... [--codecs LIST] [--error E] [--shell D] [--markdown]",
                          run_compare);

}  // namespace
}  // namespace vela::cli
