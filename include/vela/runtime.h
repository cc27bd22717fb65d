// vela/runtime.h — sampling whole skeletons from a CompressedClip at run time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "vela/compressed_clip.h"
#include "vela/math.h"

namespace vela {

class SeekIndex;     // vela/seek_index.h
class SegmentTable;  // vela/segment_table.h

enum class Isa : uint8_t { scalar = 0, sse2 = 1, sse41 = 2, avx2 = 3, avx512 = 4 };

const char* isa_name(Isa isa);
Isa parse_isa(const std::string& name);  // throws vela::Error listing the names
bool isa_supported(Isa isa);             // CPU and OS (XGETBV) both support it
Isa best_isa();                          // widest supported
// The ISA used when none is asked for: $VELA_ISA if set (an unsupported or unknown
// value throws vela::Error saying so), else best_isa().
Isa default_isa();
size_t isa_width(Isa isa);  // joints per step: 1, 4, 4, 8, 16

// Structure-of-arrays output: one stream per component, each with room for at
// least `capacity` joints (>= the clip's joint count). Exactly num_joints values are
// written to each stream; no alignment or padding is required, but streams that
// start on 64-byte boundaries are faster: the kernels store whole vectors, and an
// unaligned AVX-512 store touches two cache lines (up to 1.8× slower at 256 joints,
// bench/README.md).
struct PoseSoA {
  float* rotation[4] = {};  // x, y, z, w
  float* translation[3] = {};
  float* scale[3] = {};
  size_t capacity = 0;
};

// Per-instance playback state: each joint's current key segment and its cached
// constants. Create once per playing instance; sampling never allocates. Any order
// of times is correct (forward, backward, looping, seeks); only joints whose time
// left their cached segment are decoded again. One thread at a time per context.
class Context {
 public:
  // Binds to `clip` (which must outlive the context and not change while it is
  // bound), decodes with `variant` (default: the one the clip was compressed for) on
  // `isa` (default: default_isa()). Checks every track header here, once: throws
  // vela::Error if one points outside the clip's arrays.
  // With a seek_index of this very clip (vela/seek_index.h; it must outlive the
  // context), jumps in a velocity_chained clip replay fewer keys; null: none.
  // Throws vela::Error if the index was built for another clip object.
  explicit Context(const CompressedClip& clip);
  Context(const CompressedClip& clip, Variant variant, Isa isa, const SeekIndex* seek_index = nullptr);
  // Playing table.clip() with table.variant() from a SegmentTable (vela/segment_table.h;
  // it must outlive the context): a key crossing copies a row instead of decoding the
  // key, with the same poses, bit for bit.
  explicit Context(const SegmentTable& table);
  Context(const SegmentTable& table, Isa isa);
  explicit Context(SegmentTable&&) = delete;  // (the context refers to it)
  Context(SegmentTable&&, Isa) = delete;
  ~Context();
  Context(Context&&) noexcept;
  Context& operator=(Context&&) noexcept;

  Variant variant() const;
  Isa isa() const;
  const CompressedClip& clip() const;
  // Forgets cached segments (the next sample refreshes every joint).
  void reset();

  struct State;
  State& state() { return *state_; }

 private:
  std::unique_ptr<State> state_;
};

// Local pose of every joint at `time` seconds (clamped to the clip). Throws
// vela::Error if the output holds fewer joints than the clip; writes exactly
// num_joints entries. Rotations are unit quaternions (within ~2e-7).
void sample(Context& context, double time, const PoseSoA& out);
void sample(Context& context, double time, std::span<Transformf> out);

// Many instances at once (a crowd), optionally over `threads` threads in all (the
// caller included; a small pool of std::threads kept between calls); results are
// identical to sampling each alone. Each instance needs its own context.
struct Instance {
  Context* context = nullptr;
  double time = 0;
  std::span<Transformf> out;
};
void sample_batch(std::span<const Instance> instances, unsigned threads = 1);

// Scalar reference in double precision: the exact motion model of the clip's
// codec (no approximations), for validation.
void sample_reference(const CompressedClip& clip, double time, std::span<Transformd> out);

}  // namespace vela
