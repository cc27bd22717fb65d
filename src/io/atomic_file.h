// Whole-file input and crash-safe output, for every file vela writes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vela::io {

// Writes `bytes` to a temporary file in the folder of `path`, flushes it to disk
// (fsync), then renames it over `path`: readers see the old file or the whole new
// one, never part of it. On failure the temporary file is removed, `path` is left
// as it was, and vela::Error says why. Refuses a `path` that exists and is not a
// regular file (a folder, a device, a pipe).
void write_file_atomically(const std::string& path, std::span<const uint8_t> bytes);

// The whole file; throws vela::Error if it cannot be read or is larger than `max_bytes`
// (checked before reading).
std::vector<uint8_t> read_file(const std::string& path, uint64_t max_bytes);

// Throws vela::Error if `output` names the same file as `input` (also through links
// or different spellings), so a command never overwrites what it reads.
void check_output_is_not_input(const std::string& input, const std::string& output);

}  // namespace vela::io
