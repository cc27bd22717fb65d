// Helpers of the reader tests that edit a valid text clip into broken variants.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "vela/error.h"
#include "vela/raw_clip.h"

namespace vela::testing {

// The message of the vela::Error that `parse(text, source_name)` throws ("" if none).
template <class Parse>
std::string parse_error_of(Parse parse, const std::string& text, const std::string& source_name) {
  try {
    parse(text, source_name);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Replaces the one occurrence of `from` in `text` (a test failure if it is missing or not unique).
inline std::string with(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from << " is not unique";
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

}  // namespace vela::testing
