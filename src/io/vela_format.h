// The .vela layout, shared by the writer (vela_file.cpp) and the loader
// (vela_loader.cpp) so the two cannot disagree. docs/file_format.md explains it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vela/compressed_clip.h"

namespace vela::io::format {

inline constexpr std::array<uint8_t, 8> kMagic = {0x89, 'V', 'E', 'L', 'A', '\r', '\n', 0x1A};

// Fixed header: byte offsets of its fields.
inline constexpr uint32_t kVersionAt = 8;           // u32
inline constexpr uint32_t kHeaderBytesAt = 12;      // u32: fixed header + section table
inline constexpr uint32_t kFileBytesAt = 16;        // u64: whole file, checksum included
inline constexpr uint32_t kNumJointsAt = 24;        // u32
inline constexpr uint32_t kNumSamplesAt = 28;       // u32
inline constexpr uint32_t kSampleRateAt = 32;       // f64
inline constexpr uint32_t kCodecAt = 40;            // u8
inline constexpr uint32_t kVariantAt = 41;          // u8
inline constexpr uint32_t kLayoutAt = 42;           // u8: kLayout* bits
inline constexpr uint32_t kReservedAt = 43;         // u8: 0
inline constexpr uint32_t kSectionCountAt = 44;     // u32
inline constexpr uint32_t kToleranceAt = 48;        // f64
inline constexpr uint32_t kShellAt = 56;            // f64
inline constexpr uint32_t kTotalKeysAt = 64;        // u64
inline constexpr uint32_t kTotalAnchorsAt = 72;     // u64
inline constexpr uint32_t kTotalParamsAt = 80;      // u64
inline constexpr uint32_t kPayloadBytesAt = 88;     // u64
inline constexpr uint32_t kFixedHeaderBytes = 96;   // then the section table
inline constexpr uint32_t kSectionEntryBytes = 12;  // u32 id, u32 offset, u32 size
inline constexpr uint32_t kChecksumBytes = 4;       // CRC-32 of every byte before it

// Track order in the track-headers section (and so in key_frames, params, anchors).
inline constexpr uint8_t kLayoutKindMajor = 1;                 // all rotations, all translations, all scales
inline constexpr uint8_t kLayoutKnownBits = kLayoutKindMajor;  // else joint-major: r0 t0 s0 r1 …

// Sections of version 1: all present, in this order, back to back.
enum class Section : uint32_t {
  names = 1,             // varint length + bytes: clip name, then every joint name
  parents = 2,           // varint (parent + 1) per joint
  bind_defaults = 3,     // bind values of tracks of kind `bind` (sampling returns them)
  bind_rest = 4,         // bind values of the other tracks (metadata)
  vertex_distances = 5,  // f64 per joint (error metric only)
  track_headers = 6,     // one record per track
  key_frames = 7,        // bit-packed frame gaps of animated tracks
  anchors = 8,           // varint anchor key indices
  params = 9,            // f32
  payload = 10,          // codec bits
};
inline constexpr uint32_t kNumSections = 10;
inline const char* section_name(Section section) {
  constexpr const char* kNames[] = {
      "?",          "names",   "parents", "bind defaults", "bind rest", "vertex distances", "track headers",
      "key frames", "anchors", "params",  "payload"};
  const auto i = uint32_t(section);
  return i <= kNumSections ? kNames[i] : "?";
}
// Whether sampling needs the section (compressed_size counts it). Names, parents,
// bind values that a stored track overrides and the error metric's vertex
// distances are metadata; everything else, header and checksum included, counts.
inline bool section_counted(Section section) {
  return section != Section::names && section != Section::parents && section != Section::bind_rest &&
         section != Section::vertex_distances;
}

// Track record, first byte.
inline constexpr uint8_t kTrackKindMask = 0x03;
inline constexpr uint8_t kTrackHasAnchors = 0x04;   // varint num_anchors follows
inline constexpr uint8_t kTrackBitDelta = 0x08;     // zigzag varint: bit_offset − expected
inline constexpr uint8_t kTrackEmptyAtZero = 0x10;  // empty ranges hold 0, not the running position
inline constexpr uint8_t kTrackNoWidths = 0x20;     // bits[] and key_bits are 0, not stored
inline constexpr uint8_t kTrackKnownFlags = 0x3F;

// Bind values: a tag, then the components.
enum class BindTag : uint8_t {
  identity = 0,  // rotation (0,0,0,1), translation (0,0,0), scale (1,1,1): nothing follows
  float32 = 1,   // every component is exactly a float: f32 each
  float64 = 2,   // f64 each
};

inline constexpr uint32_t kMaxFrameGapBits = 24;  // gaps are < 2^24 (num_samples ≤ 2^24)

// ---- track order ------------------------------------------------------------------
// Track `index` (of 3 × joints) in the file's order: which joint, which of its tracks.
struct TrackSlot {
  uint32_t joint = 0;
  uint32_t kind = 0;  // 0 rotation, 1 translation, 2 scale
};
inline TrackSlot track_slot(bool kind_major, uint64_t index, uint32_t num_joints) {
  if (kind_major) return {uint32_t(index % num_joints), uint32_t(index / num_joints)};
  return {uint32_t(index / 3), uint32_t(index % 3)};
}
inline std::vector<TrackHeader>& tracks_of(CompressedClip& clip, uint32_t kind) {
  return kind == 0 ? clip.rotations : kind == 1 ? clip.translations : clip.scales;
}
inline const std::vector<TrackHeader>& tracks_of(const CompressedClip& clip, uint32_t kind) {
  return kind == 0 ? clip.rotations : kind == 1 ? clip.translations : clip.scales;
}
inline const char* track_kind_name(uint32_t kind) {
  return kind == 0 ? "rotation" : kind == 1 ? "translation" : "scale";
}

// How much of each shared array a track uses. Only animated tracks have key
// frames (a constant's one "key" is its params); payload bits come from the
// codecs' function, vela::track_payload_bits, which for an animated
// velocity-chained track reads the block widths in `payload` at h.bit_offset.
struct TrackCounts {
  uint64_t keys = 0, params = 0, anchors = 0, bits = 0;
};
// Whether a track's payload size is read from the payload (so its start must be known first).
inline bool bits_from_payload(Codec codec, uint32_t kind, const TrackHeader& h) {
  (void)kind;  // every animated track of the chained codec
  return codec == Codec::velocity_chained && h.kind == TrackKind::animated;
}
inline TrackCounts track_counts(Codec codec, uint32_t kind, const TrackHeader& h,
                                std::span<const uint8_t> payload) {
  TrackCounts c;
  c.keys = h.kind == TrackKind::animated ? h.num_keys : 0;
  c.params = h.num_params;
  c.anchors = h.num_anchors;
  c.bits = track_payload_bits(codec, kind == 0, h, payload);
  return c;
}

// Where the tracks before the current one end: key frames, params and anchors are
// stored track after track; payload ranges are in track order too, possibly with gaps.
using RunningLayout = TrackCounts;

// Where a track with counts `c` starts. Empty ranges start at the running
// position, or at 0 when the track's kTrackEmptyAtZero flag is set; a non-empty
// payload range starts at the running position plus the stored gap.
inline TrackCounts expected_starts(const RunningLayout& run, const TrackCounts& c, bool empty_at_zero,
                                   uint64_t bit_gap) {
  const auto pick = [&](uint64_t count, uint64_t running) {
    return count == 0 && empty_at_zero ? 0 : running;
  };
  return {pick(c.keys, run.keys), pick(c.params, run.params), pick(c.anchors, run.anchors),
          pick(c.bits, run.bits) + bit_gap};
}
inline void advance(RunningLayout& run, const TrackCounts& c, uint64_t bit_offset) {
  run.keys += c.keys;
  run.params += c.params;
  run.anchors += c.anchors;
  if (c.bits > 0) run.bits = bit_offset + c.bits;
}

}  // namespace vela::io::format
