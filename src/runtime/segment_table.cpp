// SegmentTable: every segment of every track decoded once, by the functions a
// Context's refresh uses, and kept as the lane values that refresh would write.
#include "vela/segment_table.h"

#include <cstring>
#include <optional>
#include <string>

#include "runtime/lane_writers.h"
#include "runtime/segment_fetch.h"
#include "runtime/segment_table_rows.h"
#include "vela/error.h"

namespace vela {
namespace {

using runtime::TableChannel;

// The streams `variant`'s kernel reads (simd/kernels_impl.h), in RotationStore order:
// a 0–3, b 4–7, c 8–10, d 11–13, rate 14.
std::vector<uint8_t> rotation_slots(Variant variant) {
  switch (variant) {
    case Variant::straightforward:  // q ⊗ (axis·sin h, cos h)
      return {0, 1, 2, 3, 8, 9, 10, 14};
    case Variant::slerp180_sincos:  // cos h·q + sin h·e
    case Variant::slerp180_poly5:
    case Variant::slerp180_poly7:
    case Variant::onlerp:
    case Variant::nlerp:  // nlerp(q0, q1, rate·u)
      return {0, 1, 2, 3, 4, 5, 6, 7, 14};
    case Variant::expmap_poly:  // exp(v0 + u·delta)
    case Variant::expmap_sincos:
      return {8, 9, 10, 11, 12, 13};
  }
  throw Error("segment table: unknown decoder variant " + std::to_string(int(variant)));
}

// One lane of each stream, written as a Context's lane would be, then read back as a
// row of the channel (its frames checked against the track's).
struct RotationLane {
  float lanes[runtime::kRotationLaneStreams] = {};
  int32_t frame0 = 0, frame1 = 0;
  runtime::RotationStore store() {
    runtime::RotationStore r{};
    for (int c = 0; c < 4; ++c) r.a[c] = lanes + c;
    for (int c = 0; c < 4; ++c) r.b[c] = lanes + 4 + c;
    for (int c = 0; c < 3; ++c) r.c[c] = lanes + 8 + c;
    for (int c = 0; c < 3; ++c) r.d[c] = lanes + 11 + c;
    r.rate = lanes + 14;
    r.frame0 = &frame0;
    r.frame1 = &frame1;
    return r;
  }
};
struct VectorLane {
  float lanes[runtime::kVectorLaneStreams] = {};
  int32_t frame0 = 0, frame1 = 0;
  runtime::VectorStore store() {
    runtime::VectorStore v{};
    for (int c = 0; c < 3; ++c) v.value[c] = lanes + c;
    for (int c = 0; c < 3; ++c) v.velocity[c] = lanes + 3 + c;
    v.frame0 = &frame0;
    v.frame1 = &frame1;
    return v;
  }
};

// The key frames of a track as its rows' frames (constant and bind tracks: the one
// segment's).
std::span<const uint32_t> key_frames(const codec::TrackView& view) {
  return view.header.kind == TrackKind::animated ? view.frames
                                                 : std::span<const uint32_t>(TableChannel::kOneSegment);
}

// (Throws if the lane's frames are not the track's: what the table does not store.)
template <class Lane>
void append_row(TableChannel& channel, const Lane& lane, const codec::TrackView& view, uint32_t key) {
  const std::span<const uint32_t> frames = key_frames(view);  // (as Context's copy_row writes them)
  const int32_t frame0 = int32_t(frames[key]), frame1 = int32_t(frames[key + 1]);
  if (lane.frame0 != frame0 || lane.frame1 != frame1)
    throw Error("segment " + std::to_string(key) + " spans frames " + std::to_string(lane.frame0) + "–" +
                std::to_string(lane.frame1) + ", not its keys' " + std::to_string(frame0) + "–" +
                std::to_string(frame1));
  for (uint8_t s : channel.slots) channel.values.push_back(lane.lanes[s]);
}

// Segments of a track: one per key but the last; a constant or bind track has one
// (as has a malformed animated track: decoding it throws).
uint32_t segments_of(const codec::TrackView& view) {
  const bool animated = view.header.kind == TrackKind::animated && view.frames.size() >= 2;
  return animated ? uint32_t(view.frames.size() - 1) : 1;
}

void add_rotation_track(TableChannel& channel, Codec codec, const codec::TrackView& view, const Quatd& bind) {
  RotationLane lane;
  runtime::RotationStore store = lane.store();
  if (runtime::chained_animated(view)) {  // as the Context's cursors walk
    std::optional<codec::RotationChainCursor> cursor;
    for (uint32_t key = 0; key < segments_of(view); ++key) {
      codec::move_cursor(view, key, cursor);
      runtime::write_chained_rotation(store, 0, view, *cursor);
      append_row(channel, lane, view, key);
    }
    return;
  }
  runtime::RotationCache cache;
  for (uint32_t key = 0; key < segments_of(view); ++key) {
    runtime::fetch_rotation(view, bind, view.frames.empty() ? 0 : view.frames[key], cache);
    runtime::write_rotation(store, codec, 0, cache.segment);
    append_row(channel, lane, view, key);
  }
}

void add_vector_track(TableChannel& channel, const codec::TrackView& view, const Vec3d& bind) {
  VectorLane lane;
  runtime::VectorStore store = lane.store();
  std::optional<codec::VectorChainCursor> cursor;  // (velocity_chained: walked key after key)
  runtime::VectorCache cache;
  cache.chain = &cursor;
  for (uint32_t key = 0; key < segments_of(view); ++key) {
    runtime::fetch_vector(view, bind, view.frames.empty() ? 0 : view.frames[key], cache);
    runtime::write_vector(store, 0, cache.segment);
    append_row(channel, lane, view, key);
  }
}

// Joint j's track, its rows just added from `first_row` on: its key frames and, if
// its keys are dense, where its keys by frame start (each frame's the key of the
// segment a Context's refresh would decode).
TableChannel::Track track_rows(TableChannel& channel, uint32_t first_row, const codec::TrackView& view,
                               uint32_t samples) {
  TableChannel::Track t{first_row, TableChannel::kSearch, key_frames(view)};
  const uint64_t rows = channel.rows() - first_row;
  if (rows <= 1 || uint64_t(samples - 1) > TableChannel::kMaxFramesPerRow * rows) return t;
  if (channel.key_at_frame.size() + samples >= TableChannel::kSearch)
    throw Error("more frames than a segment table can index (2^32)");
  t.frame_keys = uint32_t(channel.key_at_frame.size());
  for (uint32_t frame = 0; frame + 1 < samples; ++frame)
    channel.key_at_frame.push_back(codec::segment_key(view.frames, frame));
  return t;
}

template <class AddTrack>
void add_channel(TableChannel& channel, const CompressedClip& clip, const char* kind,
                 const std::vector<codec::TrackView>& views, AddTrack add_track) {
  for (size_t j = 0; j < views.size(); ++j) {
    const uint32_t first_row = uint32_t(channel.rows());
    try {
      add_track(j);
      channel.tracks.push_back(track_rows(channel, first_row, views[j], clip.num_samples));
    } catch (const Error& e) {
      throw Error("segment table of clip '" + clip.name + "', joint " + std::to_string(j) + " " + kind +
                  ": " + e.what());
    }
  }
  channel.values.shrink_to_fit();
  channel.key_at_frame.shrink_to_fit();
}

}  // namespace

SegmentTable::SegmentTable(const CompressedClip& clip) : SegmentTable(clip, clip.variant) {}

SegmentTable::SegmentTable(const CompressedClip& clip, Variant variant) : rows_(std::make_unique<Rows>()) {
  if (!variant_supports(clip.codec, variant))
    throw Error("segment table of clip '" + clip.name + "': decoder variant '" + variant_name(variant) +
                "' cannot play the " + codec_name(clip.codec) + " codec");
  const runtime::TrackViews views = runtime::validated_track_views(clip);  // throws on a malformed clip
  Rows& r = *rows_;
  r.clip = &clip;
  r.variant = variant;
  r.rotation.slots = rotation_slots(variant);
  r.translation.slots = r.scale.slots = {0, 1, 2, 3, 4, 5};
  const std::vector<Transformd>& bind = clip.skeleton.bind_pose;
  add_channel(r.rotation, clip, "rotation", views.rotation, [&](size_t j) {
    add_rotation_track(r.rotation, clip.codec, views.rotation[j], bind[j].rotation);
  });
  add_channel(r.translation, clip, "translation", views.translation,
              [&](size_t j) { add_vector_track(r.translation, views.translation[j], bind[j].translation); });
  add_channel(r.scale, clip, "scale", views.scale,
              [&](size_t j) { add_vector_track(r.scale, views.scale[j], bind[j].scale); });
}

SegmentTable::~SegmentTable() = default;
SegmentTable::SegmentTable(SegmentTable&&) noexcept = default;
SegmentTable& SegmentTable::operator=(SegmentTable&&) noexcept = default;

const SegmentTable::Rows& SegmentTable::rows() const {
  if (!rows_) throw Error("SegmentTable: used after it was moved from");
  return *rows_;
}
const CompressedClip& SegmentTable::clip() const { return *rows().clip; }
Variant SegmentTable::variant() const { return rows().variant; }
size_t SegmentTable::segments() const {
  const Rows& r = rows();
  return r.rotation.rows() + r.translation.rows() + r.scale.rows();
}
size_t SegmentTable::bytes() const {
  const Rows& r = rows();
  size_t bytes = sizeof(Rows);
  for (const runtime::TableChannel* c : {&r.rotation, &r.translation, &r.scale})
    bytes += c->values.capacity() * 4 + c->key_at_frame.capacity() * 4 +
             c->tracks.capacity() * sizeof(runtime::TableChannel::Track) + c->slots.capacity();
  return bytes;
}

}  // namespace vela
