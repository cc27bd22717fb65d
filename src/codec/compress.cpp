// compress(): classify the tracks, insert keys where the decoded clip is furthest
// from the source, narrow the fields, then check the assembled clip through the
// run-time decoder (and refine again if its approximations cost too much).
#include "vela/compress.h"

#include <chrono>
#include <cmath>
#include <string>

#include "codec/compressor.h"
#include "vela/error.h"

namespace vela {
namespace {

// The search aims a little under the tolerance so that every ISA and the
// variant's approximations stay within it.
constexpr double kSafety = 0.98;
// Keys are placed for this fraction of the target; the bit allocation then
// spends the rest on quantization.
constexpr double kKeyFraction = 0.8;

void check_settings(const RawClip& source, const CompressSettings& s) {
  const std::string where = source.name + ": compress: ";
  if (!(std::isfinite(s.error) && s.error > 0))
    throw Error(where + "error tolerance must be a positive number");
  if (!(std::isfinite(s.shell) && s.shell >= 0)) throw Error(where + "shell distance must be >= 0");
  if (s.anchor_keys == 0) throw Error(where + "anchor_keys must be >= 1");
  if (!(s.anchor_seconds > 0)) throw Error(where + "anchor_seconds must be > 0");
  if (!variant_supports(s.codec, s.variant))
    throw Error(where + "decoder variant '" + variant_name(s.variant) + "' cannot play codec '" +
                codec_name(s.codec) + "' (its default is '" + variant_name(default_variant(s.codec)) + "')");
}

}  // namespace

CompressResult compress(const RawClip& source, const CompressSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  source.validate(source.name);
  check_settings(source, settings);

  codec::Compressor compressor(source, settings);
  compressor.classify();
  const double target = kSafety * settings.error;
  compressor.insert_keys(kKeyFraction * target);
  compressor.allocate_bits(target);
  compressor.coarsen_blocks(target);
  compressor.allocate_bits(target);
  compressor.insert_keys(target);

  CompressResult result;
  double refine_target = target;
  for (int attempt = 0;; ++attempt) {
    result.clip = compressor.assemble();
    codec::measure_through_runtime(result.clip, settings.variant, compressor.poses());
    result.error = compressor.poses().report();
    if (result.error.max_error <= settings.error) break;
    if (attempt == 8)
      throw Error(source.name + ": compress: the run-time decoder '" + variant_name(settings.variant) +
                  "' stays above the tolerance (" + std::to_string(result.error.max_error) + " > " +
                  std::to_string(settings.error) + ")");
    refine_target *= 0.97;
    compressor.insert_keys(refine_target);
  }
  result.raw_bytes = source.raw_bytes();
  result.compressed_bytes = compressed_size(result.clip);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace vela
