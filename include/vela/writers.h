// vela/writers.h — exporting clips to formats other tools read (`vela export`).
#pragma once

#include <string>

#include "vela/compressed_clip.h"
#include "vela/raw_clip.h"

namespace vela {

// The decoded motion of `clip` at every source sample (vela::sample_reference, in
// double precision): what another tool should see when it checks vela's output.
// A track stored as bind stays "not animated" (has_* false).
RawClip decode_to_raw(const CompressedClip& clip);

// ACL `.acl.sjson`, version 5, with is_binary_exact = true: every number is the
// 16-hex-digit pattern of its double, so read_acl_sjson gives back exactly the
// same values. Tracks that are not animated (has_* false) are left out, as ACL does.
std::string format_acl_sjson(const RawClip& clip);
void write_acl_sjson(const RawClip& clip, const std::string& path);  // atomic, see vela_file.h

// BVH: every joint has OFFSET = its bind translation and 6 channels,
// Xposition Yposition Zposition (translation − OFFSET) Zrotation Yrotation Xrotation
// (degrees, local rotation = Rz · Ry · Rx), 17 significant digits. Roots are written
// as separate ROOTs, leaves get an End Site at their own origin. BVH has no scale:
// a clip whose scale is not exactly 1 anywhere is refused with vela::Error naming
// the joint, unless `drop_scale` (then the scale is ignored; the caller warns).
// Joint names must be non-empty words (no spaces or braces).
std::string format_bvh(const RawClip& clip, bool drop_scale = false);
void write_bvh(const RawClip& clip, const std::string& path, bool drop_scale = false);

// Whether any joint's scale differs from (1, 1, 1) at any sample.
bool has_non_unit_scale(const RawClip& clip);

}  // namespace vela
