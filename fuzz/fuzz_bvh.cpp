// libFuzzer target: parse_bvh on the raw bytes (see fuzz/fuzz_readers.h for what
// is checked). Seeds: truncated heads of the shared BVH files (fuzz/run.sh).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string problem = vela::fuzz::check_bvh({reinterpret_cast<const char*>(data), size});
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_bvh: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
