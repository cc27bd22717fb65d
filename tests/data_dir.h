// Where the tests find the shared motion-capture clips.
#pragma once

#include <string>
#include <vector>

namespace vela::testing {

// $VELA_DATA_DIR, or the build's default (../shared/data beside the repository).
std::string data_dir();
// True when the folder exists.
bool have_data();
// Every file under data_dir()/sub whose name ends with `suffix`, sorted.
std::vector<std::string> data_files(const std::string& sub, const std::string& suffix);
// A message naming the folder, for skips and failures.
std::string missing_data_message();

}  // namespace vela::testing

// Use at the top of a test that needs the shared data: fails under CI (where the
// data must be present), skips with a clear message elsewhere.
#define VELA_REQUIRE_DATA()                                                     \
  do {                                                                          \
    if (!::vela::testing::have_data()) {                                        \
      if (std::getenv("CI")) FAIL() << ::vela::testing::missing_data_message(); \
      GTEST_SKIP() << ::vela::testing::missing_data_message();                  \
    }                                                                           \
  } while (0)
