// Internal: the compressor's one measurement of what the decoder plays back.
//
// DecodedPoses holds the lossy local value of every track at every source sample
// and the object-space virtual-vertex error (vela::vertex_error, ACL's metric) of
// every joint at every sample. A track's values come from decode_track_samples —
// the codec's own key decoder, then the exact motion model of segment.h in double
// precision — or, for the final check, from the run-time sampler itself
// (measure_through_runtime). Changing a track re-measures only the joints of its
// subtree.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/track_view.h"
#include "vela/compress.h"
#include "vela/error_metric.h"
#include "vela/raw_clip.h"

namespace vela::codec {

// Values of a track at every source sample, through its decoder.
void decode_track_samples(const TrackView& view, Quatd bind, std::span<Quatd> out);
void decode_track_samples(const TrackView& view, Vec3d bind, std::span<Vec3d> out);

class DecodedPoses {
 public:
  DecodedPoses(const RawClip& source, double shell);

  size_t num_joints() const { return joints_; }
  uint32_t num_samples() const { return samples_; }
  const RawClip& source() const { return source_; }

  // A track's lossy values (one per sample); call mark_changed(joint) after writing.
  std::span<Quatd> rotations(uint32_t joint) { return {&rotations_[size_t(joint) * samples_], samples_}; }
  std::span<Vec3d> translations(uint32_t joint) {
    return {&translations_[size_t(joint) * samples_], samples_};
  }
  std::span<Vec3d> scales(uint32_t joint) { return {&scales_[size_t(joint) * samples_], samples_}; }
  void mark_changed(uint32_t joint) { changed_[joint] = 1; }
  // Re-measures every joint below a changed one.
  void refresh();

  double error(uint32_t joint, uint32_t sample) const { return errors_[size_t(joint) * samples_ + sample]; }
  double joint_max(uint32_t joint) const { return joint_max_[joint]; }
  double max_error() const;
  ErrorReport report() const;

  Quatd lossy_rotation(uint32_t joint, uint32_t sample) const {
    return rotations_[size_t(joint) * samples_ + sample];
  }
  Vec3d lossy_translation(uint32_t joint, uint32_t sample) const {
    return translations_[size_t(joint) * samples_ + sample];
  }
  Vec3d lossy_scale(uint32_t joint, uint32_t sample) const {
    return scales_[size_t(joint) * samples_ + sample];
  }
  const Transformd& source_object(uint32_t joint, uint32_t sample) const {
    return evaluator_.source_object(sample)[joint];
  }
  double distance(uint32_t joint) const { return distances_[joint]; }

 private:
  const RawClip& source_;
  ErrorEvaluator evaluator_;
  size_t joints_;
  uint32_t samples_;
  std::vector<double> distances_;
  std::vector<Quatd> rotations_;  // joint-major
  std::vector<Vec3d> translations_, scales_;
  std::vector<Transformd> object_;  // sample-major: the lossy object pose
  std::vector<double> errors_;      // joint-major
  std::vector<double> joint_max_;
  std::vector<uint8_t> changed_;
};

// Samples `clip` with the run-time sampler (vela::Context on the default ISA,
// decoding with `variant`) at every source sample time, and writes the poses into
// `poses` (every track), refreshing its errors.
void measure_through_runtime(const CompressedClip& clip, Variant variant, DecodedPoses& poses);

// The run-time measurement alone, as compress() reports it.
ErrorReport runtime_error_report(const CompressedClip& clip, const RawClip& source, Variant variant,
                                 double shell);

}  // namespace vela::codec
