// Reading .vela files: deserialize_vela validates everything before using it.
//
// Order of the checks: envelope (size, magic, version, declared size, checksum),
// header (every count against the documented limits), section table (contiguous,
// inside the file), then sections, each size checked against its counts before
// anything is allocated. Every message is "SOURCE: byte OFFSET: what is wrong".
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <unordered_map>

#include "codec/codecs.h"
#include "io/byte_reader.h"
#include "io/crc32.h"
#include "io/track_rules.h"
#include "io/vela_format.h"
#include "vela/error.h"
#include "vela/quantize.h"
#include "vela/readers.h"
#include "vela/vela_file.h"

namespace vela {
namespace {

namespace fmt = io::format;
using io::ByteReader;

struct SectionSpan {
  uint64_t offset = 0, size = 0;
};

struct Totals {
  uint64_t keys = 0, anchors = 0, params = 0, payload_bytes = 0;
};

class Loader {
 public:
  Loader(std::span<const uint8_t> file, const std::string& source) : file_(file), source_(source) {}

  CompressedClip load() {
    check_envelope();
    read_header();
    read_section_table();
    read_names();
    read_parents();
    read_track_headers();
    read_bind_values();
    read_vertex_distances();
    read_key_frames();
    read_anchors();
    read_params();
    read_payload();
    check_chained_velocities();
    clip_.skeleton.validate(source_);  // a second net: every per-joint rule was checked above
    return std::move(clip_);
  }

 private:
  [[noreturn]] void fail_at(uint64_t offset, const std::string& what) const {
    throw Error(source_ + ": byte " + std::to_string(offset) + ": " + what);
  }
  ByteReader header_reader(uint64_t at) const {
    return ByteReader(file_, at, fmt::kFixedHeaderBytes, source_, "header");
  }
  ByteReader section(fmt::Section id) const {
    const SectionSpan& s = sections_[uint32_t(id) - 1];
    return ByteReader(file_, s.offset, s.offset + s.size, source_,
                      std::string(fmt::section_name(id)) + " section");
  }
  uint64_t section_size(fmt::Section id) const { return sections_[uint32_t(id) - 1].size; }
  // The payload section (its size was checked against the header with the section table).
  std::span<const uint8_t> payload_bytes() const {
    const SectionSpan& s = sections_[uint32_t(fmt::Section::payload) - 1];
    return file_.subspan(size_t(s.offset), size_t(totals_.payload_bytes));
  }
  std::string track_label(fmt::TrackSlot slot) const {
    return "joint " + std::to_string(slot.joint) + " '" + clip_.skeleton.names[slot.joint] + "' " +
           fmt::track_kind_name(slot.kind) + " track";
  }
  uint32_t joints() const { return uint32_t(clip_.skeleton.names.size()); }

  void check_envelope();
  void read_header();
  void read_section_table();
  void read_names();
  void read_parents();
  void read_track_headers();
  // Reads one record into the clip; returns the width of its stored frame gaps.
  uint8_t read_track(ByteReader& in, fmt::TrackSlot slot, fmt::RunningLayout& run);
  void read_bind_values();
  void read_vertex_distances();
  void read_key_frames();
  void read_anchors();
  void read_params();
  void read_payload();
  // velocity_chained: anchors at block starts pointing at their blocks, velocities within a half turn.
  void check_chained_velocities() const;

