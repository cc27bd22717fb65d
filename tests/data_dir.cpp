#include "data_dir.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace vela::testing {

std::string data_dir() {
  if (const char* env = std::getenv("VELA_DATA_DIR"); env && *env) return env;
  return VELA_DEFAULT_DATA_DIR;
}

bool have_data() { return std::filesystem::is_directory(data_dir()); }

std::vector<std::string> data_files(const std::string& sub, const std::string& suffix) {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(data_dir()) / sub;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string missing_data_message() {
  return "shared motion-capture data not found at '" + data_dir() +
         "': set VELA_DATA_DIR to the folder holding acl/ and bvh/";
}

}  // namespace vela::testing
