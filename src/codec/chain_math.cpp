#include "codec/chain_math.h"

namespace vela::codec {
Quatd chain_end(const RotationSegment& segment) {
  const double span = segment.frame1 > segment.frame0 ? double(segment.frame1 - segment.frame0) : 0.0;
  double s = 0, c = 1;
  chain_sincos(segment.speed * span * 0.5, s, c);
  const Quatd step{segment.axis.x * s, segment.axis.y * s, segment.axis.z * s, c};
  return normalize(segment.q * step);
}

}  // namespace vela::codec
