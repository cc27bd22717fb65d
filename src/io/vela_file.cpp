// Writing .vela files: serialize_vela, compressed_size, save_vela, load_vela.
// The reading half, with every check, is vela_loader.cpp; the layout both follow
// is vela_format.h.
#include "vela/vela_file.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <fstream>

#include "io/atomic_file.h"
#include "io/byte_writer.h"
#include "io/crc32.h"
#include "io/vela_format.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/quantize.h"

namespace vela {
namespace {

namespace fmt = io::format;
using io::ByteWriter;

[[noreturn]] void fail(const std::string& what) { throw Error("serialize_vela: " + what); }

std::string track_label(const CompressedClip& clip, fmt::TrackSlot slot) {
  return "joint " + std::to_string(slot.joint) + " '" + clip.skeleton.names[slot.joint] + "' " +
         fmt::track_kind_name(slot.kind) + " track";
}

// Sizes that must agree before any array is indexed.
void check_shape(const CompressedClip& clip) {
  const Skeleton& s = clip.skeleton;
  const size_t n = s.names.size();
  if (n == 0 || n > kVelaMaxJoints)
    fail(std::to_string(n) + " joints (1 to " + std::to_string(kVelaMaxJoints) + " can be stored)");
  if (s.parents.size() != n || s.bind_pose.size() != n || s.vertex_distance.size() != n)
    fail("skeleton arrays differ in size (" + std::to_string(n) + " names, " +
         std::to_string(s.parents.size()) + " parents, " + std::to_string(s.bind_pose.size()) +
         " bind transforms, " + std::to_string(s.vertex_distance.size()) + " vertex distances)");
  if (clip.rotations.size() != n || clip.translations.size() != n || clip.scales.size() != n)
    fail("track arrays differ from the " + std::to_string(n) + " joints (" +
         std::to_string(clip.rotations.size()) + " rotations, " + std::to_string(clip.translations.size()) +
         " translations, " + std::to_string(clip.scales.size()) + " scales)");
}

// How one track is written: its first byte and the payload gap before its keys.
struct TrackPlan {
  uint8_t flags = 0;
  uint64_t bit_gap = 0;
};

bool starts_match(const TrackHeader& h, const fmt::TrackCounts& s) {
  return h.first_key == s.keys && h.first_param == s.params && h.first_anchor == s.anchors;
}

bool has_no_widths(const TrackHeader& h) {
  return h.key_bits == 0 &&
         std::all_of(std::begin(h.bits), std::end(h.bits), [](uint8_t b) { return b == 0; });
}

// Checks that key frames, params and anchors are stored track after track in
// `kind_major` order and plans each track's record; returns "" or what breaks the order.
std::string plan_layout(const CompressedClip& clip, bool kind_major, std::vector<TrackPlan>& plans) {
  const auto joints = uint32_t(clip.num_joints());
  plans.assign(3 * size_t(joints), {});
  fmt::RunningLayout run;
  for (uint64_t i = 0; i < plans.size(); ++i) {
    const fmt::TrackSlot slot = fmt::track_slot(kind_major, i, joints);
    const TrackHeader& h = fmt::tracks_of(clip, slot.kind)[slot.joint];
    const fmt::TrackCounts counts = fmt::track_counts(clip.codec, slot.kind, h, clip.payload);
    if (counts.bits == kInvalidTrackBits)
      return track_label(clip, slot) + ": its velocity blocks at payload bit " +
             std::to_string(h.bit_offset) + " do not fit in the payload";
    TrackPlan& plan = plans[i];
    if (!starts_match(h, fmt::expected_starts(run, counts, false, 0))) {
      if (!starts_match(h, fmt::expected_starts(run, counts, true, 0)))
        return track_label(clip, slot) + " starts at key frame " + std::to_string(h.first_key) + ", param " +
               std::to_string(h.first_param) + ", anchor " + std::to_string(h.first_anchor) +
               " but the tracks before it end at key frame " + std::to_string(run.keys) + ", param " +
               std::to_string(run.params) + ", anchor " + std::to_string(run.anchors);
      plan.flags |= fmt::kTrackEmptyAtZero;
    }
    const bool at_zero = plan.flags & fmt::kTrackEmptyAtZero;
    const uint64_t expected_bit = fmt::expected_starts(run, counts, at_zero, 0).bits;
    if (counts.bits == 0 ? h.bit_offset != expected_bit : h.bit_offset < expected_bit)
      return track_label(clip, slot) + " starts at payload bit " + std::to_string(h.bit_offset) +
             " but the tracks before it end at bit " + std::to_string(run.bits) +
             " (tracks must be in the payload in track order, without overlap; a track without payload bits "
             "starts where the previous one ended, or at 0)";
    plan.bit_gap = h.bit_offset - expected_bit;
    if (plan.bit_gap > 0) plan.flags |= fmt::kTrackBitDelta;
    if (h.num_anchors > 0) plan.flags |= fmt::kTrackHasAnchors;
    if (h.kind != TrackKind::bind && has_no_widths(h)) plan.flags |= fmt::kTrackNoWidths;
    plan.flags |= uint8_t(h.kind) & fmt::kTrackKindMask;
    fmt::advance(run, counts, h.bit_offset);
  }
  if (run.keys != clip.key_frames.size() || run.params != clip.params.size() ||
      run.anchors != clip.anchor_keys.size())
    return "tracks hold " + std::to_string(run.keys) + " key frames, " + std::to_string(run.params) +
           " params and " + std::to_string(run.anchors) + " anchors, but the clip has " +
           std::to_string(clip.key_frames.size()) + ", " + std::to_string(clip.params.size()) + " and " +
           std::to_string(clip.anchor_keys.size());
  return "";
}

// Joint-major order if the clip is laid out so, else kind-major; throws if neither.
bool choose_order(const CompressedClip& clip, std::vector<TrackPlan>& plans) {
  const std::string joint_major = plan_layout(clip, false, plans);
  if (joint_major.empty()) return false;
  if (plan_layout(clip, true, plans).empty()) return true;
  fail(joint_major +
       ". Keys, params and anchors must be stored track after track, in joint-major order (rotation, "
       "translation, scale of joint 0, then joint 1, …) or kind-major order (every rotation, every "
       "translation, every scale); an empty range starts at the running position or at 0.");
}

// Minimal width of the stored gaps (frame differences minus one) of an animated
// track; the gap to the last key is implied by num_samples and not stored.
uint32_t frame_gap_bits(const CompressedClip& clip, const TrackHeader& h, const std::string& label) {
  const uint32_t* frames = clip.key_frames.data() + h.first_key;
  if (frames[0] != 0 || frames[h.num_keys - 1] != clip.num_samples - 1)
    fail(label + ": key frames must run from 0 to num_samples - 1 = " + std::to_string(clip.num_samples - 1) +
         " (they run from " + std::to_string(frames[0]) + " to " + std::to_string(frames[h.num_keys - 1]) +
         ")");
  uint32_t widest = 0;
  for (uint32_t k = 1; k < h.num_keys; ++k) {
    if (frames[k] <= frames[k - 1])
      fail(label + ": key frames are not strictly increasing at key " + std::to_string(k));
    if (k + 1 < h.num_keys) widest = std::max(widest, frames[k] - frames[k - 1] - 1);
  }
  return uint32_t(std::bit_width(widest));
}

void write_track_record(ByteWriter& out, quant::BitWriter& frames, const CompressedClip& clip,
                        const TrackHeader& h, const TrackPlan& plan, const std::string& label) {
  out.u8(plan.flags);
  if (h.kind == TrackKind::bind) {
    if (!has_no_widths(h) || h.num_keys != 0 || h.num_params != 0 || h.num_anchors != 0)
      fail(label + ": a bind track has no keys, params, anchors or bits");
  } else {
    if (!(plan.flags & fmt::kTrackNoWidths)) {
      for (const uint8_t b : h.bits) out.u8(b);
      out.varint(h.key_bits);
    }
    if (h.kind == TrackKind::constant) {
      if (h.num_keys != 1)
        fail(label + ": a constant track has exactly 1 key, not " + std::to_string(h.num_keys));
    } else if (h.kind == TrackKind::animated) {
      if (h.num_keys < 2)
        fail(label + ": an animated track has at least 2 keys, not " + std::to_string(h.num_keys));
      out.varint(h.num_keys);
      const uint32_t width = frame_gap_bits(clip, h, label);
      out.u8(uint8_t(width));
      const uint32_t* f = clip.key_frames.data() + h.first_key;
      for (uint32_t k = 1; k + 1 < h.num_keys; ++k) frames.write(f[k] - f[k - 1] - 1, int(width));
    } else {
      fail(label + ": unknown track kind " + std::to_string(int(h.kind)));
    }
    out.varint(h.num_params);
  }
  if (plan.flags & fmt::kTrackHasAnchors) out.varint(h.num_anchors);
  if (plan.flags & fmt::kTrackBitDelta) out.varint(plan.bit_gap);
}

bool is_identity(const double* v, int n, double fill) {
  for (int i = 0; i < n; ++i)
    if (std::bit_cast<uint64_t>(v[i]) != std::bit_cast<uint64_t>(i == 3 ? 1.0 : fill)) return false;
  return true;
}

// A bind value: the identity in one byte, floats when they are exact, else doubles.
void write_bind_value(ByteWriter& out, const double* v, int n, double fill) {
  if (is_identity(v, n, fill)) return out.u8(uint8_t(fmt::BindTag::identity));
  const bool floats = std::all_of(v, v + n, [](double x) {
    return std::bit_cast<uint64_t>(double(float(x))) == std::bit_cast<uint64_t>(x);
  });
  out.u8(uint8_t(floats ? fmt::BindTag::float32 : fmt::BindTag::float64));
  for (int i = 0; i < n; ++i) floats ? out.f32(float(v[i])) : out.f64(v[i]);
}

void write_bind_values(ByteWriter& defaults, ByteWriter& rest, const CompressedClip& clip) {
  for (size_t j = 0; j < clip.num_joints(); ++j) {
    const Transformd& b = clip.skeleton.bind_pose[j];
    const double rotation[4] = {b.rotation.x, b.rotation.y, b.rotation.z, b.rotation.w};
    const double translation[3] = {b.translation.x, b.translation.y, b.translation.z};
    const double scale[3] = {b.scale.x, b.scale.y, b.scale.z};
    const auto to = [&](uint32_t kind) -> ByteWriter& {
      return fmt::tracks_of(clip, kind)[j].kind == TrackKind::bind ? defaults : rest;
    };
    write_bind_value(to(0), rotation, 4, 0.0);
    write_bind_value(to(1), translation, 3, 0.0);
    write_bind_value(to(2), scale, 3, 1.0);
  }
}

void write_string(ByteWriter& out, const std::string& s) {
  out.varint(s.size());
  out.bytes({reinterpret_cast<const uint8_t*>(s.data()), s.size()});
}

struct Serialized {
  std::vector<uint8_t> bytes;
  std::array<uint64_t, fmt::kNumSections> section_bytes{};
};

std::array<ByteWriter, fmt::kNumSections> write_sections(const CompressedClip& clip, bool kind_major,
                                                         const std::vector<TrackPlan>& plans) {
  std::array<ByteWriter, fmt::kNumSections> s;
  const auto at = [&](fmt::Section id) -> ByteWriter& { return s[uint32_t(id) - 1]; };
  write_string(at(fmt::Section::names), clip.name);
  for (const std::string& name : clip.skeleton.names) write_string(at(fmt::Section::names), name);
  for (const int32_t p : clip.skeleton.parents) at(fmt::Section::parents).varint(uint64_t(int64_t(p) + 1));
  write_bind_values(at(fmt::Section::bind_defaults), at(fmt::Section::bind_rest), clip);
  for (const double d : clip.skeleton.vertex_distance) at(fmt::Section::vertex_distances).f64(d);

  quant::BitWriter frames;
  const auto joints = uint32_t(clip.num_joints());
  for (uint64_t i = 0; i < plans.size(); ++i) {
    const fmt::TrackSlot slot = fmt::track_slot(kind_major, i, joints);
    const TrackHeader& h = fmt::tracks_of(clip, slot.kind)[slot.joint];
    write_track_record(at(fmt::Section::track_headers), frames, clip, h, plans[i], track_label(clip, slot));
    // Anchors as differences from the previous one of the track (increasing, so small).
    uint32_t previous = 0;
    for (uint32_t a = 0; a < h.num_anchors; ++a) {
      const uint32_t anchor = clip.anchor_keys[h.first_anchor + a];
      at(fmt::Section::anchors).zigzag(int64_t(anchor) - int64_t(previous));
      previous = anchor;
    }
  }
  frames.bytes().resize(size_t((frames.bit_size() + 7) / 8));
  at(fmt::Section::key_frames).bytes(frames.bytes());
  for (const float p : clip.params) at(fmt::Section::params).f32(p);
  at(fmt::Section::payload).bytes(clip.payload);
  return s;
}

void write_header(ByteWriter& out, const CompressedClip& clip, bool kind_major) {
  for (const uint8_t m : fmt::kMagic) out.u8(m);
  out.u32(kVelaFormatVersion);
  out.u32(fmt::kFixedHeaderBytes + fmt::kNumSections * fmt::kSectionEntryBytes);
  out.u64(0);  // file size, patched at the end
  out.u32(uint32_t(clip.num_joints()));
  out.u32(clip.num_samples);
  out.f64(clip.sample_rate);
  out.u8(uint8_t(clip.codec));
  out.u8(uint8_t(clip.variant));
  out.u8(kind_major ? fmt::kLayoutKindMajor : 0);
  out.u8(0);
  out.u32(fmt::kNumSections);
  out.f64(clip.error_tolerance);
  out.f64(clip.shell_distance);
  out.u64(clip.key_frames.size());
  out.u64(clip.anchor_keys.size());
  out.u64(clip.params.size());
  out.u64(clip.payload.size());
}

Serialized serialize_unchecked(const CompressedClip& clip) {
  check_shape(clip);
  std::vector<TrackPlan> plans;
  const bool kind_major = choose_order(clip, plans);
  auto sections = write_sections(clip, kind_major, plans);

  Serialized result;
  ByteWriter out;
  write_header(out, clip, kind_major);
  uint64_t offset = fmt::kFixedHeaderBytes + fmt::kNumSections * fmt::kSectionEntryBytes;
  for (uint32_t i = 0; i < fmt::kNumSections; ++i) {
    const uint64_t size = sections[i].size();
    if (offset + size + fmt::kChecksumBytes > kVelaMaxFileBytes)
      fail("the file would exceed " + std::to_string(kVelaMaxFileBytes) + " bytes");
    out.u32(i + 1);
    out.u32(uint32_t(offset));
    out.u32(uint32_t(size));
    result.section_bytes[i] = size;
    offset += size;
  }
  for (auto& section : sections) out.bytes(section.data());
  out.u64_at(fmt::kFileBytesAt, out.size() + fmt::kChecksumBytes);
  out.u32(io::crc32(out.data()));
  result.bytes = std::move(out.data());
  return result;
}

// The file, proven loadable: the loader's checks run on it and the loaded clip
// must equal `clip` field by field, so a bad clip never reaches the disk.
Serialized serialize_checked(const CompressedClip& clip) {
  Serialized s = serialize_unchecked(clip);
  CompressedClip back;
  try {
    back = deserialize_vela(s.bytes, "serialize_vela");
  } catch (const Error& e) {
    throw Error(std::string("serialize_vela: the clip would not load: ") + e.what());
  }
  const std::string difference = clip_difference(clip, back);
  if (!difference.empty()) fail("the clip does not survive saving and loading: " + difference);
  return s;
}

}  // namespace

std::vector<uint8_t> serialize_vela(const CompressedClip& clip) { return serialize_checked(clip).bytes; }

std::vector<VelaSectionSize> vela_section_sizes(const CompressedClip& clip) {
  const Serialized s = serialize_checked(clip);
  std::vector<VelaSectionSize> parts;
  parts.push_back({"header", fmt::kFixedHeaderBytes + fmt::kNumSections * fmt::kSectionEntryBytes, true});
  for (uint32_t i = 0; i < fmt::kNumSections; ++i) {
    const auto id = fmt::Section(i + 1);
    parts.push_back({fmt::section_name(id), s.section_bytes[i], fmt::section_counted(id)});
  }
  parts.push_back({"checksum", fmt::kChecksumBytes, true});
  return parts;
}

uint64_t compressed_size(const CompressedClip& clip) {
  uint64_t total = 0;
  for (const VelaSectionSize& part : vela_section_sizes(clip))
    if (part.counted) total += part.bytes;
  return total;
}

void save_vela(const std::string& path, const CompressedClip& clip) {
  const std::vector<uint8_t> bytes = serialize_vela(clip);  // throws before touching the disk
  io::write_file_atomically(path, bytes);
}

CompressedClip load_vela(const std::string& path) {
  const std::vector<uint8_t> bytes = io::read_file(path, kVelaMaxFileBytes);
  return deserialize_vela(bytes, path);
}

}  // namespace vela
