#include "vela/segment.h"

namespace vela {

Quatd evaluate_velocity(const RotationSegment& s, double u) {
  return s.q * from_axis_angle(s.axis, s.speed * u);
}

Quatd evaluate_expmap(const RotationSegment& s, double u) { return quat_exp(s.v0 + s.delta * u); }

Quatd evaluate_keyframe(const RotationSegment& s, double u) {
  const double span = s.frame1 > s.frame0 ? double(s.frame1 - s.frame0) : 1.0;
  return nlerp(s.q, s.q1, u / span);
}

Vec3d evaluate_vector(const VectorSegment& s, double u) { return s.value + s.velocity * u; }

Quatd evaluate_rotation(Codec codec, const RotationSegment& s, double u) {
  switch (codec) {
    case Codec::velocity:
    case Codec::velocity_chained:
      return evaluate_velocity(s, u);
    case Codec::expmap:
      return evaluate_expmap(s, u);
    case Codec::keyframe:
      return evaluate_keyframe(s, u);
  }
  return s.q;
}

}  // namespace vela
