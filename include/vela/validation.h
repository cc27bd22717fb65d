// vela/validation.h — every run-time path measured against the scalar reference.
#pragma once

#include <cstdint>
#include <vector>

#include "vela/compressed_clip.h"
#include "vela/raw_clip.h"
#include "vela/runtime.h"

namespace vela {

struct ValidationResult {
  Isa isa = Isa::scalar;
  Variant variant = Variant::straightforward;
  double max_angle = 0;            // radians, vs sample_reference
  double max_translation = 0;      // clip units, vs sample_reference (translations and scales)
  double max_error_vs_source = 0;  // ACL metric vs the source clip (if one was given), else NaN
};

struct ValidationSettings {
  uint32_t random_times = 256;  // in addition to every source sample
  uint32_t seed = 12345;
};

// For every supported ISA and every variant that can play `clip`'s codec.
std::vector<ValidationResult> validate_runtime(const CompressedClip& clip, const RawClip* source,
                                               const ValidationSettings& settings = {});

// Documented bound of a variant against the exact model, radians.
double variant_angle_bound(Variant variant);

}  // namespace vela
