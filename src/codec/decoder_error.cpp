#include "codec/decoder_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "codec/codecs.h"
#include "vela/decode.h"
#include "vela/error.h"

// The run-time sampler is linked in once src/runtime provides it; until then the
// final check decodes with the exact models (the same numbers the search uses).
#ifndef VELA_CODEC_USE_RUNTIME
#define VELA_CODEC_USE_RUNTIME 1
#endif
#if VELA_CODEC_USE_RUNTIME
#include "vela/runtime.h"
#endif

namespace vela::codec {

void decode_track_samples(const TrackView& view, Quatd bind, std::span<Quatd> out) {
  if (view.header.kind != TrackKind::animated) {
    const Quatd q = decode_rotation(view, 0, bind, nullptr).q;
    std::fill(out.begin(), out.end(), q);
    return;
  }
  RotationSegment segment;
  const RotationSegment* previous = nullptr;
  const uint32_t last = uint32_t(out.size()) - 1;
  for (uint32_t key = 0; key + 1 < view.header.num_keys; ++key) {
    segment = decode_rotation(view, view.frames[key], bind, previous);
    previous = &segment;
    const uint32_t end =
        key + 2 == view.header.num_keys ? std::min(segment.frame1, last) : segment.frame1 - 1;
    for (uint32_t f = segment.frame0; f <= end && f <= last; ++f)
      out[f] = evaluate_rotation(view.codec, segment, double(f - segment.frame0));
  }
}

void decode_track_samples(const TrackView& view, Vec3d bind, std::span<Vec3d> out) {
  if (view.header.kind != TrackKind::animated) {
    std::fill(out.begin(), out.end(), decode_vector(view, 0, bind).value);
    return;
  }
  const uint32_t last = uint32_t(out.size()) - 1;
  VectorSegment segment;
  const VectorSegment* previous = nullptr;  // the chained codec continues from it
  for (uint32_t key = 0; key + 1 < view.header.num_keys; ++key) {
    segment = decode_vector(view, view.frames[key], bind, previous);
    previous = &segment;
    const uint32_t end =
        key + 2 == view.header.num_keys ? std::min(segment.frame1, last) : segment.frame1 - 1;
    for (uint32_t f = segment.frame0; f <= end && f <= last; ++f)
      out[f] = evaluate_vector(segment, double(f - segment.frame0));
  }
}

DecodedPoses::DecodedPoses(const RawClip& source, double shell)
    : source_(source), evaluator_(source, shell), joints_(source.num_joints()), samples_(source.num_samples) {
  distances_.resize(joints_);
  for (size_t j = 0; j < joints_; ++j)
    distances_[j] =
        shell > 0 ? shell
                  : (j < source.skeleton.vertex_distance.size() ? source.skeleton.vertex_distance[j] : 0.0);
  const size_t values = joints_ * samples_;
  rotations_.resize(values);
  translations_.resize(values);
  scales_.resize(values);
  for (size_t j = 0; j < joints_; ++j) {
    std::copy_n(source.rotations[j].begin(), samples_, rotations_.begin() + ptrdiff_t(j * samples_));
    std::copy_n(source.translations[j].begin(), samples_, translations_.begin() + ptrdiff_t(j * samples_));
    std::copy_n(source.scales[j].begin(), samples_, scales_.begin() + ptrdiff_t(j * samples_));
  }
  object_.resize(values);
  errors_.assign(values, 0.0);
  joint_max_.assign(joints_, 0.0);
  changed_.assign(joints_, 1);
  refresh();
}

void DecodedPoses::refresh() {
  const std::vector<int32_t>& parents = source_.skeleton.parents;
  // A joint is re-measured if it or an ancestor changed (parents come first).
  std::vector<uint32_t> dirty;
  for (size_t j = 0; j < joints_; ++j) {
    if (!changed_[j] && parents[j] != kNoParent && changed_[size_t(parents[j])]) changed_[j] = 1;
    if (changed_[j]) dirty.push_back(uint32_t(j));
  }
  if (dirty.empty()) return;
  for (const uint32_t j : dirty) joint_max_[j] = 0;
  for (uint32_t s = 0; s < samples_; ++s) {
    Transformd* object = &object_[size_t(s) * joints_];
    const std::span<const Transformd> reference = evaluator_.source_object(s);
    for (const uint32_t j : dirty) {
      const size_t at = size_t(j) * samples_ + s;
      const Transformd local(rotations_[at], translations_[at], scales_[at]);
      object[j] = parents[j] == kNoParent ? local : object[parents[j]] * local;
      double e = vertex_error(reference[j], object[j], distances_[j]);
      if (std::isnan(e)) e = std::numeric_limits<double>::infinity();
      errors_[at] = e;
      joint_max_[j] = std::max(joint_max_[j], e);
    }
  }
  std::fill(changed_.begin(), changed_.end(), 0);
}

double DecodedPoses::max_error() const {
  double worst = 0;
  for (const double e : joint_max_) worst = std::max(worst, e);
  return worst;
}

ErrorReport DecodedPoses::report() const {
  ErrorReport r;
  r.per_joint_max = joint_max_;
  double sum = 0;
  for (uint32_t s = 0; s < samples_; ++s) {
    for (size_t j = 0; j < joints_; ++j) {
      const double e = errors_[j * samples_ + s];
      sum += e;
      if (r.worst_joint < 0 || e > r.max_error) {
        r.max_error = e;
        r.worst_joint = int32_t(j);
        r.worst_sample = s;
        r.worst_time = double(s) / source_.sample_rate;
      }
    }
  }
  const double count = double(joints_) * double(samples_);
  r.mean_error = count > 0 ? sum / count : 0.0;
  return r;
}

void measure_through_runtime(const CompressedClip& clip, Variant variant, DecodedPoses& poses) {
  const size_t n = clip.num_joints();
  if (n != poses.num_joints() || clip.num_samples != poses.num_samples())
    throw Error(clip.name + ": measure: the compressed clip does not match its source");
#if VELA_CODEC_USE_RUNTIME
  Context context(clip, variant, default_isa());
  std::vector<Transformf> pose(n);
  for (uint32_t s = 0; s < clip.num_samples; ++s) {
    sample(context, double(s) / clip.sample_rate, std::span<Transformf>(pose));
    for (size_t j = 0; j < n; ++j) {
      poses.rotations(uint32_t(j))[s] = Quatd(pose[j].rotation);
      poses.translations(uint32_t(j))[s] = Vec3d(pose[j].translation);
      poses.scales(uint32_t(j))[s] = Vec3d(pose[j].scale);
    }
  }
#else
  (void)variant;
  for (uint32_t j = 0; j < uint32_t(n); ++j) {
    const Transformd& bind = clip.skeleton.bind_pose[j];
    decode_track_samples(track_view(clip, TrackType::rotation, j), bind.rotation, poses.rotations(j));
    decode_track_samples(track_view(clip, TrackType::translation, j), bind.translation,
                         poses.translations(j));
    decode_track_samples(track_view(clip, TrackType::scale, j), bind.scale, poses.scales(j));
  }
#endif
  for (uint32_t j = 0; j < uint32_t(n); ++j) poses.mark_changed(j);
  poses.refresh();
}

ErrorReport runtime_error_report(const CompressedClip& clip, const RawClip& source, Variant variant,
                                 double shell) {
  DecodedPoses poses(source, shell);
  measure_through_runtime(clip, variant, poses);
  return poses.report();
}

}  // namespace vela::codec
