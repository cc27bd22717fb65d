// simd/xsimd_isolated.h — includes xsimd for one per-ISA translation unit.
//
// xsimd 8.1 defines two non-template inline functions (the huge-argument path of
// sin/cos/sincos): every per-ISA object would emit them as weak symbols under the
// same name, and the linker would keep one arbitrary copy — possibly AVX-512
// encoded — for every ISA. Renaming them per ISA (VELA_ISA_SUFFIX) makes each
// translation unit's copy its own. tests/isa_symbols.cmake checks that no other
// symbol is shared.
#pragma once

#ifndef VELA_KERNEL_TU
#error "simd/xsimd_isolated.h is for the per-ISA kernel translation units only"
#endif
#ifndef VELA_ISA_SUFFIX
#error "define VELA_ISA_SUFFIX (sse2, sse41, avx2, avx512) before including simd/xsimd_isolated.h"
#endif

#define VELA_PASTE2(a, b) a##b
#define VELA_PASTE(a, b) VELA_PASTE2(a, b)
#define __ieee754_rem_pio2 VELA_PASTE(vela_ieee754_rem_pio2_, VELA_ISA_SUFFIX)
#define __kernel_rem_pio2 VELA_PASTE(vela_kernel_rem_pio2_, VELA_ISA_SUFFIX)

#include <xsimd/xsimd.hpp>

#undef __kernel_rem_pio2
#undef __ieee754_rem_pio2
