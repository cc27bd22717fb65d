#include "data_dir.h"

#include <cstdlib>
#include <filesystem>

#include "vela/readers.h"

namespace vela::testing {

std::string data_dir() {
  if (const char* env = std::getenv("VELA_DATA_DIR"); env && *env) return env;
  return VELA_DEFAULT_DATA_DIR;
}

bool have_data() { return std::filesystem::is_directory(data_dir()); }

std::vector<std::string> data_files(const std::string& sub, const std::string& suffix) {
  return files_with_suffix((std::filesystem::path(data_dir()) / sub).string(), suffix);
}

std::string missing_data_message() {
  return "shared motion-capture data not found at '" + data_dir() +
         "': set VELA_DATA_DIR to the folder holding acl/ and bvh/";
}

}  // namespace vela::testing
