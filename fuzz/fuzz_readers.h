// What the reader fuzz targets check on every input, shared with
// tests/test_fuzz_regressions.cpp so that a saved crasher replays exactly.
//
// Contract: a reader either throws vela::Error or returns a clip that validates
// and can be sampled. Any other exception, a crash, a sanitizer report, a hang
// or an allocation beyond the fuzzer's limit is a finding.
#pragma once

#include <algorithm>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vela/error.h"
#include "vela/hierarchy.h"
#include "vela/raw_sampling.h"
#include "vela/readers.h"

namespace vela::fuzz {

// Empty when the input was rejected with vela::Error or accepted as a usable
// clip; otherwise what is wrong with the accepted clip. Other exceptions escape.
template <class Parse>
std::string check_reader(Parse parse, std::string_view text, const std::string& source_name) {
  RawClip clip;
  try {
    clip = parse(text, source_name);
  } catch (const Error&) {
    return {};
  }
  try {
    clip.validate(source_name);
  } catch (const Error& e) {
    return std::string("accepted clip does not validate: ") + e.what();
  }
  // Sample the start, middle and end, and put each pose through the hierarchy:
  // a reader must not return parents or sizes that break the reference path.
  std::vector<Transformd> local(clip.num_joints()), object(clip.num_joints());
  for (double fraction : {0.0, 0.5, 1.0}) {
    try {
      sample_raw(clip, clip.duration() * fraction, local);
    } catch (const Error& e) {
      return std::string("accepted clip does not sample: ") + e.what();
    }
    local_to_object<double>(clip.skeleton.parents, local, object);
  }
  return {};
}

inline std::string check_acl_sjson(std::string_view text) {
  return check_reader(parse_acl_sjson, text, "fuzz.acl.sjson");
}

inline std::string check_bvh(std::string_view text) { return check_reader(parse_bvh, text, "fuzz.bvh"); }

}  // namespace vela::fuzz
