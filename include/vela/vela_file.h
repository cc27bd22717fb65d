// vela/vela_file.h — the versioned binary .vela file: a CompressedClip on disk.
//
// Little-endian; magic, format version, a fixed header with every count, a
// section table, ten sections and a CRC-32 of everything before it. The layout
// is described byte by byte in docs/file_format.md.
//
// The loader trusts nothing: it checks the size, magic, version and checksum,
// then every count against the limits below and against the section sizes
// *before* allocating, then every value (finite floats, parents before their
// children, key frames strictly increasing from 0 to num_samples − 1, every
// track's keys inside the payload, codec and variant compatible). Anything else
// is rejected with vela::Error("FILE: byte OFFSET: what is wrong"). A clip that
// loads compares equal, field by field, to the clip that was saved, so it
// samples bit for bit the same.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vela/compressed_clip.h"

namespace vela {

inline constexpr uint32_t kVelaFormatVersion = 2;

// Documented limits of the loader (and of serialize_vela, which refuses to write
// a file the loader would reject).
inline constexpr uint32_t kVelaMaxJoints = 65535;
inline constexpr uint32_t kVelaMaxSamples = 1u << 24;            // per clip (and keys per track)
inline constexpr uint64_t kVelaMaxTotalKeys = 1ull << 26;        // all tracks together
inline constexpr uint64_t kVelaMaxParams = 1ull << 26;           // floats
inline constexpr uint64_t kVelaMaxPayloadBytes = 1ull << 30;     // 1 GiB of packed keys
inline constexpr uint64_t kVelaMaxFileBytes = (1ull << 31) - 1;  // offsets are 32-bit
inline constexpr uint32_t kVelaMaxNameBytes = 4096;              // clip and joint names
inline constexpr uint32_t kVelaMaxFieldBits = 32;                // each TrackHeader::bits[i]
inline constexpr double kVelaMaxSampleRate = 100000.0;

// The bytes of a .vela file. Throws vela::Error if `clip` is not one the loader
// would accept (sizes that disagree, a track layout that is not contiguous, …),
// naming what is wrong, so that a bad clip never reaches the disk.
std::vector<uint8_t> serialize_vela(const CompressedClip& clip);

// Parses and validates `bytes`; errors name `source_name` and the byte offset.
CompressedClip deserialize_vela(std::span<const uint8_t> bytes, const std::string& source_name);

// Writes atomically: a temporary file in the same folder, fsync, rename. On any
// failure the temporary file is removed and `path` is untouched. Throws if `path`
// exists and is not a regular file.
void save_vela(const std::string& path, const CompressedClip& clip);

// Reads and deserializes; files larger than kVelaMaxFileBytes are rejected unread.
CompressedClip load_vela(const std::string& path);

// Size of each part of a serialized clip, as `vela info` or a report shows it.
struct VelaSectionSize {
  std::string name;  // "header", "names", "parents", …, "checksum"
  uint64_t bytes = 0;
  bool counted = true;  // part of compressed_size (needed for sampling)
};
// Parts of serialize_vela(clip), in file order; they add up to its size.
std::vector<VelaSectionSize> vela_section_sizes(const CompressedClip& clip);

// "" if `a` and `b` are equal field by field (floating-point values compared bit
// for bit, so -0 differs from 0); otherwise the first difference, e.g.
// "key_frames[17]: 40 vs 41". A clip and its loaded copy always compare equal.
std::string clip_difference(const CompressedClip& a, const CompressedClip& b);

}  // namespace vela
