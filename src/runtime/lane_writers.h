// Internal: how a key segment becomes the values of one lane of a Context's streams
// (the constants the kernels read). The refresh of a stale lane writes them; a
// SegmentTable keeps them for every segment, written by these same functions, so
// that a lane copied from a table holds bit for bit what a refresh would write. (A
// refresh writes bind and constant tracks with write_constant_*, the same values
// without their segment: tests/test_segment_table.cpp compares the lanes.)
// (Inline: every key crossing writes.)
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "codec/chain_cursors.h"
#include "codec/chain_math.h"
#include "codec/track_view.h"
#include "runtime/context_state.h"
#include "vela/compressed_clip.h"
#include "vela/segment.h"

namespace vela::runtime {

// Velocity codecs: e = q ⊗ (axis, 0), 90° from q in 4D, in double before rounding.
// (Chained crossings compute the same in lanes: simd/chain_crossings_impl.h.)
inline void write_velocity(RotationStore& r, size_t j, const Quatd& q, const Vec3d& axis, double speed) {
  const Quatd e = q * Quatd(axis.x, axis.y, axis.z, 0.0);
  for (int c = 0; c < 4; ++c) {
    r.a[c][j] = float(q[c]);
    r.b[c][j] = float(e[c]);
  }
  for (int c = 0; c < 3; ++c) r.c[c][j] = float(axis[c]);
  r.rate[j] = float(speed * 0.5);
}

// A keyframe lane's rate, float(1.0 / (frame1 − frame0)), 0 unless frame1 > frame0:
// from a table for segments shorter than 256 frames (the same values, computed by
// the compiler: a refresh does no division for it).
inline float keyframe_rate(uint32_t frame0, uint32_t frame1) {
  static constexpr std::array<float, 256> kRates = [] {
    std::array<float, 256> rates{};
    for (size_t n = 1; n < rates.size(); ++n) rates[n] = float(1.0 / double(n));
    return rates;
  }();
  const uint32_t frames = frame1 > frame0 ? frame1 - frame0 : 0;
  return frames < kRates.size() ? kRates[frames] : float(1.0 / frames);
}

// A rotation segment of `codec` into lane j: velocity codecs a = q, b = q ⊗ (axis, 0),
// c = axis, rate = speed/2; expmap c = v0, d = delta; keyframe a = q, b = q1,
// rate = 1/(frame1 − frame0). Always frame0 and frame1.
inline void write_rotation(RotationStore& r, Codec codec, size_t j, const RotationSegment& seg) {
  r.frame0[j] = stream_frame(seg.frame0);
  r.frame1[j] = stream_frame(seg.frame1);
  if (codec == Codec::expmap) {
    for (int c = 0; c < 3; ++c) {
      r.c[c][j] = float(seg.v0[c]);
      r.d[c][j] = float(seg.delta[c]);
    }
    return;
  }
  const Quatd& q = seg.q;
  if (codec == Codec::keyframe) {
    const Quatd q1 = seg.frame1 == kForever ? q : seg.q1;
    for (int c = 0; c < 4; ++c) {
      r.a[c][j] = float(q[c]);
      r.b[c][j] = float(q1[c]);
    }
    r.rate[j] = seg.frame1 == kForever ? 0.0f : keyframe_rate(seg.frame0, seg.frame1);
    return;
  }
  write_velocity(r, j, q, seg.axis, seg.speed);
}

// A velocity_chained key's values straight from its cursor, as velocity_segment would
// build them (its frames not written).
inline void write_chained_values(RotationStore& r, size_t j, const codec::TrackView& view,
                                 const codec::RotationChainCursor& c) {
  Vec3d axis;
  double angle = 0;
  c.axis_angle(axis, angle);
  write_velocity(r, j, c.pose, axis, codec::segment_speed(angle, view.frames[c.key], view.frames[c.key + 1]));
}

// The same with its frames.
inline void write_chained_rotation(RotationStore& r, size_t j, const codec::TrackView& view,
                                   const codec::RotationChainCursor& c) {
  r.frame0[j] = stream_frame(view.frames[c.key]);
  r.frame1[j] = stream_frame(view.frames[c.key + 1]);
  write_chained_values(r, j, view, c);
}

// A translation or scale segment: value, velocity, frame0, frame1.
inline void write_vector(VectorStore& v, size_t j, const VectorSegment& seg) {
  v.frame0[j] = stream_frame(seg.frame0);
  v.frame1[j] = stream_frame(seg.frame1);
  for (int c = 0; c < 3; ++c) {
    v.value[c][j] = float(seg.value[c]);
    v.velocity[c][j] = float(seg.velocity[c]);
  }
}

// A bind or constant rotation: the lanes write_rotation fills from its constant segment
// (codec::constant_rotation_segment: frame1 = kForever, q1 = q, speed 0, axis x; the
// expmap codec's v0 = log q, delta 0), without building one (a fresh Context's first
// sample writes every track's).
inline void write_constant_rotation(RotationStore& r, Codec codec, size_t j, const Quatd& q) {
  r.frame0[j] = 0;
  r.frame1[j] = kNeverFrame;
  if (codec == Codec::expmap) {
    const Vec3d v0 = quat_log(q);
    for (int c = 0; c < 3; ++c) {
      r.c[c][j] = float(v0[c]);
      r.d[c][j] = 0.0f;
    }
    return;
  }
  if (codec == Codec::keyframe) {
    for (int c = 0; c < 4; ++c) r.a[c][j] = r.b[c][j] = float(q[c]);
    r.rate[j] = 0.0f;
    return;
  }
  write_velocity(r, j, q, {1, 0, 0}, 0.0);
}

// A bind or constant translation or scale: the lanes write_vector fills from its
// constant segment (frame1 = kForever, no velocity), without building one (a fresh
// Context's first sample writes every track's).
inline void write_constant_vector(VectorStore& v, size_t j, const Vec3d& value) {
  v.frame0[j] = 0;
  v.frame1[j] = kNeverFrame;
  for (int c = 0; c < 3; ++c) {
    v.value[c][j] = float(value[c]);
    v.velocity[c][j] = 0.0f;
  }
}

}  // namespace vela::runtime
