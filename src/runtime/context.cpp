// Context: construction (pool layout), invalidation and the refresh of stale lanes.
#include <algorithm>
#include <cstring>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "runtime/ahead_steps.h"
#include "runtime/chain_crossings.h"
#include "runtime/constant_width.h"
#include "runtime/context_state.h"
#include "runtime/key_batch.h"
#include "runtime/lane_writers.h"
#include "runtime/segment_fetch.h"
#include "runtime/segment_table_rows.h"
#include "simd/dispatch.h"
#include "vela/error.h"

namespace vela {
namespace runtime {

void AlignedDelete::operator()(std::byte* p) const { ::operator delete[](p, std::align_val_t(64)); }

AlignedBytes allocate_aligned(size_t bytes) {
  return AlignedBytes(static_cast<std::byte*>(::operator new[](bytes, std::align_val_t(64))));
}

namespace {

constexpr size_t kRotationStreams = 17;  // a4 b4 c3 d3 rate frame0 frame1
constexpr size_t kVectorStreams = 8;     // value3 velocity3 frame0 frame1
constexpr size_t kStreams = kRotationStreams + 2 * kVectorStreams;

// Stream k starts at k·stride: a whole number of cache lines plus one, so that
// streams of 1024·m joints do not all share their address modulo 4096.
size_t stream_stride(size_t padded) { return (padded * 4 + 63) / 64 * 64 + 64; }

void fill(float* p, size_t n, float v) {
  for (size_t i = 0; i < n; ++i) p[i] = v;
}
void fill(int32_t* p, size_t n, int32_t v) {
  for (size_t i = 0; i < n; ++i) p[i] = v;
}

bool animated_channel(const std::vector<TrackHeader>& tracks) {
  for (const TrackHeader& t : tracks)
    if (t.kind == TrackKind::animated) return true;
  return false;
}

// Calls load(j) for every real joint whose lane in (frame0, frame1) is stale, unless
// `fresh` shows there is none, then finish() (what the loads queued); then updates
// `fresh`. (The two are taken by reference: passed by value, the table refresh's
// lambda was built in 8-byte stores and copied by 16-byte loads waiting for them.)
template <class Load, class Finish>
void refresh_channel(Context::State& s, FreshFrames& fresh, const int32_t* frame0, const int32_t* frame1,
                     int32_t frame, Load&& load, Finish&& finish) {
  if (fresh.contains(frame)) return;
  fresh = FreshFrames{};  // until this refresh completes: a load that throws leaves lanes changed
  const size_t found = s.kernels->find_stale(frame0, frame1, s.padded, frame, s.stale_lanes.data());
  try {
    for (size_t k = 0; k < found; ++k)
      if (s.stale_lanes[k] < s.joints) load(s.stale_lanes[k]);
    finish();
  } catch (...) {
    s.abandon_queued();  // (what was queued stays stale, its cursors hold their keys)
    throw;
  }
  // The frames for which no lane is stale (padding lanes never are).
  const simd::FrameWindow w = s.kernels->frame_window(frame0, frame1, s.padded);
  fresh = FreshFrames{w.from, w.until};
}

// One cursor slot for each animated velocity_chained track of `views`, pointed to by
// its cache.
template <class Cache, class Slot>
void give_cursor_slots(const std::vector<codec::TrackView>& views, std::vector<Cache>& caches,
                       std::vector<Slot>& slots) {
  size_t chained = 0;
  for (const codec::TrackView& view : views) chained += chained_animated(view) ? 1 : 0;
  slots.assign(chained, Slot{});
  size_t next = 0;
  for (size_t j = 0; j < views.size(); ++j)
    caches[j].chain = chained_animated(views[j]) ? &slots[next++] : nullptr;
}

// Copies `row` (kWidth values: `lanes`, the stream of each) into joint j's lanes and
// frame0, where the segment begins: a frame step is this copy. The lane's frame1 is
// left at the end of a segment before this one, at most its new frame0, so that the
// lane reads as stale for every frame (find_stale) until a search copies it whole
// (copy_row_at). The context's window of fresh frames comes from the step frames, not
// from the lanes, so nothing else reads frame1 until then; and a frame step is one
// 4-byte store fewer a row (the kernel's vector loads of the lanes wait for these
// stores: bench/README.md, "What limits").
template <size_t kWidth>
[[gnu::always_inline]] inline void step_row(const float* row, float* const* lanes, int32_t* frame0, size_t j,
                                            int32_t from) {
  for (size_t k = 0; k < kWidth; ++k) lanes[k][j] = row[k];
  frame0[j] = from;
}

// Joint j's row of the segment holding `frame`, copied into its lanes.
template <size_t kWidth>
[[gnu::always_inline]] inline void copy_row_at(const TableChannel& channel, float* const* lanes,
                                               int32_t* frame0, int32_t* frame1, size_t j, uint32_t frame) {
  const float* row = channel.row(channel.row_at(channel.tracks[j], frame));
  const TableChannel::Frames frames = TableChannel::frames_after(row, kWidth);
  step_row<kWidth>(row, lanes, frame0, j, frames.frame0);
  frame1[j] = frames.frame1;
}

// Calls copy(width) with `width`, the rows' width, as a constant, so that the copies are
// unrolled: the widths of runtime/segment_table.cpp's rows (slerp180, onlerp and nlerp 9,
// straightforward 8; expmap, translations and scales 6).
template <class Copy>
void with_row_width(size_t width, Copy copy) {
  with_constant_width<9, 8, 6>(width, copy);
}

// Playing forward up to this many frames past the end of the fresh window, the rows
// are copied from the frame steps (of a SegmentTable, or decoded ahead); further (a
// jump), the lanes are searched.
constexpr int32_t kMaxSteppedFrames = 4;

bool stepping_forward(const FreshFrames& fresh, uint32_t frame) {
  const int32_t past_end = int32_t(frame) - fresh.until;
  return fresh.from < fresh.until && past_end >= 0 && past_end < kMaxSteppedFrames;
}

// Playing forward onto or just past the frame where the fresh window ends, the stale
// lanes are the tracks with a segment begun at one of the key frames from the
// window's end to `frame` (TableChannel::step_frames): copies those step rows, in
// the table's order (a track with a segment begun at two of them, twice: the later
// one stays), with no lane searched and no key looked up, and no frame1 written
// (step_row), and moves the window on: from the last of those key frames to the next.
// False (nothing done) for any other frame.
bool step_past_window_end(FreshFrames& fresh, int32_t* frame0, const TableChannel& channel,
                          const std::vector<float*>& lanes, uint32_t frame) {
  if (!stepping_forward(fresh, frame) || channel.step_frames.empty()) return false;
  const std::vector<TableChannel::StepFrame>& steps = channel.step_frames;
  const auto is_until_entry = [&](uint32_t at) {
    return size_t(at) + 1 < steps.size() && steps[at].frame == fresh.until;
  };
  uint32_t at = fresh.until_step;  // (stepping on: the next entry; after a search, looked up once)
  if (!is_until_entry(at)) at = channel.step_frame_index(fresh.until);
  if (!is_until_entry(at)) return false;
  uint32_t end = at;  // (at most kMaxSteppedFrames entries; the end entry, at the last frame, or the
                      // guard stops it)
  while (size_t(end) + 1 < steps.size() && steps[end].frame <= int32_t(frame)) ++end;
  with_row_width(lanes.size(), [&](auto width) {
    // The step rows of entries [at, end) follow each other, each with its frames.
    const uint32_t first = steps[at].first, stop = steps[end].first;
    const float* row = channel.row(channel.first_step_row() + first);
    const uint32_t* joints = channel.step_joints.data();
    for (uint32_t k = first; k < stop; ++k, row += width + TableChannel::kFrameFloats)
      step_row<width>(row, lanes.data(), frame0, joints[k], TableChannel::frames_after(row, width).frame0);
  });
  fresh = FreshFrames{steps[end - 1].frame, steps[end].frame, end};
  return true;
}

// The streams of a channel's rows' slots.
template <size_t N>
std::vector<float*> slot_streams(const TableChannel& channel, const std::array<float*, N>& streams) {
  std::vector<float*> out;
  for (uint8_t s : channel.slots) out.push_back(streams.at(s));
  return out;
}

// One aligned pool for every stream of s.padded lanes (padding lanes: identity).
void allocate_streams(Context::State& s) {
  const size_t stride = stream_stride(s.padded);
  s.pool = allocate_aligned(stride * kStreams);
  std::memset(s.pool.get(), 0, stride * kStreams);
  size_t next = 0;
  const auto floats = [&] { return reinterpret_cast<float*>(s.pool.get() + stride * next++); };
  const auto ints = [&] { return reinterpret_cast<int32_t*>(s.pool.get() + stride * next++); };
  RotationStore& r = s.rotation;
  for (float*& p : r.a) p = floats();
  for (float*& p : r.b) p = floats();
  for (float*& p : r.c) p = floats();
  for (float*& p : r.d) p = floats();
  r.rate = floats();
  r.frame0 = ints();
  r.frame1 = ints();
  for (VectorStore* v : {&s.translation, &s.scale}) {
    for (float*& p : v->value) p = floats();
    for (float*& p : v->velocity) p = floats();
    v->frame0 = ints();
    v->frame1 = ints();
  }
  fill(r.a[3], s.padded, 1.0f);  // padding lanes: identity rotations
  fill(s.scale.value[0], s.padded, 1.0f);
  fill(s.scale.value[1], s.padded, 1.0f);
  fill(s.scale.value[2], s.padded, 1.0f);
  s.stale_lanes.resize(s.padded);
}

// The streams as the kernels read them.
void bind_kernel_args(Context::State& s, const CompressedClip& clip) {
  const RotationStore& r = s.rotation;
  simd::SampleArgs& a = s.args;
  for (int c = 0; c < 4; ++c) {
    a.rotation.a[c] = r.a[c];
    a.rotation.b[c] = r.b[c];
  }
  for (int c = 0; c < 3; ++c) {
    a.rotation.c[c] = r.c[c];
    a.rotation.d[c] = r.d[c];
  }
  a.rotation.rate = r.rate;
  a.rotation.frame0 = r.frame0;
  const auto bind = [](simd::VectorStreams& out, const VectorStore& v, bool animated) {
    for (int c = 0; c < 3; ++c) {
      out.value[c] = v.value[c];
      out.velocity[c] = v.velocity[c];
    }
    out.frame0 = v.frame0;
    out.animated = animated;
  };
  bind(a.translation, s.translation, animated_channel(clip.translations));
  bind(a.scale, s.scale, animated_channel(clip.scales));
  a.count = s.joints;
}

// The stream pool of a context of `clip` and what its kernels are given.
void bind_streams(Context::State& s, const CompressedClip& clip, Variant variant, Isa isa) {
  s.clip = &clip;
  s.variant = variant;
  s.isa = isa;
  s.kernels = &simd::kernels_for(isa);
  s.joints = clip.num_joints();
  s.num_samples = clip.num_samples;
  s.sample_rate = clip.sample_rate;
  s.padded = (s.joints + simd::kBlock - 1) / simd::kBlock * simd::kBlock;
  if (s.padded == 0) s.padded = simd::kBlock;
  allocate_streams(s);
  bind_kernel_args(s, clip);
}

// How many of `views` a key batch of type Batch takes.
template <class Batch>
size_t taken_by(const std::vector<codec::TrackView>& views) {
  size_t count = 0;
  for (const codec::TrackView& view : views) count += Batch::takes(view) ? 1 : 0;
  return count;
}

// What a decoding context keeps per track: the validated views, each track's last
// segment, the cursors of its chained tracks, their crossing queue, the seek index.
void keep_decoders(Context::State& s, TrackViews views, const SeekIndex* seek_index) {
  s.views = std::move(views);
  s.rotation_caches.resize(s.joints);
  s.translation_caches.resize(s.joints);
  s.scale_caches.resize(s.joints);
  give_cursor_slots(s.views.rotation, s.rotation_caches, s.rotation_chains);
  give_cursor_slots(s.views.translation, s.translation_caches, s.translation_chains);
  give_cursor_slots(s.views.scale, s.scale_caches, s.scale_chains);
  s.crossings = std::make_unique<ChainCrossingBatch>(s.rotation_chains.size());
  // The batches, sized for the tracks they take (translations and scales are flushed
  // one channel at a time), then those tracks prepared, their numbers in their caches.
  const size_t rotations = taken_by<RotationKeyBatch>(s.views.rotation);
  const size_t translations = taken_by<VectorKeyBatch>(s.views.translation);
  const size_t scales = taken_by<VectorKeyBatch>(s.views.scale);
  s.rotation_keys = std::make_unique<RotationKeyBatch>(rotations, rotations);
  s.vector_keys = std::make_unique<VectorKeyBatch>(std::max(translations, scales), translations + scales);
  const auto prepare = [](auto& batch, const codec::TrackView& view, auto& cache) {
    if (batch.takes(view)) cache.batch_track = batch.prepare(view);
  };
  for (size_t j = 0; j < s.joints; ++j) {
    prepare(*s.rotation_keys, s.views.rotation[j], s.rotation_caches[j]);
    prepare(*s.vector_keys, s.views.translation[j], s.translation_caches[j]);
    prepare(*s.vector_keys, s.views.scale[j], s.scale_caches[j]);
  }
  if (seek_index)
    for (size_t j = 0; j < s.joints; ++j) s.rotation_caches[j].snapshots = &seek_index->tracks().joints[j];
  const Codec codec = s.clip->codec;
  s.rotation_ahead = std::make_unique<AheadSteps<RotationSegment>>(
      s.views.rotation, s.rotation_caches, s.rotation, codec, s.num_samples, s.crossings.get());
  s.translation_ahead = std::make_unique<AheadSteps<VectorSegment>>(s.views.translation, s.translation_caches,
                                                                    s.translation, codec, s.num_samples);
  s.scale_ahead = std::make_unique<AheadSteps<VectorSegment>>(s.views.scale, s.scale_caches, s.scale, codec,
                                                              s.num_samples);
}

// Throws unless `isa` runs here.
void check_isa(Isa isa) {
  if (!isa_supported(isa))
    throw Error(
        std::string("instruction set '") + isa_name(isa) +
        "' is not supported by this CPU or operating system (best supported: " + isa_name(best_isa()) + ")");
}

}  // namespace
}  // namespace runtime

using namespace runtime;

Context::State::State() = default;
Context::State::~State() = default;

void Context::State::abandon_queued() {
  if (crossings) crossings->abandon();
  if (rotation_keys) rotation_keys->abandon();
  if (vector_keys) vector_keys->abandon();
}

void Context::State::invalidate() {
  abandon_queued();
  // frame0 = 1 > frame1 = 0 is stale for every frame; padding lanes never are.
  for (int32_t* f0 : {rotation.frame0, translation.frame0, scale.frame0}) {
    fill(f0, joints, 1);
    fill(f0 + joints, padded - joints, 0);
  }
  for (int32_t* f1 : {rotation.frame1, translation.frame1, scale.frame1}) {
    fill(f1, joints, 0);
    fill(f1 + joints, padded - joints, kNeverFrame);
  }
  for (RotationCache& cache : rotation_caches) cache.segment = RotationSegment{};
  for (auto* caches : {&translation_caches, &scale_caches})
    for (VectorCache& cache : *caches) cache.segment = VectorSegment{};
  for (auto& chain : rotation_chains) chain.reset();
  for (auto* chains : {&translation_chains, &scale_chains})
    for (auto& chain : *chains) chain.reset();
  fresh_rotation = fresh_translation = fresh_scale = FreshFrames{};
  if (rotation_ahead) rotation_ahead->reset();  // (a table context has none)
  for (auto* ahead : {translation_ahead.get(), scale_ahead.get()})
    if (ahead) ahead->reset();
}

void Context::State::prepare_from_table(uint32_t frame) {
  const auto nothing = [] {};
  const auto refresh = [&](FreshFrames& fresh, int32_t* frame0, int32_t* frame1, const TableChannel& channel,
                           const std::vector<float*>& lanes) {
    if (fresh.contains(int32_t(frame))) return;
    if (step_past_window_end(fresh, frame0, channel, lanes, frame)) return void(++table_steps);
    refresh_channel(
        *this, fresh, frame0, frame1, int32_t(frame),
        [&](size_t j) {
          with_row_width(lanes.size(), [&](auto width) {
            copy_row_at<width>(channel, lanes.data(), frame0, frame1, j, frame);
          });
        },
        nothing);
  };
  refresh(fresh_rotation, rotation.frame0, rotation.frame1, table->rotation, rotation_slots);
  refresh(fresh_translation, translation.frame0, translation.frame1, table->translation, translation_slots);
  refresh(fresh_scale, scale.frame0, scale.frame1, table->scale, scale_slots);
}

void Context::State::refresh_stale(uint32_t lookup_frame) {
  if (table) return prepare_from_table(lookup_frame);
  const int32_t frame = int32_t(lookup_frame);
  const std::vector<Transformd>& bind = clip->skeleton.bind_pose;
  const auto flush_queued = [&] {
    rotation_keys->flush(*kernels, rotation);
    crossings->flush(*kernels, rotation);
  };
  const auto refresh_rotation = [&](size_t j) {
    RotationCache& cache = rotation_caches[j];
    const codec::TrackView& view = views.rotation[j];
    if (view.header.kind != TrackKind::animated)  // (its cache is not read: nothing to keep)
      return write_constant_rotation(rotation, clip->codec, j,
                                     constant_rotation_value(view, bind[j].rotation));
    if (chained_animated(view)) {
      std::optional<codec::RotationChainCursor>& slot = *cache.chain;
      const uint32_t key =
          key_holding(view, lookup_frame, slot ? std::optional<uint32_t>(slot->key) : std::nullopt);
      if (!crossings->add(view, slot, key, j, *cache.snapshots))
        write_chained_rotation(rotation, j, view, *slot);
      return;
    }
    if (cache.batch_track != kNotBatched)
      return rotation_keys->add(cache.batch_track, key_after(view, lookup_frame, cache.segment), j,
                                cache.segment);
    fetch_rotation(view, bind[j].rotation, lookup_frame, cache);
    write_rotation(rotation, clip->codec, j, cache.segment);
  };
  // Fresh, or stepped forward from the segments decoded ahead; else (disarming them) refreshed.
  // Only a context refreshed twice in a row on this thread ("hot") decodes ahead: in a
  // crowd (decoding contexts sampled in turn; table contexts do not count) a queue is out
  // of the cache by its next step, and its reads cost more than they spare (1000
  // instances, bench_crowd.cpp: 22–38 % slower). (A velocity_chained one stepping already
  // goes on: leaving the queue would leave its cursors ahead of its lanes.)
  static thread_local const State* last_refreshed = nullptr;
  const bool hot = std::exchange(last_refreshed, this) == this;
  const auto fresh_or_stepped = [&](auto& ahead, FreshFrames& fresh, auto& caches, auto& batch) {
    if (fresh.contains(frame)) return true;
    const bool forward = stepping_forward(fresh, lookup_frame);
    if (forward && ahead.step(fresh, caches, batch, *kernels, frame, hot)) return true;
    ahead.disarm(caches, forward && hot);
    return false;
  };
  if (!fresh_or_stepped(*rotation_ahead, fresh_rotation, rotation_caches, *rotation_keys))
    refresh_channel(*this, fresh_rotation, rotation.frame0, rotation.frame1, frame, refresh_rotation,
                    flush_queued);
  const auto refresh_vectors = [&](FreshFrames& fresh, VectorStore& store,
                                   const std::vector<codec::TrackView>& tracks,
                                   std::vector<VectorCache>& caches, auto bind_of, auto& ahead) {
    if (fresh_or_stepped(ahead, fresh, caches, *vector_keys)) return;
    refresh_channel(
        *this, fresh, store.frame0, store.frame1, frame,
        [&](size_t j) {
          VectorCache& cache = caches[j];
          const codec::TrackView& view = tracks[j];
          if (view.header.kind != TrackKind::animated)  // (its cache is not read: nothing to keep)
            return write_constant_vector(store, j, constant_vector_value(view, bind_of(j)));
          if (cache.batch_track != kNotBatched)
            return vector_keys->add(cache.batch_track, key_after(view, lookup_frame, cache.segment), j,
                                    cache.segment);
          fetch_vector(view, bind_of(j), lookup_frame, cache);
          write_vector(store, j, cache.segment);
        },
        [&] { vector_keys->flush(*kernels, store); });
  };
  refresh_vectors(
      fresh_translation, translation, views.translation, translation_caches,
      [&](size_t j) { return bind[j].translation; }, *translation_ahead);
  refresh_vectors(
      fresh_scale, scale, views.scale, scale_caches, [&](size_t j) { return bind[j].scale; }, *scale_ahead);
}

Context::Context(const CompressedClip& clip) : Context(clip, clip.variant, default_isa()) {}

Context::Context(const CompressedClip& clip, Variant variant, Isa isa, const SeekIndex* seek_index)
    : state_(std::make_unique<State>()) {
  if (seek_index && &seek_index->clip() != &clip)
    throw Error("seek index was built for clip '" + seek_index->clip().name +
                "' at another address, not for clip '" + clip.name + "'");
  TrackViews views = validated_track_views(clip);  // throws on a malformed clip
  if (!variant_supports(clip.codec, variant))
    throw Error(std::string("decoder variant '") + variant_name(variant) + "' cannot play the " +
                codec_name(clip.codec) +
                " codec (default for it: " + variant_name(default_variant(clip.codec)) + ")");
  check_isa(isa);
  bind_streams(*state_, clip, variant, isa);
  keep_decoders(*state_, std::move(views), seek_index);
  state_->invalidate();
}

Context::Context(const SegmentTable& table) : Context(table, default_isa()) {}

// Nothing is decoded: no track views, segment caches, cursors or crossing queue (most
// of a decoding context's memory, ~41 of ~50 KB for 44 joints: a crowd's instances
// stay small). The clip was validated by the table.
Context::Context(const SegmentTable& table, Isa isa) : state_(std::make_unique<State>()) {
  check_isa(isa);
  State& s = *state_;
  bind_streams(s, table.clip(), table.variant(), isa);
  s.table = &table.rows();
  s.rotation_slots = slot_streams(s.table->rotation, lane_streams(s.rotation));
  s.translation_slots = slot_streams(s.table->translation, lane_streams(s.translation));
  s.scale_slots = slot_streams(s.table->scale, lane_streams(s.scale));
  for (const auto* slots : {&s.rotation_slots, &s.translation_slots, &s.scale_slots})
    if (slots->size() != 9 && slots->size() != 8 && slots->size() != 6)  // what step_row unrolls
      throw Error("segment table rows of " + std::to_string(slots->size()) +
                  " values: not a layout of this build");
  s.invalidate();
}

Context::~Context() = default;
Context::Context(Context&&) noexcept = default;
Context& Context::operator=(Context&&) noexcept = default;

Variant Context::variant() const { return state_->variant; }
Isa Context::isa() const { return state_->isa; }
const CompressedClip& Context::clip() const { return *state_->clip; }
void Context::reset() { state_->invalidate(); }

}  // namespace vela
