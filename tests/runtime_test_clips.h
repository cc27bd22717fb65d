// Compressed synthetic clips for the runtime tests (built once per process).
#pragma once

#include <map>
#include <tuple>

#include "vela/compress.h"
#include "vela/synthetic.h"

namespace vela::testing {

// `joints` joints of synthetic motion, `samples` at `sample_rate`, compressed with `codec`
// (velocity_chained: an anchor every `anchor_keys` keys).
inline const CompressedClip& compressed_synthetic(Codec codec, uint32_t joints = 17, uint32_t samples = 48,
                                                  double sample_rate = 30, uint32_t anchor_keys = 64) {
  static std::map<std::tuple<Codec, uint32_t, uint32_t, double, uint32_t>, CompressedClip> cache;
  const auto key = std::make_tuple(codec, joints, samples, sample_rate, anchor_keys);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  SyntheticClipSettings synth;
  synth.joints = joints;
  synth.samples = samples;
  synth.sample_rate = sample_rate;
  synth.seed = joints * 7 + uint32_t(codec);
  const RawClip raw = make_synthetic_clip(synth);
  CompressSettings settings;
  settings.codec = codec;
  settings.variant = default_variant(codec);
  settings.error = 0.05;
  settings.anchor_keys = anchor_keys;
  return cache.emplace(key, compress(raw, settings).clip).first->second;
}

}  // namespace vela::testing
