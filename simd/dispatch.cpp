// The dispatcher sees only declarations (simd/kernels.h): it takes the addresses of
// each ISA's table and never instantiates kernel code itself.
#include "simd/dispatch.h"

#include <string>

#include "vela/error.h"

namespace vela::simd {

const KernelTable& kernels_for(Isa isa) {
  switch (isa) {
    case Isa::scalar:
      return Kernels<ScalarTag>::table();
    case Isa::sse2:
      return Kernels<Sse2Tag>::table();
    case Isa::sse41:
      return Kernels<Sse41Tag>::table();
    case Isa::avx2:
      return Kernels<Avx2Tag>::table();
    case Isa::avx512:
      return Kernels<Avx512Tag>::table();
  }
  throw Error("kernels_for: unknown instruction set " + std::to_string(int(isa)));
}

}  // namespace vela::simd
