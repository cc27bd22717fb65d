// The vela tool's commands: each lives in its own cmd_<name>.cpp and registers
// itself here, so main.cpp does not need to know them.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vela::cli {

// Arguments of one command. Commands take what they know; finish() rejects the rest.
class Args {
 public:
  explicit Args(std::vector<std::string> words) : words_(std::move(words)) {}
  bool take_flag(const std::string& name);                         // "--json"
  std::optional<std::string> take_value(const std::string& name);  // "--error 0.01" or "--error=0.01"
  double take_double(const std::string& name, double fallback);
  // "--count 3": a whole number in [min, max] (throws naming the option otherwise), or
  // nothing if the option is absent.
  std::optional<uint64_t> take_whole(const std::string& name, uint64_t min, uint64_t max);
  std::string take_positional(const std::string& what);  // throws if missing
  void finish() const;                                   // throws on anything left

 private:
  std::vector<std::string> words_;
};

struct Command {
  std::string name;
  std::string usage;  // one line: "info FILE [--json]"
  std::function<int(Args&)> run;
};

std::vector<Command>& commands();

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
// Whether `path` names a compressed clip (.vela) rather than a source clip.
inline bool is_vela_path(const std::string& path) { return ends_with(path, ".vela"); }

struct Register {
  Register(std::string name, std::string usage, std::function<int(Args&)> run) {
    commands().push_back({std::move(name), std::move(usage), std::move(run)});
  }
};

}  // namespace vela::cli
