// The .vela file: exact round trips, compressed_size, and rejection of every
// truncated, corrupted or hostile file with an error (never a crash).
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "codec/codecs.h"
#include "io/crc32.h"
#include "io/vela_format.h"
#include "vela/compress.h"
#include "vela/error.h"
#include "vela/runtime.h"
#include "vela/synthetic.h"
#include "vela/vela_file.h"

namespace vela {
namespace {

namespace fs = std::filesystem;
namespace fmt = io::format;

// ---- hand-made clips (independent of the codecs) ---------------------------------

struct TrackSpec {
  TrackKind kind = TrackKind::bind;
  std::vector<uint32_t> frames;   // animated
  std::vector<uint32_t> anchors;  // velocity_chained rotations
  uint32_t num_params = 0;
  uint8_t bits[4] = {0, 0, 0, 0};
  uint16_t key_bits = 0;
  uint64_t gap_before = 0;  // unused payload bits before the track's keys
  // velocity_chained rotations: keys encoded by the codec (the payload's block widths
  // must be real); its header fields and bits replace the ones above.
  std::shared_ptr<const codec::EncodedTrack> encoded;
};

// Copies `count` bits of `from` into `to` at bit `at` (LSB first, as BitWriter).
void copy_bits(std::span<const uint8_t> from, uint64_t count, std::vector<uint8_t>& to, uint64_t at) {
  for (uint64_t i = 0; i < count; ++i) {
    const uint8_t bit = (from[size_t(i / 8)] >> (i % 8)) & 1;
    uint8_t& byte = to[size_t((at + i) / 8)];
    byte = uint8_t((byte & ~(1u << ((at + i) % 8))) | (bit << ((at + i) % 8)));
  }
}

// A velocity_chained rotation track over `frames` of a 16-sample clip, encoded by the codec.
std::shared_ptr<const codec::EncodedTrack> chained_keys(const std::vector<uint32_t>& frames,
                                                        uint8_t pose_bits, uint8_t grid_bits) {
  std::vector<Quatd> samples;
  for (uint32_t s = 0; s < 16; ++s)
    samples.push_back(normalize(Quatd(0.3 * std::sin(0.4 * s), 0.1 * s, 0.2, 1.0)));
  codec::RotationTrackInput in;
  in.samples = samples;
  in.frames = frames;
  in.bits = {{pose_bits, grid_bits, 0}};
  return std::make_shared<const codec::EncodedTrack>(codec::encode_velocity_chained_track(in, nullptr));
}

// A velocity_chained translation or scale track over `frames` of a 16-sample clip.
std::shared_ptr<const codec::EncodedTrack> chained_vector_keys(const std::vector<uint32_t>& frames,
                                                               uint8_t grid_bits) {
  std::vector<Vec3d> samples;
  for (uint32_t s = 0; s < 16; ++s) samples.push_back({1.5 * s, -2.0 + std::sin(0.3 * s), 0.25});
  codec::VectorTrackInput in;
  in.samples = samples;
  in.frames = frames;
  in.bits = {{0, grid_bits, 0}};
  return std::make_shared<const codec::EncodedTrack>(codec::encode_chained_vector_track(in));
}

// Lays tracks out like the compressor does (running offsets), in joint-major or
// kind-major order, with random params and payload.
CompressedClip assemble(CompressedClip clip, const std::vector<std::array<TrackSpec, 3>>& joints,
                        bool kind_major, bool bind_at_zero, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> real(-3.0f, 3.0f);
  clip.rotations.assign(joints.size(), {});
  clip.translations.assign(joints.size(), {});
  clip.scales.assign(joints.size(), {});
  uint64_t bit = 0;
  std::vector<std::pair<uint64_t, std::shared_ptr<const codec::EncodedTrack>>> placed;
  for (uint64_t i = 0; i < 3 * joints.size(); ++i) {
    const fmt::TrackSlot slot = fmt::track_slot(kind_major, i, uint32_t(joints.size()));
    const TrackSpec& spec = joints[slot.joint][slot.kind];
    TrackHeader& h = fmt::tracks_of(clip, slot.kind)[slot.joint];
    h.kind = spec.kind;
    if (spec.kind == TrackKind::bind && bind_at_zero) continue;
    std::copy(std::begin(spec.bits), std::end(spec.bits), h.bits);
    h.key_bits = spec.key_bits;
    if (spec.encoded) {
      std::copy(std::begin(spec.encoded->header.bits), std::end(spec.encoded->header.bits), h.bits);
      h.key_bits = spec.encoded->header.key_bits;
    }
    h.num_keys =
        spec.kind == TrackKind::animated ? uint32_t(spec.frames.size()) : spec.kind == TrackKind::constant;
    h.first_key = uint32_t(clip.key_frames.size());
    h.first_param = uint32_t(clip.params.size());
    h.first_anchor = uint32_t(clip.anchor_keys.size());
    h.num_params = spec.num_params;
    h.num_anchors = uint32_t(spec.anchors.size());
    const uint64_t bits =
        spec.encoded ? spec.encoded->bits.bit_size() : track_payload_bits(clip.codec, slot.kind == 0, h, {});
    h.bit_offset = bit + (bits > 0 ? spec.gap_before : 0);
    if (bits > 0) bit = h.bit_offset + bits;
    if (spec.encoded) placed.push_back({h.bit_offset, spec.encoded});
    clip.key_frames.insert(clip.key_frames.end(), spec.frames.begin(), spec.frames.end());
    clip.anchor_keys.insert(clip.anchor_keys.end(), spec.anchors.begin(), spec.anchors.end());
    for (uint32_t p = 0; p < spec.num_params; ++p) clip.params.push_back(real(rng));
  }
  clip.payload.resize(size_t((bit + 7) / 8) + 3);  // a few spare bytes: the codec may keep data after keys
  for (uint8_t& b : clip.payload) b = uint8_t(rng());
  for (const auto& [at, track] : placed)
    copy_bits(track->const_bytes(), track->bits.bit_size(), clip.payload, at);
  return clip;
}

CompressedClip skeleton_of_three(Codec codec, Variant variant) {
  CompressedClip clip;
  clip.name = "hand made";
  clip.codec = codec;
  clip.variant = variant;
  clip.sample_rate = 30.0;
  clip.num_samples = 16;
  clip.error_tolerance = 0.01;
  clip.shell_distance = 3.0;
  Skeleton& s = clip.skeleton;
  s.names = {"root", "spine", "hand"};
  s.parents = {kNoParent, 0, 1};
  s.bind_pose.resize(3);
  s.bind_pose[1].translation = {1.5, -2.0, 0.25};                  // exact floats
  s.bind_pose[1].rotation = normalize(Quatd(0.1, 0.2, 0.3, 0.9));  // needs doubles
  s.bind_pose[2].translation = {-0.0, 10.0 / 3.0, 0.0};            // -0 must survive
  s.bind_pose[2].scale = {2.0, 2.0, -1.0};
  s.vertex_distance = {3.0, 2.5, 0.0};
  return clip;
}

// velocity_chained: anchors, constant and bind tracks, a track keyed at every frame,
// a payload gap; joint-major order.
CompressedClip chained_clip() {
  std::vector<std::array<TrackSpec, 3>> j(3);
  j[0][0] = {TrackKind::animated, {0, 3, 4, 9, 15}, {0}, 0, {}, 0, 0, {}};
  j[0][0].encoded = chained_keys(j[0][0].frames, 8, 10);
  j[0][1] = {TrackKind::animated, {0, 7, 15}, {0}, 0, {}, 0, 5, {}};
  j[0][1].encoded = chained_vector_keys(j[0][1].frames, 20);
  j[1][0] = {TrackKind::constant, {}, {}, 4, {}, 0, 0, {}};
  j[1][1] = {TrackKind::constant, {}, {}, 3, {}, 0, 0, {}};
  j[2][0] = {TrackKind::animated, {0, 15}, {0}, 0, {}, 0, 0, {}};
  j[2][0].encoded = chained_keys(j[2][0].frames, 6, 7);
  j[2][2] = {TrackKind::animated, {}, {0}, 0, {}, 0, 0, {}};
  for (uint32_t f = 0; f < 16; ++f) j[2][2].frames.push_back(f);
  j[2][2].encoded = chained_vector_keys(j[2][2].frames, 12);
  return assemble(skeleton_of_three(Codec::velocity_chained, Variant::slerp180_poly7), j, false, false, 7);
}

// keyframe codec, kind-major order (as the compressor writes), bind tracks all zero.
CompressedClip keyframe_clip() {
  std::vector<std::array<TrackSpec, 3>> j(3);
  j[0][0] = {TrackKind::animated, {0, 1, 8, 15}, {}, 0, {12, 0, 0, 0}, 38, 0, {}};
  j[1][1] = {TrackKind::animated, {0, 5, 15}, {}, 6, {0, 0, 4, 0}, 4, 0, {}};
  j[2][0] = {TrackKind::constant, {}, {}, 4, {}, 0, 0, {}};
  j[2][2] = {TrackKind::constant, {}, {}, 3, {}, 0, 0, {}};
  return assemble(skeleton_of_three(Codec::keyframe, Variant::nlerp), j, true, true, 11);
}

void expect_same(const CompressedClip& a, const CompressedClip& b) { EXPECT_EQ(clip_difference(a, b), ""); }

// Recomputes the checksum, so that a change reaches the validator (a hostile file).
void reseal(std::vector<uint8_t>& bytes) {
  const size_t body = bytes.size() - 4;
  const uint32_t crc = io::crc32(std::span<const uint8_t>(bytes).first(body));
  for (int i = 0; i < 4; ++i) bytes[body + i] = uint8_t(crc >> (8 * i));
}

template <class T>
void put(std::vector<uint8_t>& bytes, size_t at, T value) {
  for (size_t i = 0; i < sizeof(T); ++i) bytes[at + i] = uint8_t(uint64_t(value) >> (8 * i));
}

std::string load_error(const std::vector<uint8_t>& bytes) {
  try {
    deserialize_vela(bytes, "test.vela");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

uint64_t section_offset(const std::vector<uint8_t>& bytes, fmt::Section id) {
  const size_t entry = fmt::kFixedHeaderBytes + (uint32_t(id) - 1) * fmt::kSectionEntryBytes;
  return uint64_t(bytes[entry + 4]) | uint64_t(bytes[entry + 5]) << 8 | uint64_t(bytes[entry + 6]) << 16 |
         uint64_t(bytes[entry + 7]) << 24;
}

// A loaded hostile file must be a clip the writer accepts and that round-trips.
void expect_safe(const std::vector<uint8_t>& bytes, size_t position) {
  try {
    const CompressedClip clip = deserialize_vela(bytes, "hostile.vela");
    const std::vector<uint8_t> again = serialize_vela(clip);
    EXPECT_EQ(clip_difference(clip, deserialize_vela(again, "again")), "") << "at byte " << position;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("byte "), std::string::npos) << e.what();
  }
}

// ---- round trips -------------------------------------------------------------------

TEST(VelaFile, RoundTripsInMemoryFieldByField) {
  for (const CompressedClip& clip : {chained_clip(), keyframe_clip()}) {
    const std::vector<uint8_t> bytes = serialize_vela(clip);
    expect_same(clip, deserialize_vela(bytes, "memory"));
    EXPECT_EQ(serialize_vela(deserialize_vela(bytes, "memory")), bytes) << "the encoding is deterministic";
  }
}

TEST(VelaFile, KeepsSignOfZeroAndDoublePrecisionBindValues) {
  const CompressedClip back = deserialize_vela(serialize_vela(chained_clip()), "memory");
  EXPECT_TRUE(std::signbit(back.skeleton.bind_pose[2].translation.x));
  EXPECT_EQ(back.skeleton.bind_pose[2].translation.y, 10.0 / 3.0);
  EXPECT_EQ(back.skeleton.bind_pose[1].rotation.w, chained_clip().skeleton.bind_pose[1].rotation.w);
}

TEST(VelaFile, RoundTripsThroughAFileAtomically) {
  const fs::path folder = fs::temp_directory_path() / ("vela_file_test_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  const std::string path = (folder / "clip.vela").string();
  const CompressedClip clip = chained_clip();
  save_vela(path, clip);
  expect_same(clip, load_vela(path));
  save_vela(path, keyframe_clip());  // replaces the file
  expect_same(keyframe_clip(), load_vela(path));
  size_t entries = 0;
  for (const auto& entry : fs::directory_iterator(folder)) entries += entry.is_regular_file();
  EXPECT_EQ(entries, 1u) << "no temporary file is left behind";
  fs::remove_all(folder);
}

TEST(VelaFile, SaveRefusesFoldersAndLeavesNothingOnFailure) {
  const fs::path folder = fs::temp_directory_path() / ("vela_file_fail_" + std::to_string(::getpid()));
  fs::create_directories(folder / "a_folder.vela");
  EXPECT_THROW(save_vela((folder / "a_folder.vela").string(), chained_clip()), Error);
  EXPECT_THROW(save_vela((folder / "missing" / "x.vela").string(), chained_clip()), Error);
  CompressedClip bad = chained_clip();
  bad.key_frames[1] = 0;  // not increasing: serialize_vela throws before writing
  EXPECT_THROW(save_vela((folder / "bad.vela").string(), bad), Error);
  EXPECT_FALSE(fs::exists(folder / "bad.vela"));
  size_t entries = 0;
  for (auto it = fs::directory_iterator(folder); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, 1u) << "only the folder made by the test";
  EXPECT_THROW(load_vela((folder / "nothing.vela").string()), Error);
  fs::remove_all(folder);
}

TEST(VelaFile, CompressedSizeIsTheFileWithoutMetadataSections) {
  const CompressedClip clip = chained_clip();
  const std::vector<uint8_t> bytes = serialize_vela(clip);
  uint64_t total = 0, counted = 0;
  for (const VelaSectionSize& part : vela_section_sizes(clip)) {
    total += part.bytes;
    if (part.counted) counted += part.bytes;
    const bool metadata = part.name == "names" || part.name == "parents" || part.name == "bind rest" ||
                          part.name == "vertex distances";
    EXPECT_EQ(part.counted, !metadata) << part.name;
  }
  EXPECT_EQ(total, bytes.size());
  EXPECT_EQ(compressed_size(clip), counted);
  EXPECT_LT(counted, total);

  CompressedClip renamed = clip;
  renamed.skeleton.names[0] = "a much longer name for the root joint";
  EXPECT_EQ(compressed_size(renamed), compressed_size(clip)) << "names are not counted";
  CompressedClip rebound = clip;
  rebound.skeleton.bind_pose[0].scale = {1.0 / 3.0, 1.0, 1.0};  // a bind track's default: counted
  EXPECT_GT(compressed_size(rebound), compressed_size(clip));
  // Every byte of params and payload counts.
  CompressedClip bigger = clip;
  bigger.payload.resize(bigger.payload.size() + 100);
  EXPECT_EQ(compressed_size(bigger), compressed_size(clip) + 100);
}

// ---- the writer refuses clips the loader would reject ----------------------------------

TEST(VelaFile, SerializeRejectsInconsistentClips) {
  const auto rejects = [](const CompressedClip& clip, const std::string& expected) {
    try {
      serialize_vela(clip);
      ADD_FAILURE() << "accepted a clip that should fail with '" << expected << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  CompressedClip c = chained_clip();
  c.key_frames[2] = c.key_frames[1];
  rejects(c, "not strictly increasing");
  c = chained_clip();
  c.key_frames[4] = 14;
  rejects(c, "num_samples - 1");
  c = chained_clip();
  c.scales.pop_back();
  rejects(c, "track arrays differ");
  c = chained_clip();
  c.rotations[1].first_param += 1;
  rejects(c, "starts at key frame");
  c = chained_clip();
  c.params[0] = std::nanf("");
  rejects(c, "not finite");
  c = chained_clip();
  c.variant = Variant::nlerp;
  rejects(c, "cannot play");
  c = chained_clip();
  c.scales[0].key_bits = 5;
  rejects(c, "bind track");
  c = chained_clip();
  c.payload.resize(1);
  rejects(c, "do not fit in the payload");
  c = chained_clip();
  c.anchor_keys[0] = 1;
  rejects(c, "anchors start at key 0");
  c = chained_clip();
  c.rotations[0].bits[1] = 30;  // a velocity grid finer than 2^−26 rad
  rejects(c, "outside [4, 26]");
  c = chained_clip();
  c.rotations[0].bits[1] = 4;  // the same velocity codes on a 16 times coarser grid
  rejects(c, "more than half a turn");
  c = chained_clip();
  c.rotations[0].key_bits = 31;  // velocity-chained keys have no fixed size
  rejects(c, "field widths make 0");
  c = chained_clip();
  c.skeleton.parents[1] = 2;
  rejects(c, "parent");
}

// ---- corrupt and hostile files ---------------------------------------------------------

TEST(VelaFile, RejectsEveryTruncation) {
  const std::vector<uint8_t> bytes = serialize_vela(chained_clip());
  for (size_t length = 0; length < bytes.size(); ++length) {
    const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + length);
    const std::string error = load_error(cut);
    ASSERT_NE(error, "") << "accepted a file cut to " << length << " bytes";
    EXPECT_EQ(error.rfind("test.vela: byte ", 0), 0u) << error;
  }
}

TEST(VelaFile, RejectsEveryFlippedByte) {
  const std::vector<uint8_t> bytes = serialize_vela(chained_clip());
  for (size_t at = 0; at < bytes.size(); ++at) {
    for (const uint8_t mask : {uint8_t(0x01), uint8_t(0x80), uint8_t(0xFF)}) {
      std::vector<uint8_t> bad = bytes;
      bad[at] ^= mask;
      ASSERT_NE(load_error(bad), "") << "accepted a flip at byte " << at;
    }
  }
  std::vector<uint8_t> body_flip = bytes;
  body_flip[section_offset(bytes, fmt::Section::payload)] ^= 1;
  EXPECT_NE(load_error(body_flip).find("checksum mismatch"), std::string::npos) << load_error(body_flip);
}

TEST(VelaFile, HostileFilesWithAValidChecksumFailSafely) {
  for (const CompressedClip& clip : {chained_clip(), keyframe_clip()}) {
    const std::vector<uint8_t> bytes = serialize_vela(clip);
    for (size_t at = 0; at + 4 < bytes.size(); ++at) {
      for (const uint8_t mask : {uint8_t(0x01), uint8_t(0x02), uint8_t(0x10), uint8_t(0x80), uint8_t(0xFF)}) {
        std::vector<uint8_t> bad = bytes;
        bad[at] ^= mask;
        reseal(bad);
        expect_safe(bad, at);
      }
    }
  }
}

TEST(VelaFile, RandomHostileEditsFailSafely) {
  const std::vector<uint8_t> bytes = serialize_vela(chained_clip());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<uint8_t> bad = bytes;
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) bad[rng() % (bad.size() - 4)] = uint8_t(rng());
    if (rng() % 4 == 0) bad.resize(std::max<size_t>(fmt::kFixedHeaderBytes + 4, bad.size() - rng() % 16));
    put<uint64_t>(bad, fmt::kFileBytesAt, bad.size());
    reseal(bad);
    expect_safe(bad, size_t(trial));
  }
}

TEST(VelaFile, RejectsWrongMagicAndVersion) {
  std::vector<uint8_t> bytes = serialize_vela(chained_clip());
  std::vector<uint8_t> magic = bytes;
  magic[1] = 'X';
  EXPECT_NE(load_error(magic).find("wrong magic"), std::string::npos) << load_error(magic);
  std::vector<uint8_t> version = bytes;
  put<uint32_t>(version, fmt::kVersionAt, 1);  // version 1 chained its velocities differently
  reseal(version);
  EXPECT_NE(load_error(version).find("format version 1 is not supported"), std::string::npos);
  EXPECT_NE(load_error({}).find("too short"), std::string::npos);
  std::vector<uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_NE(load_error(longer).find("extra bytes"), std::string::npos) << load_error(longer);
}

TEST(VelaFile, RejectsAbsurdCountsBeforeAllocating) {
  const std::vector<uint8_t> bytes = serialize_vela(chained_clip());
  const auto with = [&](auto edit, const std::string& expected) {
    std::vector<uint8_t> bad = bytes;
    edit(bad);
    reseal(bad);
    const std::string error = load_error(bad);
    EXPECT_NE(error.find(expected), std::string::npos) << "wanted '" << expected << "', got: " << error;
  };
  with([](auto& b) { put<uint32_t>(b, fmt::kNumJointsAt, 0xFFFFFFFFu); }, "joints (the limit");
  with([](auto& b) { put<uint32_t>(b, fmt::kNumJointsAt, 0); }, "0 joints");
  with([](auto& b) { put<uint32_t>(b, fmt::kNumJointsAt, 60000); }, "60000 joints need");
  with([](auto& b) { put<uint32_t>(b, fmt::kNumSamplesAt, 1u << 25); }, "samples (the limit");
  with([](auto& b) { put<double>(b, fmt::kSampleRateAt, 0); }, "sample rate");
  with([](auto& b) { put(b, fmt::kSampleRateAt, std::bit_cast<uint64_t>(std::nan(""))); }, "sample rate");
  with([](auto& b) { put<uint64_t>(b, fmt::kTotalKeysAt, 1ull << 40); }, "exceeds the limit");
  with([](auto& b) { put<uint64_t>(b, fmt::kTotalParamsAt, 1ull << 40); }, "exceeds the limit");
  with([](auto& b) { put<uint64_t>(b, fmt::kPayloadBytesAt, 1ull << 40); }, "exceeds the limit");
  with([](auto& b) { put<uint64_t>(b, fmt::kTotalParamsAt, 1000); }, "params need 4000");
  with([](auto& b) { put<uint64_t>(b, fmt::kTotalKeysAt, 1000); }, "header says 1000");
  with([](auto& b) { b[fmt::kCodecAt] = 9; }, "unknown codec");
  with([](auto& b) { b[fmt::kVariantAt] = uint8_t(Variant::nlerp); }, "cannot play");
  with([](auto& b) { put<uint32_t>(b, fmt::kFixedHeaderBytes + 4, 5); }, "section starts at 5");
  with([](auto& b) { put<uint32_t>(b, fmt::kFixedHeaderBytes + 8, 0xFFFFFFF0u); }, "passes the end");
  with([](auto& b) { put<uint32_t>(b, fmt::kSectionCountAt, 1000000); }, "sections");
  const uint64_t params = section_offset(bytes, fmt::Section::params);
  with([&](auto& b) { put(b, params, std::bit_cast<uint32_t>(INFINITY)); }, "param 0 is not finite");
}

// ---- compress → save → load → sample ----------------------------------------------------

TEST(VelaFile, LoadedCompressedClipSamplesBitForBit) {
  SyntheticClipSettings settings;
  settings.joints = 6;
  settings.samples = 40;
  const RawClip raw = make_synthetic_clip(settings);
  for (const Codec codec : {Codec::velocity, Codec::velocity_chained, Codec::expmap, Codec::keyframe}) {
    CompressSettings cs;
    cs.codec = codec;
    cs.variant = default_variant(codec);
    const CompressResult result = compress(raw, cs);
    const CompressedClip loaded = deserialize_vela(serialize_vela(result.clip), "compressed");
    expect_same(result.clip, loaded);
    EXPECT_EQ(result.compressed_bytes, compressed_size(loaded));
    std::vector<Transformd> a(raw.num_joints()), b(raw.num_joints());
    for (double t = 0; t <= raw.duration() + 0.05; t += 0.07) {
      sample_reference(result.clip, t, a);
      sample_reference(loaded, t, b);
      ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Transformd)), 0)
          << codec_name(codec) << " t=" << t;
    }
    // Every run-time path, on every instruction set this machine has.
    for (const Isa isa : {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512}) {
      if (!isa_supported(isa)) continue;
      std::vector<Transformf> fa(raw.num_joints()), fb(raw.num_joints());
      Context ca(result.clip, cs.variant, isa), cb(loaded, cs.variant, isa);
      for (double t = 0; t <= raw.duration() + 0.05; t += 0.07) {
        sample(ca, t, fa);
        sample(cb, t, fb);
        ASSERT_EQ(std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(Transformf)), 0)
            << codec_name(codec) << " on " << isa_name(isa) << " t=" << t;
      }
    }
  }
}

}  // namespace
}  // namespace vela
