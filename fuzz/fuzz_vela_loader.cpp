// libFuzzer target: the .vela loader and the samplers driven by what it accepts
// (see fuzz/fuzz_vela.h for what is checked). Seeds: small files written by
// serialize_vela, in tests/fuzz_regressions/fuzz_vela_loader/.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_vela.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string problem = vela::fuzz::check_vela({data, size});
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_vela_loader: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
