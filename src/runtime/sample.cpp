// sample(): refresh the stale lanes, then one kernel call over every joint.
#include <string>

#include "runtime/context_state.h"
#include "vela/error.h"

namespace vela {
namespace {

static_assert(sizeof(Transformf) == 10 * sizeof(float), "the kernels write Transformf as 10 packed floats");

[[noreturn]] void too_small(const Context::State& s, const char* what, size_t have) {
  throw Error(std::string("sample: ") + what + " holds " + std::to_string(have) + " joints, clip '" +
              s.clip->name + "' has " + std::to_string(s.joints));
}

}  // namespace

void sample(Context& context, double time, const PoseSoA& out) {
  Context::State& s = context.state();
  if (out.capacity < s.joints) too_small(s, "PoseSoA capacity", out.capacity);
  float** const soa = s.args.soa;  // (the kernel's order: rotation, translation, scale)
  for (int k = 0; k < 4; ++k) soa[k] = out.rotation[k];
  for (int k = 0; k < 3; ++k) soa[4 + k] = out.translation[k], soa[7 + k] = out.scale[k];
  bool any_null = false;  // (no branch per stream)
  for (int k = 0; k < 10; ++k) any_null |= soa[k] == nullptr;
  if (any_null && s.joints) throw Error("sample: a PoseSoA stream is null");
  s.args.aos = nullptr;
  s.prepare(time);
  s.kernels->soa[size_t(s.variant)](s.args);
}

void sample(Context& context, double time, std::span<Transformf> out) {
  Context::State& s = context.state();
  if (out.size() < s.joints) too_small(s, "the output span", out.size());
  s.prepare(time);
  s.args.aos = reinterpret_cast<float*>(out.data());
  s.kernels->aos[size_t(s.variant)](s.args);
}

}  // namespace vela
