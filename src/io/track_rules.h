// What each codec's track headers must look like for its decoder to read them
// safely (field widths in range, key size and param count as the encoder writes
// them). The loader checks every track against these rules, so that a hostile
// file that passes the structural checks still cannot make a decoder read past a
// track's params or use a width its quantizer rejects.
#pragma once

#include <cstdint>
#include <string>

#include "vela/compressed_clip.h"

namespace vela::io {

// "" if a track of `type` (0 rotation, 1 translation, 2 scale) with header `h`
// is one the `codec` decoder reads; else what is wrong.
std::string track_rule_problem(Codec codec, uint32_t type, const TrackHeader& h);

}  // namespace vela::io