  std::span<const uint8_t> file_;
  const std::string& source_;
  CompressedClip clip_;
  uint32_t num_joints_ = 0;
  bool kind_major_ = false;
  Totals totals_;
  std::array<SectionSpan, fmt::kNumSections> sections_{};
  std::vector<uint8_t> gap_bits_;  // per track in file order: width of its stored frame gaps
};

void Loader::check_envelope() {
  const uint64_t size = file_.size();
  if (size < fmt::kMagic.size())
    fail_at(0, "file of " + std::to_string(size) + " bytes is too short for a .vela file");
  for (size_t i = 0; i < fmt::kMagic.size(); ++i)
    if (file_[i] != fmt::kMagic[i]) fail_at(i, "not a .vela file (wrong magic number)");
  if (size >= fmt::kVersionAt + 4) {
    const uint32_t version = header_reader(fmt::kVersionAt).u32("format version");
    if (version != kVelaFormatVersion)
      fail_at(fmt::kVersionAt, "format version " + std::to_string(version) +
                                   " is not supported (this build reads " +
                                   std::to_string(kVelaFormatVersion) + ")");
  }
  const uint64_t minimum = fmt::kFixedHeaderBytes + fmt::kChecksumBytes;
  if (size < minimum)
    fail_at(size, "file is truncated: " + std::to_string(size) + " bytes, a .vela file has at least " +
                      std::to_string(minimum));
  const uint64_t declared = header_reader(fmt::kFileBytesAt).u64("file size");
  if (declared != size)
    fail_at(fmt::kFileBytesAt, "the header says the file has " + std::to_string(declared) +
                                   " bytes but it has " + std::to_string(size) +
                                   (size < declared ? " (truncated)" : " (extra bytes)"));
  const uint64_t body = size - fmt::kChecksumBytes;
  const uint32_t stored = ByteReader(file_, body, size, source_, "checksum").u32("checksum");
  const uint32_t computed = io::crc32(file_.first(size_t(body)));
  if (stored != computed)
    fail_at(body, "checksum mismatch: stored " + std::to_string(stored) + ", computed " +
                      std::to_string(computed) + " (the file is corrupt)");
}

void Loader::read_header() {
  ByteReader in = header_reader(fmt::kHeaderBytesAt);
  const uint32_t header_bytes = in.u32("header size");
  in.u64("file size");  // checked by check_envelope
  const uint64_t joints_at = in.position();
  num_joints_ = in.u32("joint count");
  if (num_joints_ == 0 || num_joints_ > kVelaMaxJoints)
    fail_at(joints_at, std::to_string(num_joints_) + " joints (the limit is 1 to " +
                           std::to_string(kVelaMaxJoints) + ")");
  const uint64_t samples_at = in.position();
  clip_.num_samples = in.u32("sample count");
  if (clip_.num_samples == 0 || clip_.num_samples > kVelaMaxSamples)
    fail_at(samples_at, std::to_string(clip_.num_samples) + " samples (the limit is 1 to " +
                            std::to_string(kVelaMaxSamples) + ")");
  const uint64_t rate_at = in.position();
  clip_.sample_rate = in.f64("sample rate");
  if (!(clip_.sample_rate > 0.0 && clip_.sample_rate <= kVelaMaxSampleRate))
    fail_at(rate_at, "sample rate " + std::to_string(clip_.sample_rate) + " is not in (0, " +
                         std::to_string(kVelaMaxSampleRate) + "]");
  const uint8_t codec = in.u8("codec");
  const uint8_t variant = in.u8("variant");
  if (codec > uint8_t(Codec::keyframe)) fail_at(fmt::kCodecAt, "unknown codec " + std::to_string(codec));
  if (variant > uint8_t(Variant::nlerp))
    fail_at(fmt::kVariantAt, "unknown variant " + std::to_string(variant));
  clip_.codec = Codec(codec);
  clip_.variant = Variant(variant);
  if (!variant_supports(clip_.codec, clip_.variant))
    fail_at(fmt::kVariantAt, std::string("variant ") + variant_name(clip_.variant) + " cannot play codec " +
                                 codec_name(clip_.codec));
  const uint8_t layout = in.u8("layout");
  if (layout & ~fmt::kLayoutKnownBits)
    fail_at(fmt::kLayoutAt, "unknown layout flags " + std::to_string(layout));
  kind_major_ = layout & fmt::kLayoutKindMajor;
  if (in.u8("reserved byte") != 0) fail_at(fmt::kReservedAt, "reserved byte is not 0");
  const uint32_t sections = in.u32("section count");
  if (sections != fmt::kNumSections)
    fail_at(fmt::kSectionCountAt,
            std::to_string(sections) + " sections (version 1 has " + std::to_string(fmt::kNumSections) + ")");
  if (header_bytes != fmt::kFixedHeaderBytes + sections * fmt::kSectionEntryBytes)
    fail_at(fmt::kHeaderBytesAt, "header size " + std::to_string(header_bytes) + " does not match " +
                                     std::to_string(sections) + " sections");
  clip_.error_tolerance = in.f64("error tolerance");
  clip_.shell_distance = in.f64("shell distance");
  if (!(std::isfinite(clip_.error_tolerance) && clip_.error_tolerance >= 0))
    fail_at(fmt::kToleranceAt, "error tolerance is not a finite number >= 0");
  if (!(std::isfinite(clip_.shell_distance) && clip_.shell_distance >= 0))
    fail_at(fmt::kShellAt, "shell distance is not a finite number >= 0");
  const auto limited = [&](const char* what, uint64_t limit) {
    const uint64_t at = in.position();
    const uint64_t v = in.u64(what);
    if (v > limit)
      fail_at(at,
              std::string(what) + " " + std::to_string(v) + " exceeds the limit of " + std::to_string(limit));
    return v;
  };
  totals_.keys = limited("key count", kVelaMaxTotalKeys);
  totals_.anchors = limited("anchor count", totals_.keys);
  totals_.params = limited("param count", kVelaMaxParams);
  totals_.payload_bytes = limited("payload size", kVelaMaxPayloadBytes);
}

void Loader::read_section_table() {
  const uint64_t table_end = fmt::kFixedHeaderBytes + fmt::kNumSections * fmt::kSectionEntryBytes;
  const uint64_t body_end = file_.size() - fmt::kChecksumBytes;
  if (table_end > body_end) fail_at(fmt::kFixedHeaderBytes, "file ends inside the section table");
  ByteReader in(file_, fmt::kFixedHeaderBytes, table_end, source_, "section table");
  uint64_t expected_offset = table_end;
  for (uint32_t i = 0; i < fmt::kNumSections; ++i) {
    const uint64_t entry_at = in.position();
    const uint32_t id = in.u32("section id");
    const uint32_t offset = in.u32("section offset");
    const uint32_t size = in.u32("section size");
    if (id != i + 1)
      fail_at(entry_at, "section " + std::to_string(i) + " has id " + std::to_string(id) + ", expected " +
                            std::to_string(i + 1) + " (" + fmt::section_name(fmt::Section(i + 1)) + ")");
    if (offset != expected_offset)
      fail_at(entry_at + 4, std::string(fmt::section_name(fmt::Section(id))) + " section starts at " +
                                std::to_string(offset) + ", expected " + std::to_string(expected_offset));
    if (uint64_t(offset) + size > body_end)
      fail_at(entry_at + 8, std::string(fmt::section_name(fmt::Section(id))) + " section of " +
                                std::to_string(size) + " bytes at " + std::to_string(offset) +
                                " passes the end of the data (" + std::to_string(body_end) + ")");
    sections_[i] = {offset, size};
    expected_offset = uint64_t(offset) + size;
  }
  if (expected_offset != body_end)
    fail_at(expected_offset,
            std::to_string(body_end - expected_offset) + " bytes between the last section and the checksum");
  // Sizes fixed by the header's counts, before anything is allocated from them.
  const auto expect_size = [&](fmt::Section id, uint64_t bytes, const std::string& why) {
    if (section_size(id) != bytes)
      fail_at(sections_[uint32_t(id) - 1].offset, std::string(fmt::section_name(id)) + " section has " +
                                                      std::to_string(section_size(id)) + " bytes, " + why +
                                                      " need " + std::to_string(bytes));
  };
  expect_size(fmt::Section::vertex_distances, 8ull * num_joints_, std::to_string(num_joints_) + " joints");
  expect_size(fmt::Section::params, 4 * totals_.params, std::to_string(totals_.params) + " params");
  expect_size(fmt::Section::payload, totals_.payload_bytes, "the header's payload size");
  const auto expect_at_least = [&](fmt::Section id, uint64_t bytes) {
    if (section_size(id) < bytes)
      fail_at(sections_[uint32_t(id) - 1].offset,
              std::string(fmt::section_name(id)) + " section has " + std::to_string(section_size(id)) +
                  " bytes, too few for " + std::to_string(num_joints_) + " joints");
  };
  expect_at_least(fmt::Section::names, 1ull + 2ull * num_joints_);
  expect_at_least(fmt::Section::parents, num_joints_);
  expect_at_least(fmt::Section::bind_defaults, 0);
  expect_at_least(fmt::Section::track_headers, 3ull * num_joints_);
  if (section_size(fmt::Section::anchors) < totals_.anchors)
    fail_at(sections_[uint32_t(fmt::Section::anchors) - 1].offset,
            "anchors section is too small for " + std::to_string(totals_.anchors) + " anchors");
}

void Loader::read_names() {
  ByteReader in = section(fmt::Section::names);
  const auto read_string = [&](bool may_be_empty) {
    const uint64_t at = in.position();
    const uint64_t length = in.varint("name length", kVelaMaxNameBytes);
    if (length == 0 && !may_be_empty) in.fail_at(at, "empty joint name");
    const auto bytes = in.bytes(length, "name");
    return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  };
  clip_.name = read_string(true);
  clip_.skeleton.names.resize(num_joints_);
  std::unordered_map<std::string_view, uint32_t> seen;
  seen.reserve(num_joints_);
  for (uint32_t j = 0; j < num_joints_; ++j) {
    const uint64_t at = in.position();
    clip_.skeleton.names[j] = read_string(false);
    const auto [it, fresh] = seen.emplace(clip_.skeleton.names[j], j);
    if (!fresh)
      in.fail_at(at, "joint " + std::to_string(j) + " repeats the name '" + clip_.skeleton.names[j] +
                         "' of joint " + std::to_string(it->second));
  }
  in.expect_end();
}

void Loader::read_parents() {
  ByteReader in = section(fmt::Section::parents);
  clip_.skeleton.parents.resize(num_joints_);
  for (uint32_t j = 0; j < num_joints_; ++j) {
    // Stored as parent + 1 (0: a root); a parent comes before its child.
    const uint64_t v = in.varint("parent", j);
    clip_.skeleton.parents[j] = int32_t(v) - 1;
  }
  in.expect_end();
}

void Loader::read_track_headers() {
  ByteReader in = section(fmt::Section::track_headers);
  clip_.rotations.resize(num_joints_);
  clip_.translations.resize(num_joints_);
  clip_.scales.resize(num_joints_);
  gap_bits_.resize(3 * size_t(num_joints_));
  fmt::RunningLayout run;
  for (uint64_t i = 0; i < 3ull * num_joints_; ++i) {
    gap_bits_[i] = read_track(in, fmt::track_slot(kind_major_, i, num_joints_), run);
  }
  in.expect_end();
  const auto expect_total = [&](const char* what, uint64_t held, uint64_t declared) {
    if (held != declared)
      in.fail(std::string("tracks hold ") + std::to_string(held) + " " + what + " but the header says " +
              std::to_string(declared));
  };
  expect_total("keys", run.keys, totals_.keys);
  expect_total("params", run.params, totals_.params);
  expect_total("anchors", run.anchors, totals_.anchors);
}

uint8_t Loader::read_track(ByteReader& in, fmt::TrackSlot slot, fmt::RunningLayout& run) {
  const uint64_t record_at = in.position();
  const auto bad = [&](const std::string& what) { in.fail_at(record_at, track_label(slot) + ": " + what); };
  const uint8_t flags = in.u8("track flags");
  const uint8_t kind = flags & fmt::kTrackKindMask;
  if (flags & ~fmt::kTrackKnownFlags) bad("unknown track flags " + std::to_string(flags));
  if (kind > uint8_t(TrackKind::animated)) bad("unknown track kind " + std::to_string(kind));
  TrackHeader h;
  h.kind = TrackKind(kind);
  uint8_t gap_bits = 0;
  if (h.kind == TrackKind::bind) {
    if (flags & (fmt::kTrackNoWidths | fmt::kTrackHasAnchors))
      bad("a bind track stores nothing but its flags");
  } else {
    if (!(flags & fmt::kTrackNoWidths)) {
      for (uint8_t& b : h.bits) {
        b = in.u8("field widths");
        if (b > kVelaMaxFieldBits)
          bad("a field of " + std::to_string(b) + " bits exceeds " + std::to_string(kVelaMaxFieldBits));
      }
      h.key_bits = uint16_t(in.varint("key bits", UINT16_MAX));
    }
    if (h.kind == TrackKind::constant) {
      h.num_keys = 1;
    } else {
      if (clip_.num_samples < 2) bad("an animated track needs a clip of at least 2 samples");
      h.num_keys = uint32_t(in.varint("key count", clip_.num_samples));
      if (h.num_keys < 2) bad("an animated track has at least 2 keys, not " + std::to_string(h.num_keys));
      // Keys of 0 bits carry nothing: 2 suffice (this also bounds the key frames by the payload).
      // (animated velocity-chained tracks have no fixed key size: each block of keys has a header.)
      if (h.key_bits == 0 && h.num_keys > 2 && !fmt::bits_from_payload(clip_.codec, slot.kind, h))
        bad(std::to_string(h.num_keys) + " keys of 0 bits");
      gap_bits = in.u8("frame gap width");
      if (gap_bits > fmt::kMaxFrameGapBits)
        bad("frame gaps of " + std::to_string(gap_bits) + " bits exceed " +
            std::to_string(fmt::kMaxFrameGapBits));
    }
    h.num_params = uint32_t(in.varint("param count", totals_.params));
  }
  const std::string rule = io::track_rule_problem(clip_.codec, slot.kind, h);
  if (!rule.empty()) bad(rule);
  // velocity_chained stores full values at anchor keys of animated tracks, key 0 first.
  const bool needs_anchors = clip_.codec == Codec::velocity_chained && h.kind == TrackKind::animated;
  if (needs_anchors != bool(flags & fmt::kTrackHasAnchors))
    bad(needs_anchors ? "an animated velocity-chained track has no anchors"
                      : "only animated tracks of the velocity-chained codec have anchors");
  if (needs_anchors) h.num_anchors = uint32_t(in.varint("anchor count", h.num_keys - 1));
  if (needs_anchors && h.num_anchors == 0) bad("an animated velocity-chained track has no anchors");
  const std::span<const uint8_t> payload = payload_bytes();
  // An animated velocity-chained track's size is read from its blocks, once its start is known.
  const bool sized_by_payload = fmt::bits_from_payload(clip_.codec, slot.kind, h);
  fmt::TrackCounts counts;
  if (sized_by_payload) {
    counts = {h.num_keys, h.num_params, h.num_anchors, 1};  // bits: not empty (it has anchors)
  } else {
    counts = fmt::track_counts(clip_.codec, slot.kind, h, payload);
  }
  const uint64_t payload_bits = totals_.payload_bytes * 8;
  uint64_t bit_gap = 0;
  if (flags & fmt::kTrackBitDelta) {
    if (counts.bits == 0) bad("a track without payload bits has a payload gap");
    bit_gap = in.varint("payload gap", payload_bits);
    if (bit_gap == 0) bad("payload gap flag set with a gap of 0");
  }
  const fmt::TrackCounts starts = fmt::expected_starts(run, counts, flags & fmt::kTrackEmptyAtZero, bit_gap);
  if (starts.keys + counts.keys > totals_.keys || starts.params + counts.params > totals_.params ||
      starts.anchors + counts.anchors > totals_.anchors)
    bad("more key frames, params or anchors than the header declares");
  if (sized_by_payload && starts.bits <= payload_bits) {
    TrackHeader placed = h;
    placed.bit_offset = starts.bits;
    counts.bits = track_payload_bits(clip_.codec, slot.kind == 0, placed, payload);
    if (counts.bits == kInvalidTrackBits)
      bad("its velocity blocks at payload bit " + std::to_string(starts.bits) +
          " pass the end of the payload (" + std::to_string(payload_bits) + " bits)");
  }
  if (starts.bits > payload_bits || counts.bits > payload_bits - starts.bits)
    bad(std::to_string(counts.bits) + " bits of keys at payload bit " + std::to_string(starts.bits) +
        " pass the end of the payload (" + std::to_string(payload_bits) + " bits)");
  h.first_key = uint32_t(starts.keys);
  h.first_param = uint32_t(starts.params);
  h.first_anchor = uint32_t(starts.anchors);
  h.bit_offset = starts.bits;
  fmt::advance(run, counts, h.bit_offset);
  fmt::tracks_of(clip_, slot.kind)[slot.joint] = h;
  return gap_bits;
}

void Loader::read_bind_values() {
  ByteReader defaults = section(fmt::Section::bind_defaults);
  ByteReader rest = section(fmt::Section::bind_rest);
  clip_.skeleton.bind_pose.resize(num_joints_);
  for (uint32_t j = 0; j < num_joints_; ++j) {
    Transformd& b = clip_.skeleton.bind_pose[j];
    double* targets[3][4] = {{&b.rotation.x, &b.rotation.y, &b.rotation.z, &b.rotation.w},
                             {&b.translation.x, &b.translation.y, &b.translation.z, nullptr},
                             {&b.scale.x, &b.scale.y, &b.scale.z, nullptr}};
    for (uint32_t kind = 0; kind < 3; ++kind) {
      ByteReader& in = fmt::tracks_of(clip_, kind)[j].kind == TrackKind::bind ? defaults : rest;
      const uint64_t at = in.position();
      const std::string label = track_label({j, kind});
      const uint8_t tag = in.u8("bind value tag");
      const int n = kind == 0 ? 4 : 3;
      if (tag == uint8_t(fmt::BindTag::identity)) continue;  // the defaults of Transformd
      if (tag != uint8_t(fmt::BindTag::float32) && tag != uint8_t(fmt::BindTag::float64))
        in.fail_at(at, label + ": unknown bind value tag " + std::to_string(tag));
      for (int c = 0; c < n; ++c) {
        const double v =
            tag == uint8_t(fmt::BindTag::float32) ? double(in.f32("bind value")) : in.f64("bind value");
        if (!std::isfinite(v)) in.fail_at(at, label + ": bind value is not finite");
        *targets[kind][c] = v;
      }
      if (kind == 0 && !(std::fabs(length(b.rotation) - 1.0) <= kUnitQuatTolerance))
        in.fail_at(at, label + ": bind rotation is not a unit quaternion (length " +
                           std::to_string(length(b.rotation)) + ")");
    }
  }
  defaults.expect_end();
  rest.expect_end();
}

void Loader::read_vertex_distances() {
  ByteReader in = section(fmt::Section::vertex_distances);
  clip_.skeleton.vertex_distance.resize(num_joints_);
  for (uint32_t j = 0; j < num_joints_; ++j) {
    const uint64_t at = in.position();
    const double d = in.f64("vertex distance");
    if (!(std::isfinite(d) && d >= 0))
      in.fail_at(at, "joint " + std::to_string(j) + ": vertex distance is not a finite number >= 0");
    clip_.skeleton.vertex_distance[j] = d;
  }
  in.expect_end();
}

// Frame gaps: for every animated track, keys 1 … n−2 as (difference − 1) in the
// track's width; key 0 is at frame 0 and key n−1 at num_samples − 1.
void Loader::read_key_frames() {
  uint64_t total_bits = 0;
  for (uint64_t i = 0; i < gap_bits_.size(); ++i) {
    const fmt::TrackSlot slot = fmt::track_slot(kind_major_, i, num_joints_);
    const TrackHeader& h = fmt::tracks_of(clip_, slot.kind)[slot.joint];
    if (h.kind == TrackKind::animated) total_bits += uint64_t(h.num_keys - 2) * gap_bits_[i];
  }
  const SectionSpan& span = sections_[uint32_t(fmt::Section::key_frames) - 1];
  if (span.size != (total_bits + 7) / 8)
    fail_at(span.offset, "key frames section has " + std::to_string(span.size) + " bytes, the tracks need " +
                             std::to_string((total_bits + 7) / 8));
  const quant::BitReader bits(file_.subspan(size_t(span.offset), size_t(span.size)));
  clip_.key_frames.resize(size_t(totals_.keys));  // bounded by kVelaMaxTotalKeys and by the payload
  uint64_t bit = 0;
  for (uint64_t i = 0; i < gap_bits_.size(); ++i) {
    const fmt::TrackSlot slot = fmt::track_slot(kind_major_, i, num_joints_);
    const TrackHeader& h = fmt::tracks_of(clip_, slot.kind)[slot.joint];
    if (h.kind != TrackKind::animated) continue;
    uint32_t* frames = clip_.key_frames.data() + h.first_key;
    frames[0] = 0;
    const uint64_t last = clip_.num_samples - 1;
    uint64_t frame = 0;
    for (uint32_t k = 1; k + 1 < h.num_keys; ++k) {
      const uint64_t at = span.offset + bit / 8;
      frame += bits.read(bit, gap_bits_[i]) + 1;
      bit += gap_bits_[i];
      if (frame >= last)
        fail_at(at, track_label(slot) + ": key " + std::to_string(k) + " at frame " + std::to_string(frame) +
                        " is not before the last frame " + std::to_string(last));
      frames[k] = uint32_t(frame);
    }
    frames[h.num_keys - 1] = uint32_t(last);
  }
  if (bit % 8 != 0 && bits.read(bit, int(8 - bit % 8)) != 0)
    fail_at(span.offset + bit / 8, "key frames section: padding bits are not 0");
}

void Loader::read_anchors() {
  ByteReader in = section(fmt::Section::anchors);
  clip_.anchor_keys.resize(size_t(totals_.anchors));  // ≤ section size (≥ 1 byte each)
  for (uint64_t i = 0; i < gap_bits_.size(); ++i) {
    const fmt::TrackSlot slot = fmt::track_slot(kind_major_, i, num_joints_);
    const TrackHeader& h = fmt::tracks_of(clip_, slot.kind)[slot.joint];
    int64_t previous = -1;
    for (uint32_t a = 0; a < h.num_anchors; ++a) {
      const uint64_t at = in.position();
      // Key indices within the track, strictly increasing; stored as differences.
      const int64_t anchor = std::max<int64_t>(previous, 0) + in.zigzag("anchor");
      // No segment starts at the last key, so no anchor is there; the first is key 0.
      if (anchor <= previous || anchor >= int64_t(h.num_keys) - 1 || (a == 0 && anchor != 0))
        in.fail_at(at, track_label(slot) + ": anchor " + std::to_string(a) + " = key " +
                           std::to_string(anchor) +
                           " (anchors start at key 0, increase, and stay below the last key " +
                           std::to_string(h.num_keys - 1) + ")");
      clip_.anchor_keys[h.first_anchor + a] = uint32_t(anchor);
      previous = anchor;
    }
  }
  in.expect_end();
}

void Loader::read_params() {
  ByteReader in = section(fmt::Section::params);
  clip_.params.resize(size_t(totals_.params));  // the section holds exactly 4 bytes each
  for (float& p : clip_.params) {
    const uint64_t at = in.position();
    p = in.f32("param");
    if (!std::isfinite(p))
      in.fail_at(at, "param " +
                         std::to_string((at - sections_[uint32_t(fmt::Section::params) - 1].offset) / 4) +
                         " is not finite");
  }
}

void Loader::read_payload() {
  ByteReader in = section(fmt::Section::payload);
  const auto bytes = in.bytes(totals_.payload_bytes, "payload");
  clip_.payload.assign(bytes.begin(), bytes.end());
}

void Loader::check_chained_velocities() const {
  if (clip_.codec != Codec::velocity_chained) return;
  for (uint32_t kind = 0; kind < 3; ++kind) {
    for (uint32_t j = 0; j < clip_.num_joints(); ++j) {
      const TrackHeader& h = fmt::tracks_of(clip_, kind)[j];
      if (h.kind != TrackKind::animated) continue;
      const codec::TrackView view = codec::track_view(clip_, codec::TrackType(kind), j);
      const std::string problem =
          kind == 0 ? codec::velocity_chained_problem(view) : codec::chained_vector_problem(view);
      if (!problem.empty())
        fail_at(sections_[uint32_t(fmt::Section::payload) - 1].offset + h.bit_offset / 8,
                "payload section: " + track_label({j, kind}) + ": " + problem);
    }
  }
}

}  // namespace

CompressedClip deserialize_vela(std::span<const uint8_t> bytes, const std::string& source_name) {
  return Loader(bytes, source_name).load();
}

}  // namespace vela
