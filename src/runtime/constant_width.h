// Internal: a loop's count as a compile-time constant, so that the compiler unrolls it
// (the row copies of runtime/context.cpp and runtime/ahead_steps.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <type_traits>

#include "vela/error.h"

namespace vela::runtime {

// Calls f(std::integral_constant<size_t, W>{}) for the W of kWidths that equals n.
// Throws vela::Error if none does (a layout this build does not unroll).
// (Inlined: called where the copy runs, it keeps the caller's variables in registers.)
template <size_t... kWidths, class F>
[[gnu::always_inline]] inline void with_constant_width(size_t n, F&& f) {
  const bool found = ((n == kWidths && (f(std::integral_constant<size_t, kWidths>{}), true)) || ...);
  if (!found) throw Error("internal: no unrolled copy of " + std::to_string(n) + " values");
}

}  // namespace vela::runtime
