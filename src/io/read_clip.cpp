// read_clip (dispatch by extension), the bounded file reader and the size limits
// shared by the text readers.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "vela/error.h"
#include "vela/readers.h"

namespace vela {
namespace {

bool ends_with_ignoring_case(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i) {
    char c = s[s.size() - suffix.size() + i];
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    if (c != suffix[i]) return false;
  }
  return true;
}

}  // namespace

std::string read_text_file(const std::string& path, size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw Error(path + ": cannot open: no such file");
  if (!std::filesystem::is_regular_file(status)) throw Error(path + ": not a regular file");
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read its size: " + ec.message());
  if (size > max_bytes)
    throw Error(path + ": " + std::to_string(size) + " bytes exceeds the limit of " +
                std::to_string(max_bytes) + " bytes");
  const std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw Error(path + ": cannot open: " + std::strerror(errno));
  std::string text(size_t(size), '\0');
  const size_t got = text.empty() ? 0 : std::fread(text.data(), 1, text.size(), file.get());
  if (got != text.size())
    throw Error(path + ": short read (" + std::to_string(got) + " of " + std::to_string(size) + " bytes)");
  // The file may have grown since we measured it: that is not ours to read.
  return text;
}

void check_clip_size(uint64_t joints, uint64_t samples, size_t text_bytes, const std::string& where) {
  if (joints > kMaxJoints)
    throw Error(where + ": " + std::to_string(joints) + " joints exceed the limit of " +
                std::to_string(kMaxJoints));
  if (samples > kMaxSamples)
    throw Error(where + ": " + std::to_string(samples) + " samples exceed the limit of " +
                std::to_string(kMaxSamples));
  const uint64_t values = joints * samples;
  if (values > kMaxValues)
    throw Error(where + ": " + std::to_string(joints) + " joints x " + std::to_string(samples) +
                " samples exceed " + "the limit of " + std::to_string(kMaxValues) + " values");
  if (values > kMaxValuesBeyondText && values > text_bytes)
    throw Error(where + ": " + std::to_string(joints) + " joints x " + std::to_string(samples) +
                " samples is more " + "values than the file's " + std::to_string(text_bytes) +
                " bytes could hold");
}

RawClip read_clip(const std::string& path) {
  if (ends_with_ignoring_case(path, ".sjson")) return read_acl_sjson(path);
  if (ends_with_ignoring_case(path, ".bvh")) return read_bvh(path);
  throw Error(path + ": unknown clip format: expected a .acl.sjson or .bvh file");
}

std::vector<std::string> files_with_suffix(const std::string& dir, const std::string& suffix) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace vela
