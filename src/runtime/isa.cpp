// Instruction-set names, support (CPUID + XGETBV) and the default choice.
#include <cstdlib>
#include <string>

#include "simd/cpu_features.h"
#include "vela/error.h"
#include "vela/runtime.h"

namespace vela {
namespace {

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse2, Isa::sse41, Isa::avx2, Isa::avx512};

}  // namespace

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::scalar:
      return "scalar";
    case Isa::sse2:
      return "sse2";
    case Isa::sse41:
      return "sse41";
    case Isa::avx2:
      return "avx2";
    case Isa::avx512:
      return "avx512";
  }
  return "unknown";
}

Isa parse_isa(const std::string& name) {
  std::string valid;
  for (const Isa isa : kIsas) {
    if (name == isa_name(isa)) return isa;
    valid += std::string(valid.empty() ? "" : "|") + isa_name(isa);
  }
  throw Error("unknown instruction set '" + name + "' (valid: " + valid + ")");
}

bool isa_supported(Isa isa) {
  const simd::CpuFeatures& f = simd::cpu_features();
  switch (isa) {
    case Isa::scalar:
      return true;
    case Isa::sse2:
      return f.sse2;
    case Isa::sse41:
      return f.sse41;
    case Isa::avx2:
      return f.avx2_fma;
    case Isa::avx512:
      return f.avx512;
  }
  return false;
}

Isa best_isa() {
  Isa best = Isa::scalar;
  for (const Isa isa : kIsas)
    if (isa_supported(isa)) best = isa;
  return best;
}

Isa default_isa() {
  const char* env = std::getenv("VELA_ISA");
  if (!env || !*env) return best_isa();
  const Isa isa = parse_isa(env);
  if (!isa_supported(isa))
    throw Error(std::string("VELA_ISA=") + env + ": this CPU or operating system does not support " + env +
                " (best supported: " + isa_name(best_isa()) + ")");
  return isa;
}

size_t isa_width(Isa isa) {
  switch (isa) {
    case Isa::scalar:
      return 1;
    case Isa::sse2:
    case Isa::sse41:
      return 4;
    case Isa::avx2:
      return 8;
    case Isa::avx512:
      return 16;
  }
  return 1;
}

}  // namespace vela
