// vela/readers.h — importing real clips.
#pragma once

#include <string>
#include <string_view>

#include "vela/raw_clip.h"

namespace vela {

// Documented input limits: anything larger is rejected before allocating.
inline constexpr size_t kMaxJoints = 65535;
inline constexpr size_t kMaxSamples = 16u * 1024u * 1024u;        // per track
inline constexpr uint64_t kMaxValues = 512ull * 1024ull * 1024ull; // joints × samples
inline constexpr size_t kMaxFileBytes = size_t(2) << 30;           // 2 GiB
inline constexpr double kMaxSampleRate = 100000.0;

// ACL `.acl.sjson` clips, versions 1-5. Track lists are rejected.
RawClip read_acl_sjson(const std::string& path);
RawClip parse_acl_sjson(std::string_view text, const std::string& source_name);

// BVH motion capture (any channel order, degrees).
RawClip read_bvh(const std::string& path);
RawClip parse_bvh(std::string_view text, const std::string& source_name);

// Chooses the reader by extension (.sjson / .bvh); throws vela::Error otherwise.
RawClip read_clip(const std::string& path);

}  // namespace vela
