// simd/kernels.h — the sampling kernels' interface: declarations only, no batch code.
//
// Every kernel is a member of Kernels<Tag>, one explicit instantiation per
// instruction set, each in its own translation unit compiled with that ISA's flags
// (kernels_<isa>.cpp). The bodies live in kernels_impl.h, which only those
// translation units include, so no inline kernel code can be shared between ISAs or
// with the dispatcher (see simd/README.md for the symbol check that enforces it).
#pragma once

#include <cstddef>
#include <cstdint>

#include "vela/compressed_clip.h"

namespace vela::simd {

// Instruction-set tags (the kernels map them to xsimd architectures).
struct ScalarTag;  // plain C++, one joint per step
struct Sse2Tag;    // xsimd::sse2, 4
struct Sse41Tag;   // xsimd::sse4_1, 4
struct Avx2Tag;    // xsimd::fma3<xsimd::avx2>, 8
struct Avx512Tag;  // xsimd::avx512bw, 16

// Streams are padded to a multiple of this many joints and 64-byte aligned.
inline constexpr size_t kBlock = 16;
inline constexpr size_t kNumVariants = 8;

// One key segment's constants per joint, structure of arrays. Which streams a
// variant reads (the others may be null):
//   velocity codecs  a = q (pose at frame0), b = e = q ⊗ (axis, 0), c = axis, rate = speed/2
//   expmap           c = v0 (rotation vector at frame0), d = delta per frame
//   keyframe         a = q0, b = q1 (aligned with q0), rate = 1/(frame1 − frame0)
struct RotationStreams {
  const float* a[4] = {};
  const float* b[4] = {};
  const float* c[3] = {};
  const float* d[3] = {};
  const float* rate = nullptr;
  const int32_t* frame0 = nullptr;
};

// value + u·velocity. When `animated` is false every velocity is zero and the
// kernels copy `value` without arithmetic.
struct VectorStreams {
  const float* value[3] = {};
  const float* velocity[3] = {};
  const int32_t* frame0 = nullptr;
  bool animated = true;
};

// One sampling call. Lane i evaluates its segments at u = float(frame − frame0[i]) + frac.
// Streams hold a multiple of kBlock joints; exactly `count` joints are written.
struct SampleArgs {
  RotationStreams rotation;
  VectorStreams translation;
  VectorStreams scale;
  int32_t frame = 0;
  float frac = 0;
  size_t count = 0;
  // Structure-of-arrays output (rotation x y z w, translation x y z, scale x y z)...
  float* soa[10] = {};
  // ... or an array of Transformf (10 floats each, in that order).
  float* aos = nullptr;
};

using SampleFn = void (*)(const SampleArgs&);
// Writes the indices of the lanes with frame < frame0 or frame >= frame1 to
// `stale_lanes` (room for `padded_count`), in increasing order; returns how many.
// `padded_count` is a multiple of kBlock.
using FindStaleFn = size_t (*)(const int32_t* frame0, const int32_t* frame1, size_t padded_count,
                               int32_t frame, uint32_t* stale_lanes);

// Key crossings of velocity_chained rotation tracks, batched: lane l steps a track
// from the key it leaves to the next one and computes the entered segment's
// constants. In double, with the operations of codec/chain_math.h (chain_step) and
// of the runtime's scalar write (axis, e = q ⊗ (axis, 0)) in the same order, so that
// each lane's results are bit for bit the scalar ones: the chain is the file
// format's arithmetic. Structure of arrays, 64-byte aligned; the kernel computes
// lanes [0, count) rounded up to the ISA's double width (up to kLanes: lanes past
// `count` must hold finite values, and their results are ignored). Left
// uninitialized: callers fill what they use.
struct ChainCrossings {
  static constexpr size_t kLanes = 16;
  size_t count;
  // Whether to compute the entered segments' constants (a, b, c, rate): a step that
  // only leads to a later key needs none (in a seek, most steps).
  bool constants;
  // In: the pose at the key left and that key's rotation vector (radians); the
  // entered key's rotation vector and (read only with `constants`) its segment's
  // length in frames (>= 1).
  // Out: pose and left are the entered key's (the next step leaves it).
  alignas(64) double pose[4][kLanes];  // x y z w
  alignas(64) double left[3][kLanes];
  alignas(64) double entered[3][kLanes];
  alignas(64) double frames[kLanes];
  // Out, as RotationStreams holds them: a = q, b = e, c = axis, rate = speed / 2.
  alignas(64) float a[4][kLanes];
  alignas(64) float b[4][kLanes];
  alignas(64) float c[3][kLanes];
  alignas(64) float rate[kLanes];
};
using ChainCrossFn = void (*)(ChainCrossings& crossings);

// Key segments of the velocity, expmap and keyframe codecs, batched (rotations,
// translations and scales): lane l decodes one track's segment at its key from the
// key's fields, in double, as the codec's scalar decoder (src/codec/*_codec.cpp, src/quant/*.cpp) and the
// runtime's scalar write (runtime/lane_writers.h) compute it, bit for bit: each operation in the same order,
// and each division of a field's code by its width's scale correctly rounded (a division, or on FMA ISAs a
// product by the rounded inverse corrected by Markstein's residual step: checked for every code of every
// width up to 24 bits in tests/test_key_lanes.cpp; wider fields are not batched). A random seek decodes every
// animated track: the divisions and square roots of many keys then share each instruction, and no lane waits
// on a branch. Structure of arrays, 64-byte aligned; a kernel computes lanes [0, count) rounded up to the
// ISA's double width (lanes past `count` are computed too, and ignored: they hold what an earlier batch
// staged there, or zeros, so that their widths are valid ones). Left uninitialized: callers fill what they
// use. A key's fields are given packed as read (the kernel takes them apart by integer shifts, each lane by
// its own widths), each field's scale (a snorm's half range 2^(bits-1) - 1, a unorm's 2^bits - 1) and the
// scale's inverse rounded to nearest.
inline constexpr size_t kKeyLanes = 16;

// Smallest three: the code as read (LSB first: the dropped component's index in 2
// bits, then the three kept fields of `bits` each; bits above them ignored) and the
// kept fields' width (2-20), half range and its inverse. (The kernel takes the
// fields apart: on AVX2 and AVX-512 by integer shifts of a whole vector, each lane by
// its own width, instead of ten scalar operations for each key.)
struct SmallestThreeLanes {
  alignas(64) uint64_t code[kKeyLanes];
  alignas(64) uint64_t bits[kKeyLanes];
  alignas(64) double half[kKeyLanes];
  alignas(64) double inverse_half[kKeyLanes];
};

// The keyframe codec: the segment's first key [0] and its last [1]. Out, as
// RotationStreams holds them: a = q0, b = q1 aligned with q0.
struct KeyframeKeys {
  static constexpr size_t kLanes = kKeyLanes;
  size_t count;
  SmallestThreeLanes pose[2];
  alignas(64) float a[4][kLanes];
  alignas(64) float b[4][kLanes];
};

// The velocity codec: the key's pose; its axis, octahedral (codes u, v, snorm); its
// angle (a unorm code in [0, extent]; extent 0: angle 0); the segment's length in
// frames (codec::segment_frames). Out: a = q, b = q ⊗ (axis, 0), c = axis,
// rate = speed / 2.
struct VelocityKeys {
  static constexpr size_t kLanes = kKeyLanes;
  size_t count;
  SmallestThreeLanes pose;
  // The axis codes u, v and the angle's, LSB first (bits above them ignored), and
  // their widths (at most 64 together).
  alignas(64) uint64_t axis_angle[kLanes];
  alignas(64) uint64_t axis_bits[kLanes];
  alignas(64) uint64_t angle_bits[kLanes];
  alignas(64) double axis_half[kLanes];
  alignas(64) double axis_inverse_half[kLanes];
  alignas(64) double angle_scale[kLanes];
  alignas(64) double angle_inverse_scale[kLanes];
  alignas(64) double angle_extent[kLanes];
  alignas(64) double frames[kLanes];
  alignas(64) float a[4][kLanes];
  alignas(64) float b[4][kLanes];
  alignas(64) float c[3][kLanes];
  alignas(64) float rate[kLanes];
};

// Two keys' vectors of range fields: the expmap codec's rotation vectors, or the
// values of a translation or scale track of the velocity, expmap and keyframe codecs.
// In, for the segment's first key [0] and its last [1]: each component a unorm code
// in its range [min, min + extent] (extent 0: min); 1 / (frame1 - frame0). Out: the
// segment's start v0 and its change per frame, delta (the expmap codec: after
// choosing the keys' representatives nearest each other), as the streams hold them
// (RotationStreams c and d; VectorStreams value and velocity).
struct VectorKeys {
  static constexpr size_t kLanes = kKeyLanes;
  size_t count;
  // Each key's three codes, LSB first (bits above them ignored), and their widths (at
  // most 64 together).
  alignas(64) uint64_t code[2][kLanes];
  alignas(64) uint64_t bits[3][kLanes];
  alignas(64) double scale[3][kLanes];
  alignas(64) double inverse_scale[3][kLanes];
  alignas(64) double min[3][kLanes];
  alignas(64) double extent[3][kLanes];
  alignas(64) double inverse_frames[kLanes];
  alignas(64) float v0[3][kLanes];
  alignas(64) float delta[3][kLanes];
};
using KeyframeKeysFn = void (*)(KeyframeKeys& keys);
using VelocityKeysFn = void (*)(VelocityKeys& keys);
using VectorKeysFn = void (*)(VectorKeys& keys);

// The frames [from, until) inside every lane's [frame0, frame1): the largest frame0
// and the smallest frame1 of `padded_count` lanes (a multiple of kBlock).
struct FrameWindow {
  int32_t from = 0, until = 0;
};
using FrameWindowFn = FrameWindow (*)(const int32_t* frame0, const int32_t* frame1, size_t padded_count);

struct KernelTable {
  size_t width = 1;                 // joints per step
  SampleFn soa[kNumVariants] = {};  // indexed by Variant
  SampleFn aos[kNumVariants] = {};
  FindStaleFn find_stale = nullptr;
  ChainCrossFn cross_chained_keys = nullptr;
  FrameWindowFn frame_window = nullptr;
  KeyframeKeysFn decode_keyframe_keys = nullptr;
  VelocityKeysFn decode_velocity_keys = nullptr;
  VectorKeysFn decode_expmap_keys = nullptr;
  VectorKeysFn decode_vector_keys = nullptr;
};

template <class Tag>
struct Kernels {
  // The table of this ISA's kernels (defined in its translation unit).
  static const KernelTable& table();

  template <Variant V, bool kAos>
  static void sample(const SampleArgs& args);
  static size_t find_stale(const int32_t* frame0, const int32_t* frame1, size_t padded_count, int32_t frame,
                           uint32_t* stale_lanes);
  static void cross_chained_keys(ChainCrossings& crossings);
  static FrameWindow frame_window(const int32_t* frame0, const int32_t* frame1, size_t padded_count);
  static void decode_keyframe_keys(KeyframeKeys& keys);
  static void decode_velocity_keys(VelocityKeys& keys);
  static void decode_expmap_keys(VectorKeys& keys);
  static void decode_vector_keys(VectorKeys& keys);
};

extern template struct Kernels<ScalarTag>;
extern template struct Kernels<Sse2Tag>;
extern template struct Kernels<Sse41Tag>;
extern template struct Kernels<Avx2Tag>;
extern template struct Kernels<Avx512Tag>;

}  // namespace vela::simd
