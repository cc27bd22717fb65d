// Error-driven key insertion. Every round measures every joint at every source
// sample through the decoder (DecodedPoses), attributes each violation to the one
// track in the joint's chain (the joint or an ancestor) that contributes most —
// its local error times its lever to the joint's vertices — and then, per track,
// inserts a key at the worst frame of every violating segment (in one batch, so
// long clips converge in few rounds). A violation at a frame that is already a key
// is quantization, not interpolation: the track's fields are widened instead.
// Every round adds a key, widens a field, or retires a track (keys everywhere at
// the widest fields), so the loop ends; a violation no track can reduce throws.
#include <algorithm>
#include <cmath>
#include <string>

#include "codec/compressor.h"
#include "vela/error.h"

namespace vela::codec {
namespace {

struct Candidate {
  uint32_t frame = 0;
  double weight = -1;
};

struct Blame {
  TrackType type = TrackType::rotation;
  uint32_t joint = 0;
  double weight = 0;
};

std::string describe(const RawClip& clip, uint32_t joint, uint32_t sample, double error, double target) {
  return clip.name + ": joint " + std::to_string(joint) + " '" + clip.skeleton.names[joint] + "' at sample " +
         std::to_string(sample) + " has error " + std::to_string(error) + " > " + std::to_string(target);
}

// 2·sin(θ/2) of the rotation between a and b: monotonic in the angle θ, ≈ θ when
// small, and cheaper than angle_between (no atan2) in this inner loop.
double rotation_difference(Quatd a, Quatd b) {
  const Quatd d = conjugate(a) * b;
  return 2.0 * std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) / std::max(length(d), 1e-300);
}

}  // namespace

void Compressor::insert_keys(double target) {
  const size_t n = num_joints();
  const std::vector<int32_t>& parents = source_.skeleton.parents;
  std::array<std::vector<std::vector<Candidate>>, 3> candidates;
  for (auto& c : candidates) c.resize(n);
  for (uint32_t round = 0;; ++round) {
    poses_.refresh();
    if (poses_.max_error() <= target) return;
    if (round > 100000) throw Error(source_.name + ": key insertion does not converge");
    for (auto& c : candidates)
      for (auto& list : c) list.clear();
    for (uint32_t j = 0; j < n; ++j) {
      if (poses_.joint_max(j) <= target) continue;
      for (uint32_t s = 0; s < source_.num_samples; ++s) {
        const double e = poses_.error(j, s);
        if (e <= target) continue;
        Blame best;
        for (int32_t a = int32_t(j); a != kNoParent; a = parents[size_t(a)]) {
          const uint32_t ua = uint32_t(a);
          const double arm = lever(ua, j, s);
          const double weights[3] = {
              rotation_difference(poses_.lossy_rotation(ua, s), source_.rotations[ua][s]) * arm,
              vela::distance(poses_.lossy_translation(ua, s), source_.translations[ua][s]),
              vela::distance(poses_.lossy_scale(ua, s), source_.scales[ua][s]) * arm};
          for (int t = 0; t < 3; ++t) {
            if (plan(TrackType(t), ua).exhausted || !(weights[t] > best.weight)) continue;
            best = {TrackType(t), ua, weights[t]};
          }
        }
        if (!(best.weight > 0))
          throw Error(
              describe(source_, j, s, e, target) +
              " and no track of its chain can be refined further (each is at its widest fields where it "
              "errs, or a constant of a single-sample clip): its values may span a range fixed point cannot "
              "resolve");
        TrackPlan& p = plan(best.type, best.joint);
        std::vector<Candidate>& list = candidates[size_t(best.type)][best.joint];
        const size_t segments = p.kind == TrackKind::animated ? p.frames.size() - 1 : 1;
        if (list.empty()) list.resize(segments);
        const size_t segment = p.kind == TrackKind::animated ? segment_key(p.frames, s) : 0;
        if (best.weight > list[segment].weight) list[segment] = {s, best.weight};
      }
    }
    for (size_t t = 0; t < 3; ++t) {
      for (uint32_t a = 0; a < n; ++a) {
        const std::vector<Candidate>& list = candidates[t][a];
        if (list.empty()) continue;
        TrackPlan& p = plan(TrackType(t), a);
        if (p.kind != TrackKind::animated) {
          if (source_.num_samples < 2) {
            p.exhausted = true;  // a single sample: nothing to animate
            continue;
          }
          p.kind = TrackKind::animated;
          p.frames = {0, last_frame()};
          p.bits = initial_bits(TrackType(t));
          for (const Candidate& c : list)
            if (c.weight >= 0 && c.frame != 0 && c.frame != last_frame()) p.frames.push_back(c.frame);
          std::sort(p.frames.begin(), p.frames.end());
          update(TrackType(t), a);
          continue;
        }
        bool quantization_limited = false;
        std::vector<uint32_t> added;
        for (const Candidate& c : list) {
          if (c.weight < 0) continue;
          if (std::binary_search(p.frames.begin(), p.frames.end(), c.frame))
            quantization_limited = true;
          else
            added.push_back(c.frame);
        }
        bool widened = false;
        if (quantization_limited) {
          const FieldBits top = max_bits(TrackType(t));
          for (int i = 0; i < 3; ++i) {
            const uint8_t wider = uint8_t(std::min<int>(top.b[i], p.bits.b[i] + 2));
            widened = widened || wider != p.bits.b[i];
            p.bits.b[i] = wider;
          }
        }
        if (added.empty() && !widened) {
          p.exhausted = true;
          continue;
        }
        p.frames.insert(p.frames.end(), added.begin(), added.end());
        std::sort(p.frames.begin(), p.frames.end());
        p.block_coarsening.clear();  // blocks of keys have moved, and the error is too large
        update(TrackType(t), a);
      }
    }
  }
}

}  // namespace vela::codec
