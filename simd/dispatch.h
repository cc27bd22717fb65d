// simd/dispatch.h — the kernel table of each instruction set.
#pragma once

#include "simd/kernels.h"
#include "vela/runtime.h"

namespace vela::simd {

// The kernels of `isa` (whether the CPU runs them is the caller's check: isa_supported).
const KernelTable& kernels_for(Isa isa);

}  // namespace vela::simd
