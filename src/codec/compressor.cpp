// The compression state: classification of tracks, encoding a track from its
// plan, the size estimate and the assembly of the CompressedClip.
#include "codec/compressor.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "vela/error.h"

namespace vela::codec {
namespace {

// A track that moves less than this fraction of the tolerance (at the farthest
// vertex it carries) is stored as a constant or left at its bind value.
constexpr double kConstantFraction = 0.1;

}  // namespace

Compressor::Compressor(const RawClip& source, const CompressSettings& settings)
    : source_(source), settings_(settings), poses_(source, settings.shell) {
  const size_t n = source.num_joints();
  for (auto& list : plans_) list.resize(n);
  // Largest lever of each joint: distance to a descendant's virtual vertices.
  max_lever_.assign(n, 0.0);
  const std::vector<int32_t>& parents = source.skeleton.parents;
  for (uint32_t s = 0; s < source.num_samples; ++s) {
    for (uint32_t j = 0; j < n; ++j) {
      for (int32_t a = int32_t(j); a != kNoParent; a = parents[size_t(a)])
        max_lever_[size_t(a)] = std::max(max_lever_[size_t(a)], lever(uint32_t(a), j, s));
    }
  }
}

double Compressor::lever(uint32_t ancestor, uint32_t joint, uint32_t sample) const {
  const Vec3d pa = poses_.source_object(ancestor, sample).translation;
  const Vec3d pj = poses_.source_object(joint, sample).translation;
  return vela::distance(pa, pj) + poses_.distance(joint);
}

FieldBits Compressor::initial_bits(TrackType type) const {
  if (type != TrackType::rotation)
    return settings_.codec == Codec::velocity_chained ? FieldBits{{0, 24, 0}} : FieldBits{{22, 22, 22}};
  switch (settings_.codec) {
    case Codec::velocity:
      return {{19, 20, 20}};
    case Codec::velocity_chained:
      return {{19, 20, 0}};  // anchor pose bits, velocity grid 2^−20 rad
    case Codec::expmap:
      return {{22, 22, 22}};
    case Codec::keyframe:
      return {{19, 0, 0}};
  }
  return {};
}

FieldBits Compressor::max_bits(TrackType type) const {
  return type == TrackType::rotation ? max_rotation_bits(settings_.codec) : max_vector_bits(settings_.codec);
}

FieldBits Compressor::min_bits(TrackType type) const {
  return type == TrackType::rotation ? min_rotation_bits(settings_.codec) : min_vector_bits(settings_.codec);
}

void Compressor::classify() {
  const uint32_t samples = source_.num_samples;
  const double tolerance = settings_.error;
  for (uint32_t j = 0; j < num_joints(); ++j) {
    const Transformd& bind = source_.skeleton.bind_pose[j];
    const double lever_j = std::max(max_lever_[j], 1e-12);
    {
      const std::vector<Quatd>& q = source_.rotations[j];
      const double threshold = kConstantFraction * tolerance / lever_j;
      bool is_bind = true, is_constant = true;
      for (uint32_t s = 0; s < samples; ++s) {
        is_bind = is_bind && angle_between(q[s], bind.rotation) <= threshold;
        is_constant = is_constant && angle_between(q[s], q[0]) <= threshold;
      }
      TrackPlan& p = plan(TrackType::rotation, j);
      p.kind = is_bind ? TrackKind::bind
                       : (is_constant || samples < 2 ? TrackKind::constant : TrackKind::animated);
      p.constant_rotation = q[0];
    }
    for (const TrackType type : {TrackType::translation, TrackType::scale}) {
      const std::vector<Vec3d>& v =
          type == TrackType::translation ? source_.translations[j] : source_.scales[j];
      const Vec3d bind_value = type == TrackType::translation ? bind.translation : bind.scale;
      const double threshold =
          kConstantFraction * tolerance / (type == TrackType::translation ? 1.0 : lever_j);
      bool is_bind = true, is_constant = true;
      for (uint32_t s = 0; s < samples; ++s) {
        is_bind = is_bind && vela::distance(v[s], bind_value) <= threshold;
        is_constant = is_constant && vela::distance(v[s], v[0]) <= threshold;
      }
      TrackPlan& p = plan(type, j);
      p.kind = is_bind ? TrackKind::bind
                       : (is_constant || samples < 2 ? TrackKind::constant : TrackKind::animated);
      p.constant_vector = v[0];
    }
    for (const TrackType type : {TrackType::rotation, TrackType::translation, TrackType::scale}) {
      TrackPlan& p = plan(type, j);
      if (p.kind == TrackKind::animated) {
        p.frames = {0, last_frame()};
        p.bits = initial_bits(type);
      }
      update(type, j);
    }
  }
}

void Compressor::encode(TrackType type, uint32_t joint) {
  TrackPlan& p = plan(type, joint);
  switch (p.kind) {
    case TrackKind::bind:
      p.encoded = encode_bind_track();
      break;
    case TrackKind::constant:
      p.encoded = type == TrackType::rotation ? encode_constant_rotation(p.constant_rotation)
                                              : encode_constant_vector(p.constant_vector);
      break;
    case TrackKind::animated:
      if (type == TrackType::rotation) {
        RotationTrackInput in;
        in.samples = source_.rotations[joint];
        in.frames = p.frames;
        in.bits = p.bits;
        in.anchor_keys = settings_.anchor_keys;
        in.anchor_frames = settings_.anchor_seconds * source_.sample_rate;
        in.block_coarsening = p.block_coarsening;
        p.encoded = encode_rotation_track(settings_.codec, in);
      } else {
        VectorTrackInput in;
        in.samples = type == TrackType::translation ? source_.translations[joint] : source_.scales[joint];
        in.frames = p.frames;
        in.bits = p.bits;
        in.anchor_keys = settings_.anchor_keys;
        in.anchor_frames = settings_.anchor_seconds * source_.sample_rate;
        in.block_coarsening = p.block_coarsening;
        p.encoded = settings_.codec == Codec::velocity_chained ? encode_chained_vector_track(in)
                                                               : encode_vector_track(in);
      }
      break;
  }
}

void Compressor::update(TrackType type, uint32_t joint) {
  try {
    encode(type, joint);
  } catch (const Error& e) {
    static const char* const kNames[] = {"rotation", "translation", "scale"};
    throw Error(source_.name + ": joint " + std::to_string(joint) + " '" + source_.skeleton.names[joint] +
                "' " + kNames[size_t(type)] + " track: " + e.what());
  }
  const TrackPlan& p = plan(type, joint);
  const Transformd& bind = source_.skeleton.bind_pose[joint];
  const TrackView view = p.encoded.view(source_.num_samples, settings_.codec);
  switch (type) {
    case TrackType::rotation:
      decode_track_samples(view, bind.rotation, poses_.rotations(joint));
      break;
    case TrackType::translation:
      decode_track_samples(view, bind.translation, poses_.translations(joint));
      break;
    case TrackType::scale:
      decode_track_samples(view, bind.scale, poses_.scales(joint));
      break;
  }
  poses_.mark_changed(joint);
}

namespace {

// Bits a key-frame list needs as gaps of one width per track (the file's coding).
uint64_t frame_bits(const std::vector<uint32_t>& frames) {
  uint32_t widest = 0;
  for (size_t k = 1; k < frames.size(); ++k) widest = std::max(widest, frames[k] - frames[k - 1]);
  return uint64_t(std::bit_width(widest)) * (frames.size() > 2 ? frames.size() - 2 : 0);
}

}  // namespace

uint64_t Compressor::estimated_bits() const {
  uint64_t bits = 0;
  for (size_t t = 0; t < 3; ++t) {
    for (const TrackPlan& p : plans_[t]) {
      bits += 32 + 32 * uint64_t(p.encoded.params.size());
      if (p.kind != TrackKind::animated) continue;
      bits += p.encoded.bits.bit_size() + frame_bits(p.frames);
    }
  }
  return bits;
}

CompressedClip Compressor::assemble() const {
  CompressedClip clip;
  clip.name = source_.name;
  clip.skeleton = source_.skeleton;
  clip.sample_rate = source_.sample_rate;
  clip.num_samples = source_.num_samples;
  clip.codec = settings_.codec;
  clip.variant = settings_.variant;
  clip.error_tolerance = settings_.error;
  clip.shell_distance = settings_.shell;
  quant::BitWriter payload;
  for (size_t t = 0; t < 3; ++t) {
    std::vector<TrackHeader>& headers = t == 0 ? clip.rotations : (t == 1 ? clip.translations : clip.scales);
    for (const TrackPlan& p : plans_[t]) {
      TrackHeader h = p.encoded.header;
      h.first_key = uint32_t(clip.key_frames.size());
      h.first_param = uint32_t(clip.params.size());
      h.first_anchor = uint32_t(clip.anchor_keys.size());
      h.bit_offset = payload.bit_size();
      if (h.kind == TrackKind::animated) {
        clip.key_frames.insert(clip.key_frames.end(), p.encoded.frames.begin(), p.encoded.frames.end());
        clip.anchor_keys.insert(clip.anchor_keys.end(), p.encoded.anchors.begin(), p.encoded.anchors.end());
      }
      clip.params.insert(clip.params.end(), p.encoded.params.begin(), p.encoded.params.end());
      const uint64_t bits =
          track_payload_bits(settings_.codec, t == 0, p.encoded.header, p.encoded.const_bytes());
      if (bits != p.encoded.bits.bit_size())
        throw Error(clip.name + ": internal error: a track's layout (" + std::to_string(bits) +
                    " bits) disagrees with its encoding (" + std::to_string(p.encoded.bits.bit_size()) +
                    " bits)");
      const quant::BitReader reader(p.encoded.const_bytes());
      for (uint64_t at = 0; at < bits; at += 32) {
        const int chunk = int(std::min<uint64_t>(32, bits - at));
        payload.write(reader.read(at, chunk), chunk);
      }
      headers.push_back(h);
    }
  }
  clip.payload = std::move(payload.bytes());
  return clip;
}

}  // namespace vela::codec
