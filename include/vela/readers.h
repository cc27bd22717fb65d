// vela/readers.h — importing real clips.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vela/raw_clip.h"

namespace vela {

// Documented input limits: anything larger is rejected before allocating.
inline constexpr size_t kMaxJoints = 65535;
inline constexpr size_t kMaxSamples = 16u * 1024u * 1024u;          // per track
inline constexpr uint64_t kMaxValues = 512ull * 1024ull * 1024ull;  // joints × samples
inline constexpr size_t kMaxFileBytes = size_t(2) << 30;            // 2 GiB
inline constexpr double kMaxSampleRate = 100000.0;
// A text file spends at least one byte on every value it animates, but a joint
// without a track is filled with copies of its bind value. So that a tiny file
// cannot ask for gigabytes of copies, a clip of more than kMaxValuesBeyondText
// values (joints × samples) must also have no more values than its file has bytes.
inline constexpr uint64_t kMaxValuesBeyondText = 4ull * 1024ull * 1024ull;
// Quaternions whose length is within this of 1 are normalized by the readers;
// others are rejected (real ACL and BVH data are within 1e-15).
inline constexpr double kUnitQuatTolerance = 1e-3;
// SJSON nesting depth and BVH joint depth (ROOT is depth 1).
inline constexpr size_t kMaxNesting = 1024;
// Longest BVH line (a MOTION line holds one frame: 6 channels × 1000 joints fits).
inline constexpr size_t kMaxLineBytes = size_t(1) << 20;

// ACL `.acl.sjson` clips, versions 1-5. Track lists are rejected.
// Numbers are decimal; with `is_binary_exact = true` they may also be strings
// holding the hexadecimal IEEE-754 bit pattern of a double, as ACL writes them.
// A bone's missing bind_rotation / bind_translation / bind_scale is identity /
// zero / one; a missing vertex_distance is 3 (clip units); a missing track array
// keeps the bind value. Top-level sections may come in any order.
RawClip read_acl_sjson(const std::string& path);
RawClip parse_acl_sjson(std::string_view text, const std::string& source_name);

// BVH motion capture (any channel order, degrees). Each joint's local transform
// is the product, in the order listed, of its channels (rotations about the
// axis, positions along it), after a translation by its OFFSET: for the usual
// "Xposition Yposition Zposition Zrotation Yrotation Xrotation" that is
// translation = OFFSET + position and rotation = Rz·Ry·Rx (column vectors).
// End Sites are not joints (their offsets are dropped). Scale is 1, units are
// the file's, vertex_distance is 3 units, sample_rate is 1 / Frame Time (snapped
// to the nearest integer when within 1e-4 relative, as "Frame Time: .0083333" is
// 120 Hz rounded). One frame per line.
RawClip read_bvh(const std::string& path);
RawClip parse_bvh(std::string_view text, const std::string& source_name);

// Chooses the reader by extension (.sjson / .bvh); throws vela::Error otherwise.
RawClip read_clip(const std::string& path);

// The files of folder `dir` whose names end in `suffix` (e.g. ".acl.sjson"), sorted;
// none if `dir` is not a folder.
std::vector<std::string> files_with_suffix(const std::string& dir, const std::string& suffix);

// Reads a whole file, rejecting (before reading) anything that is not a regular
// file or is larger than max_bytes.
std::string read_text_file(const std::string& path, size_t max_bytes = kMaxFileBytes);

// Throws vela::Error("where: ...") unless joints × samples is within the limits
// above, for a clip read from `text_bytes` bytes of text.
void check_clip_size(uint64_t joints, uint64_t samples, size_t text_bytes, const std::string& where);

}  // namespace vela
