// What the .vela fuzz target checks on every input, shared with the replay of
// tests/fuzz_regressions/fuzz_vela_loader/ so that a saved finding replays exactly.
//
// Contract: deserialize_vela either throws vela::Error or returns a clip that
// serializes again, loads back equal field by field, and samples (reference and
// run-time paths, the latter with a SeekIndex and from a SegmentTable too, to the
// same bits, and playing forward) without any
// error: a clip the loader accepts is a good clip.
// Each input is tried twice: as is (almost always stopped by the checksum) and
// with its declared size and checksum made right (a hostile file), so that
// mutations reach every validation step.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "vela/error.h"
#include "vela/runtime.h"
#include "vela/seek_index.h"
#include "vela/segment_table.h"
#include "vela/vela_file.h"

namespace vela::fuzz {

inline uint32_t crc32_bitwise(std::span<const uint8_t> bytes) {  // the file's CRC-32 (IEEE)
  uint32_t crc = ~0u;
  for (const uint8_t b : bytes) {
    crc ^= b;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1u) ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
  }
  return ~crc;
}

// `bytes` with the header's file size (offset 16) and the trailing CRC made right.
inline std::vector<uint8_t> resealed(std::span<const uint8_t> bytes) {
  std::vector<uint8_t> out(bytes.begin(), bytes.end());
  if (out.size() < 100) return out;
  for (int i = 0; i < 8; ++i) out[16 + i] = uint8_t(uint64_t(out.size()) >> (8 * i));
  const uint32_t crc = crc32_bitwise(std::span<const uint8_t>(out).first(out.size() - 4));
  for (int i = 0; i < 4; ++i) out[out.size() - 4 + i] = uint8_t(crc >> (8 * i));
  return out;
}

// Empty if `bytes` is rejected with vela::Error or loads as a usable clip;
// otherwise what is wrong with the accepted clip. Other exceptions escape.
inline std::string check_vela_bytes(std::span<const uint8_t> bytes) {
  CompressedClip clip;
  try {
    clip = deserialize_vela(bytes, "fuzz.vela");
  } catch (const Error&) {
    return {};
  }
  try {
    const std::string difference = clip_difference(clip, deserialize_vela(serialize_vela(clip), "again"));
    if (!difference.empty()) return "accepted clip changes when saved again: " + difference;
  } catch (const Error& e) {
    return std::string("accepted clip cannot be saved again: ") + e.what();
  }
  if (clip.num_joints() > 256) return {};  // keep each input fast
  std::vector<Transformd> reference(clip.num_joints());
  std::vector<Transformf> pose(clip.num_joints());
  try {
    Context context(clip, clip.variant, Isa::scalar);
    const SeekIndex index(clip, 3);  // walks every chained key: must succeed on an accepted clip
    Context indexed(clip, clip.variant, Isa::scalar, &index);
    const SegmentTable table(clip);  // decodes every key: must succeed on an accepted clip
    Context tabled(table, Isa::scalar);
    std::vector<Transformf> indexed_pose(clip.num_joints()), tabled_pose(clip.num_joints());
    for (const double fraction : {-0.1, 0.0, 0.37, 0.5, 1.0, 1.2, 0.2}) {
      sample_reference(clip, clip.duration() * fraction, reference);
      sample(context, clip.duration() * fraction, pose);
      sample(indexed, clip.duration() * fraction, indexed_pose);
      sample(tabled, clip.duration() * fraction, tabled_pose);
      if (std::memcmp(pose.data(), indexed_pose.data(), pose.size() * sizeof(Transformf)) != 0)
        return "a context with a seek index samples other bits at " + std::to_string(fraction) +
               " of the clip";
      if (std::memcmp(pose.data(), tabled_pose.data(), pose.size() * sizeof(Transformf)) != 0)
        return "a context playing from a segment table samples other bits at " + std::to_string(fraction) +
               " of the clip";
    }
    // Forward at 60 Hz, each context alone (so that it decodes the next keys ahead:
    // runtime/ahead_steps.h), against the table's bits.
    constexpr int kForwardPoses = 12;
    std::vector<Transformf> forward(kForwardPoses * clip.num_joints());
    const double start = 0.3 * clip.duration();
    for (int i = 0; i < kForwardPoses; ++i)
      sample(context, start + i / 60.0, std::span(forward).subspan(i * clip.num_joints(), clip.num_joints()));
    for (int i = 0; i < kForwardPoses; ++i) {
      sample(tabled, start + i / 60.0, tabled_pose);
      if (std::memcmp(forward.data() + i * clip.num_joints(), tabled_pose.data(),
                      tabled_pose.size() * sizeof(Transformf)) != 0)
        return "a context playing forward samples other bits than its segment table at pose " +
               std::to_string(i);
    }
  } catch (const Error& e) {
    return std::string("accepted clip does not sample: ") + e.what();
  }
  return {};
}

inline std::string check_vela(std::span<const uint8_t> bytes) {
  std::string problem = check_vela_bytes(bytes);
  if (problem.empty()) problem = check_vela_bytes(resealed(bytes));
  return problem;
}

}  // namespace vela::fuzz
