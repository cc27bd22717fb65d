// Internal: one track's stored data, seen the same way whether it sits in a
// CompressedClip or was just encoded on its own (the compressor measures a track
// through the decoder before the clip is assembled).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "vela/compressed_clip.h"
#include "vela/quantize.h"
#include "vela/segment.h"

namespace vela::codec {

struct TrackView {
  TrackHeader header;                 // bit_offset is into `payload`
  std::span<const uint32_t> frames;   // this track's key frames (animated tracks)
  std::span<const uint32_t> anchors;  // this track's anchor key indices (velocity_chained)
  std::span<const float> params;      // this track's params
  std::span<const uint8_t> payload;
  uint32_t num_samples = 0;
  Codec codec = Codec::velocity;

  quant::BitReader reader() const { return quant::BitReader(payload); }
};

enum class TrackType : uint8_t { rotation = 0, translation = 1, scale = 2 };

// The view of `joint`'s track of `type` in `clip`; throws vela::Error if the
// header points outside the clip's arrays.
TrackView track_view(const CompressedClip& clip, TrackType type, uint32_t joint);

// A track encoded alone: offsets in `header` are relative to its own arrays.
struct EncodedTrack {
  TrackHeader header;
  std::vector<uint32_t> frames;
  std::vector<uint32_t> anchors;
  std::vector<float> params;
  quant::BitWriter bits;

  // (BitWriter only hands out its bytes mutably; nothing here writes to them.)
  std::span<const uint8_t> const_bytes() const { return const_cast<quant::BitWriter&>(bits).bytes(); }
  TrackView view(uint32_t num_samples, Codec codec) const {
    return {header, frames, anchors, params, const_bytes(), num_samples, codec};
  }
};

// Index of the key starting the segment that contains `frame`, in [0, num_keys − 2]
// (the last segment also holds the last key's frame; frames past it clamp to it).
uint32_t segment_key(std::span<const uint32_t> frames, uint32_t frame);

// A float [min, min + extent] that contains every value (params are floats; the
// codes are computed against the rounded range, so nothing falls outside).
struct FloatRange {
  float min = 0, extent = 0;
  quant::Range range() const { return {double(min), double(extent)}; }
};
FloatRange float_range(double lo, double hi);

// Fixed point in a range, where 0 bits means "always min".
uint32_t encode_field(double value, const quant::Range& range, int bits);
double decode_field(uint32_t code, const quant::Range& range, int bits);

// The segment of a constant or bind value (frame1 = UINT32_MAX, no motion) of a track
// of `codec`: v0 = log q for the expmap codec, whose formula reads it, 0 for the
// others (none of theirs does: a quaternion log saved on every constant track a
// Context refreshes).
RotationSegment constant_rotation_segment(Quatd q, Codec codec);
VectorSegment constant_vector_segment(Vec3d v);

}  // namespace vela::codec
