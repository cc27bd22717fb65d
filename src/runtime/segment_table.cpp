// SegmentTable: every segment of every track decoded once, by the functions a
// Context's refresh uses, and kept as the lane values that refresh would write.
#include "vela/segment_table.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "runtime/lane_writers.h"
#include "runtime/segment_fetch.h"
#include "runtime/segment_table_rows.h"
#include "vela/error.h"

namespace vela {
namespace {

using runtime::TableChannel;

// The streams `variant`'s kernel reads (simd/kernels_impl.h).
std::vector<uint8_t> rotation_slots(Variant variant) {
  using runtime::kSlotA, runtime::kSlotB, runtime::kSlotC, runtime::kSlotD, runtime::kSlotRate;
  switch (variant) {
    case Variant::straightforward:  // q ⊗ (axis·sin h, cos h): q, axis, rate
      return {kSlotA, kSlotA + 1, kSlotA + 2, kSlotA + 3, kSlotC, kSlotC + 1, kSlotC + 2, kSlotRate};
    case Variant::slerp180_sincos:  // cos h·q + sin h·e: q, e, rate
    case Variant::slerp180_poly5:
    case Variant::slerp180_poly7:
    case Variant::onlerp:
    case Variant::nlerp:  // nlerp(q0, q1, rate·u)
      return {kSlotA,     kSlotA + 1, kSlotA + 2, kSlotA + 3, kSlotB,
              kSlotB + 1, kSlotB + 2, kSlotB + 3, kSlotRate};
    case Variant::expmap_poly:  // exp(v0 + u·delta)
    case Variant::expmap_sincos:
      return {kSlotC, kSlotC + 1, kSlotC + 2, kSlotD, kSlotD + 1, kSlotD + 2};
  }
  throw Error("segment table: unknown decoder variant " + std::to_string(int(variant)));
}

// Translations and scales: value and velocity, every stream (runtime::lane_streams).
constexpr std::array<uint8_t, runtime::kVectorLaneStreams> kVectorSlots = {0, 1, 2, 3, 4, 5};

// One lane of each stream, written as a Context's lane would be, then read back as a
// row of the channel (its frames checked against the track's).
struct RotationLane {
  float a[4] = {}, b[4] = {}, c[3] = {}, d[3] = {}, rate = 0;
  int32_t frame0 = 0, frame1 = 0;
  runtime::RotationStore store() {
    runtime::RotationStore r{};
    for (int i = 0; i < 4; ++i) r.a[i] = a + i, r.b[i] = b + i;
    for (int i = 0; i < 3; ++i) r.c[i] = c + i, r.d[i] = d + i;
    r.rate = &rate;
    r.frame0 = &frame0;
    r.frame1 = &frame1;
    return r;
  }
};
struct VectorLane {
  float value[3] = {}, velocity[3] = {};
  int32_t frame0 = 0, frame1 = 0;
  runtime::VectorStore store() {
    runtime::VectorStore v{};
    for (int i = 0; i < 3; ++i) v.value[i] = value + i, v.velocity[i] = velocity + i;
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

// Writes the row `store` (one lane, written for segment `key` of track t) holds, and
// its frames, into its place (key_rows). Throws if the lane's frames are not the
// track's key frames: the table holds those.
template <class Store>
void write_row(TableChannel& channel, const Store& store, const codec::TrackView& view,
               const TableChannel::Track& t, uint32_t key) {
  const std::span<const uint32_t> frames = key_frames(view);  // (as Context's copy_row_at writes them)
  const int32_t frame0 = int32_t(frames[key]), frame1 = int32_t(frames[key + 1]);
  if (*store.frame0 != frame0 || *store.frame1 != frame1)
    throw Error("segment " + std::to_string(key) + " spans frames " + std::to_string(*store.frame0) + "–" +
                std::to_string(*store.frame1) + ", not its keys' " + std::to_string(frame0) + "–" +
                std::to_string(frame1));
  const auto streams = runtime::lane_streams(store);
  const uint32_t index = channel.key_rows[size_t(t.first_key) + key];
  float* row = channel.values.data() + size_t(index) * channel.stride();
  for (uint8_t s : channel.slots) *row++ = streams[s][0];
  row[0] = std::bit_cast<float>(frame0);
  row[1] = std::bit_cast<float>(frame1);
}

// Segments of a track: one per key but the last; a constant or bind track has one
// (as has a malformed animated track: decoding it throws).
uint32_t segments_of(const codec::TrackView& view) {
  const bool animated = view.header.kind == TrackKind::animated && view.frames.size() >= 2;
  return animated ? uint32_t(view.frames.size() - 1) : 1;
}

void add_rotation_track(TableChannel& channel, const TableChannel::Track& t, Codec codec,
                        const codec::TrackView& view, const Quatd& bind) {
  RotationLane lane;
  runtime::RotationStore store = lane.store();
  if (runtime::chained_animated(view)) {  // as the Context's cursors walk
    std::optional<codec::RotationChainCursor> cursor;
    for (uint32_t key = 0; key < segments_of(view); ++key) {
      codec::move_cursor(view, key, cursor);
      runtime::write_chained_rotation(store, 0, view, *cursor);
      write_row(channel, store, view, t, key);
    }
    return;
  }
  runtime::RotationCache cache;
  for (uint32_t key = 0; key < segments_of(view); ++key) {
    runtime::fetch_rotation(view, bind, view.frames.empty() ? 0 : view.frames[key], cache);
    runtime::write_rotation(store, codec, 0, cache.segment);
    write_row(channel, store, view, t, key);
  }
}

void add_vector_track(TableChannel& channel, const TableChannel::Track& t, const codec::TrackView& view,
                      const Vec3d& bind) {
  VectorLane lane;
  runtime::VectorStore store = lane.store();
  std::optional<codec::VectorChainCursor> cursor;  // (velocity_chained: walked key after key)
  runtime::VectorCache cache;
  cache.chain = &cursor;
  for (uint32_t key = 0; key < segments_of(view); ++key) {
    runtime::fetch_vector(view, bind, view.frames.empty() ? 0 : view.frames[key], cache);
    runtime::write_vector(store, 0, cache.segment);
    write_row(channel, store, view, t, key);
  }
}

// Whether a track gets the row of each frame (its keys are dense), else is searched.
// (A clip of one sample is sampled at frame 0 only: searched.)
bool dense_keys(const codec::TrackView& view, uint32_t samples) {
  const uint64_t segments = segments_of(view);
  return segments > 1 && samples >= 2 && uint64_t(samples - 1) <= TableChannel::kMaxFramesPerRow * segments;
}

// A searched track's cells: the fewest of 2^shift frames, at most one per segment (so
// that the track's memory stays that of its keys). Tracks of one segment have none.
struct Cells {
  uint32_t shift = TableChannel::kOneCell;
  uint32_t count = 0;                                           // cells covering frames 0 … samples − 2
  uint32_t keys() const { return count == 0 ? 0 : count + 1; }  // (and an end)
};
// (A shift of kOneCell marks a track of one segment: a searched track's is at most
// log2 of the samples, which runtime::check_clip_shape bounds by 2^24.)
static_assert(TableChannel::kOneCell > 24, "a searched track's cell shift could be kOneCell");
Cells cells_of(const codec::TrackView& view, uint32_t samples) {
  const uint32_t segments = segments_of(view);
  if (segments < 2 || dense_keys(view, samples)) return {};
  Cells c{0, samples - 1};  // (samples ≥ 3: the key frames increase from 0 to samples − 1)
  while (c.count > segments) c.count = ((samples - 2) >> ++c.shift) + 1;
  return c;
}

// What a channel of the table holds, counted before it is built (to reserve it, and
// for SegmentTable::bytes_for).
struct ChannelSize {
  uint64_t rows = 0, rows_by_frame = 0, cell_keys = 0, key_rows = 0, step_rows = 0, step_frames = 0;
};

ChannelSize channel_size(const std::vector<codec::TrackView>& views, uint32_t samples) {
  ChannelSize size;
  std::vector<uint32_t> frames;  // where segments begin after 0: at every key but a track's first and last
  for (const codec::TrackView& view : views) {
    size.rows += segments_of(view);
    if (dense_keys(view, samples))
      size.rows_by_frame += samples - 1;
    else
      size.key_rows += segments_of(view);
    size.cell_keys += cells_of(view, samples).keys();
    for (uint32_t key = 1; key < segments_of(view); ++key) frames.push_back(view.frames[key]);
  }
  std::sort(frames.begin(), frames.end());
  size.step_rows = frames.size();
  const auto distinct = std::unique(frames.begin(), frames.end()) - frames.begin();
  size.step_frames = frames.empty() ? 0 : uint64_t(distinct) + 1;  // (and the end entry)
  return size;
}

// Moves `key` on to the segment holding `frame` (frames visited in increasing order:
// one pass over the track's keys, as codec::segment_key finds them).
void advance_to_segment(std::span<const uint32_t> frames, uint32_t frame, uint32_t& key) {
  while (size_t(key) + 2 < frames.size() && frames[key + 1] <= frame) ++key;
}

// A track whose keys' rows are listed from `first_key` on in key_rows (while the table
// is built: every track's): its key frames and, if its keys are dense, its column in
// rows_by_frame, else its cells' keys: the key holding each cell's first frame (and
// the last frame's, the end), in one pass.
TableChannel::Track track_rows(TableChannel& channel, uint32_t first_key, const codec::TrackView& view,
                               uint32_t samples) {
  TableChannel::Track t;
  t.first_key = first_key;
  t.frames = key_frames(view);
  if (dense_keys(view, samples)) {
    t.column = channel.columns++;
    return t;
  }
  const Cells cells = cells_of(view, samples);
  t.cell_shift = cells.shift;
  t.first_cell = uint32_t(channel.cell_keys.size());
  uint32_t key = 0;
  for (uint32_t c = 0; c < cells.keys(); ++c) {
    advance_to_segment(t.frames, std::min<uint64_t>(uint64_t(c) << cells.shift, samples - 2), key);
    channel.cell_keys.push_back(key);
  }
  return t;
}

// Each dense track's row of each frame: that of the segment holding it. key_rows: laid out.
void fill_rows_by_frame(TableChannel& channel, uint32_t samples) {
  channel.rows_by_frame.assign(size_t(channel.columns) * (samples - 1), 0);  // (exactly: bytes_for)
  for (const TableChannel::Track& t : channel.tracks) {
    if (t.column == TableChannel::kSearch) continue;
    uint32_t key = 0;
    for (uint32_t frame = 0; frame + 1 < samples; ++frame) {
      advance_to_segment(t.frames, frame, key);
      channel.rows_by_frame[size_t(frame) * channel.columns + t.column] =
          channel.key_rows[size_t(t.first_key) + key];
    }
  }
}

// A segment begun after frame 0: where, whose, which. (A track's key frames increase
// from 0 to the last frame, runtime::validated_track_views: frame and joint are unique.)
struct SteppedKey {
  uint32_t frame = 0, joint = 0, key = 0;
  bool operator<(const SteppedKey& o) const { return std::tie(frame, joint) < std::tie(o.frame, o.joint); }
};

// The order playing forward enters the rows (TableChannel), from the tracks' key
// frames alone: key_rows, step_frames and step_joints. Track j's keys start at
// tracks[j].first_key in key_rows. `size`: what channel_size counted.
void lay_out_in_step_order(TableChannel& channel, const std::vector<codec::TrackView>& views,
                           const ChannelSize& size, uint32_t samples) {
  std::vector<SteppedKey> stepped;
  stepped.reserve(size.step_rows);
  const uint32_t tracks = uint32_t(channel.tracks.size());
  for (uint32_t j = 0; j < tracks; ++j)
    for (uint32_t key = 1; key < segments_of(views[j]); ++key)
      stepped.push_back({views[j].frames[key], j, key});
  std::sort(stepped.begin(), stepped.end());
  channel.key_rows.assign(size.rows, 0);  // (exactly: bytes_for is what it holds)
  for (uint32_t j = 0; j < tracks; ++j) channel.key_rows[channel.tracks[j].first_key] = j;  // first segments
  if (stepped.empty()) return;
  channel.step_frames.reserve(size.step_frames);
  channel.step_joints.reserve(size.step_rows);
  for (size_t k = 0; k < stepped.size(); ++k) {
    const SteppedKey& s = stepped[k];
    if (k == 0 || s.frame != stepped[k - 1].frame)
      channel.step_frames.push_back({int32_t(s.frame), uint32_t(k)});
    channel.step_joints.push_back(s.joint);
    channel.key_rows[size_t(channel.tracks[s.joint].first_key) + s.key] =
        uint32_t(channel.first_step_row() + k);
  }
  channel.step_frames.push_back({int32_t(samples - 1), uint32_t(stepped.size())});
}

[[noreturn]] void fail_track(const CompressedClip& clip, size_t joint, const char* kind, const Error& e) {
  throw Error("segment table of clip '" + clip.name + "', joint " + std::to_string(joint) + " " + kind +
              ": " + e.what());
}

// Once every row is written: key_rows only for the tracks whose rows are not found by
// frame (a dense track's are, through rows_by_frame).
void keep_key_rows_not_dense(TableChannel& channel, const std::vector<codec::TrackView>& views,
                             const ChannelSize& size) {
  std::vector<uint32_t> kept;
  kept.reserve(size.key_rows);  // (exactly: bytes_for)
  for (size_t j = 0; j < views.size(); ++j) {
    TableChannel::Track& t = channel.tracks[j];
    const auto first = channel.key_rows.begin() + t.first_key;
    if (t.column != TableChannel::kSearch) {
      t.first_key = TableChannel::kSearch;  // (found by frame)
      continue;
    }
    t.first_key = uint32_t(kept.size());
    kept.insert(kept.end(), first, first + segments_of(views[j]));
  }
  channel.key_rows = std::move(kept);
}

template <class AddTrack>
void add_channel(TableChannel& channel, const CompressedClip& clip, const char* kind,
                 const std::vector<codec::TrackView>& views, AddTrack add_track) {
  const ChannelSize size = channel_size(views, clip.num_samples);
  if (size.rows >= TableChannel::kSearch || size.rows_by_frame >= TableChannel::kSearch)
    throw Error("segment table of clip '" + clip.name + "': more " + kind + " segments or frames than it " +
                "can index (2^32)");
  channel.tracks.reserve(views.size());
  channel.cell_keys.reserve(size.cell_keys);  // (exactly: bytes_for)
  uint32_t first_key = 0;
  for (const codec::TrackView& view : views) {
    channel.tracks.push_back(track_rows(channel, first_key, view, clip.num_samples));
    first_key += segments_of(view);
  }
  lay_out_in_step_order(channel, views, size, clip.num_samples);
  fill_rows_by_frame(channel, clip.num_samples);
  channel.values.assign(size.rows * channel.stride(), 0.0f);  // (then each row written in its place)
  for (size_t j = 0; j < views.size(); ++j) {
    try {
      add_track(j);
    } catch (const Error& e) {
      fail_track(clip, j, kind, e);
    }
  }
  keep_key_rows_not_dense(channel, views, size);
}

// The bytes a table with these channel sizes holds (SegmentTable::bytes).
size_t table_bytes(const std::array<ChannelSize, 3>& sizes, const std::array<size_t, 3>& widths,
                   size_t joints) {
  size_t bytes = sizeof(SegmentTable::Rows);
  for (size_t c = 0; c < 3; ++c)
    bytes += sizes[c].rows * (widths[c] + TableChannel::kFrameFloats) * sizeof(float) +
             (sizes[c].rows_by_frame + sizes[c].cell_keys) * sizeof(uint32_t) +
             sizes[c].key_rows * sizeof(uint32_t) + joints * sizeof(TableChannel::Track) + widths[c] +
             sizes[c].step_frames * sizeof(TableChannel::StepFrame) + sizes[c].step_rows * sizeof(uint32_t);
  return bytes;
}

void check_variant(const CompressedClip& clip, Variant variant) {
  if (!variant_supports(clip.codec, variant))
    throw Error("segment table of clip '" + clip.name + "': decoder variant '" + variant_name(variant) +
                "' cannot play the " + codec_name(clip.codec) + " codec");
}

}  // namespace

SegmentTable::SegmentTable(const CompressedClip& clip) : SegmentTable(clip, clip.variant) {}

SegmentTable::SegmentTable(const CompressedClip& clip, Variant variant) : rows_(std::make_unique<Rows>()) {
  check_variant(clip, variant);
  const runtime::TrackViews views = runtime::validated_track_views(clip);  // throws on a malformed clip
  Rows& r = *rows_;
  r.clip = &clip;
  r.variant = variant;
  r.rotation.slots = rotation_slots(variant);
  r.translation.slots = r.scale.slots = std::vector<uint8_t>(kVectorSlots.begin(), kVectorSlots.end());
  const std::vector<Transformd>& bind = clip.skeleton.bind_pose;
  add_channel(r.rotation, clip, "rotation", views.rotation, [&](size_t j) {
    add_rotation_track(r.rotation, r.rotation.tracks[j], clip.codec, views.rotation[j], bind[j].rotation);
  });
  add_channel(r.translation, clip, "translation", views.translation, [&](size_t j) {
    add_vector_track(r.translation, r.translation.tracks[j], views.translation[j], bind[j].translation);
  });
  add_channel(r.scale, clip, "scale", views.scale,
              [&](size_t j) { add_vector_track(r.scale, r.scale.tracks[j], views.scale[j], bind[j].scale); });
}

SegmentTable::~SegmentTable() = default;
SegmentTable::SegmentTable(SegmentTable&&) noexcept = default;
SegmentTable& SegmentTable::operator=(SegmentTable&&) noexcept = default;

const SegmentTable::Rows& SegmentTable::rows() const {
  if (!rows_) throw Error("SegmentTable: used after it was moved from");
  return *rows_;
}
size_t SegmentTable::bytes_for(const CompressedClip& clip, Variant variant) {
  check_variant(clip, variant);
  const runtime::TrackViews views = runtime::validated_track_views(clip);  // throws on a malformed clip
  const uint32_t n = clip.num_samples;
  return table_bytes(
      {channel_size(views.rotation, n), channel_size(views.translation, n), channel_size(views.scale, n)},
      {rotation_slots(variant).size(), kVectorSlots.size(), kVectorSlots.size()}, views.rotation.size());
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
    bytes += c->values.capacity() * sizeof(float) + c->rows_by_frame.capacity() * sizeof(uint32_t) +
             c->cell_keys.capacity() * sizeof(uint32_t) + c->key_rows.capacity() * sizeof(uint32_t) +
             c->tracks.capacity() * sizeof(runtime::TableChannel::Track) + c->slots.capacity() +
             c->step_frames.capacity() * sizeof(runtime::TableChannel::StepFrame) +
             c->step_joints.capacity() * sizeof(uint32_t);
  return bytes;
}

}  // namespace vela
