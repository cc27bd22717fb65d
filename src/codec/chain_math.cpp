#include "codec/chain_math.h"

namespace vela::codec {

void chain_sincos(double x, double& s, double& c) {
  const double x2 = x * x;
  // Horner from the highest term: sin = x (1 − x²/(2·3) (1 − x²/(4·5) (…))).
  double sin_series = 1.0, cos_series = 1.0;
  for (int k = 12; k >= 1; --k) {
    sin_series = 1.0 - x2 / double((2 * k) * (2 * k + 1)) * sin_series;
    cos_series = 1.0 - x2 / double((2 * k - 1) * (2 * k)) * cos_series;
  }
  s = x * sin_series;
  c = cos_series;
}

RotationSegment velocity_segment(uint32_t key, uint32_t frame0, uint32_t frame1, Quatd q, Vec3d axis,
                                 double angle) {
  RotationSegment seg;
  seg.key = key;
  seg.frame0 = frame0;
  seg.frame1 = frame1;
  seg.q = q;
  seg.axis = axis;
  const double span = frame1 > frame0 ? double(frame1 - frame0) : 1.0;
  seg.speed = angle / span;
  seg.v0 = {0, 0, 0};
  seg.delta = {0, 0, 0};
  seg.q1 = chain_end(seg);
  return seg;
}

Quatd chain_end(const RotationSegment& segment) {
  const double span = segment.frame1 > segment.frame0 ? double(segment.frame1 - segment.frame0) : 0.0;
  double s = 0, c = 1;
  chain_sincos(segment.speed * span * 0.5, s, c);
  const Quatd step{segment.axis.x * s, segment.axis.y * s, segment.axis.z * s, c};
  return normalize(segment.q * step);
}

}  // namespace vela::codec
