// vela/compress.h — offline compression: RawClip -> CompressedClip within an error bound.
#pragma once

#include <cstdint>
#include <string>

#include "vela/compressed_clip.h"
#include "vela/error_metric.h"
#include "vela/raw_clip.h"

namespace vela {

struct CompressSettings {
  Codec codec = Codec::velocity_chained;
  // The run-time decoder the error is measured through, and the one a Context plays by
  // default (default_variant(codec): slerp180_poly7 for the velocity codecs). It must
  // play `codec` (variant_supports).
  Variant variant = Variant::slerp180_poly7;
  double error = 0.01;  // max object-space virtual-vertex error, clip units
  double shell = 3.0;   // virtual-vertex distance; 0 uses each joint's vertex_distance
  // velocity_chained: store a full pose at least every `anchor_keys` keys and
  // every `anchor_seconds` seconds (anchors start blocks of 16 keys). This bounds the
  // cost of a seek (a replay of at most anchor_keys − 1 segments, the spacing rounded
  // up to a multiple of 16; sequential playback never replays) against size: on
  // 13_07, 64 keys / 4 s gives 34.6:1, 32 / 2 s
  // 33.0:1 with random access 1.5× faster, 16 / 1 s 30.9:1 and 2.3× faster (81_18:
  // 25.5, 24.6, 23.5:1). A runtime SeekIndex (vela/seek_index.h) shortens seeks
  // without touching the file, for memory.
  uint32_t anchor_keys = 64;
  double anchor_seconds = 4.0;
};

struct CompressResult {
  CompressedClip clip;
  ErrorReport error;              // measured through the run-time decoder, against the source
  uint64_t raw_bytes = 0;         // joints × samples × 40 (ACL's convention)
  uint64_t compressed_bytes = 0;  // everything sampling needs but names and parents
  double seconds = 0;             // wall time of compression
};

// Throws vela::Error (naming the clip) if the guarantee cannot be met.
CompressResult compress(const RawClip& source, const CompressSettings& settings);

// Bytes a clip needs to be sampled, as `compressed_bytes` above counts them.
uint64_t compressed_size(const CompressedClip& clip);

}  // namespace vela
