// vela — command-line tool. Each command is in src/cli/cmd_<name>.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command.h"
#include "vela/error.h"

namespace vela::cli {

std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}

bool Args::take_flag(const std::string& name) {
  const auto it = std::find(words_.begin(), words_.end(), name);
  if (it == words_.end()) return false;
  words_.erase(it);
  return true;
}

std::optional<std::string> Args::take_value(const std::string& name) {
  for (auto it = words_.begin(); it != words_.end(); ++it) {
    if (*it == name) {
      if (it + 1 == words_.end()) throw Error("option " + name + " needs a value");
      std::string value = *(it + 1);
      words_.erase(it, it + 2);
      return value;
    }
    if (it->rfind(name + "=", 0) == 0) {
      std::string value = it->substr(name.size() + 1);
      words_.erase(it);
      return value;
    }
  }
  return std::nullopt;
}

double Args::take_double(const std::string& name, double fallback) {
  const auto text = take_value(name);
  if (!text) return fallback;
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text->size() || !std::isfinite(value))
    throw Error("option " + name + ": '" + *text + "' is not a finite number");
  return value;
}

std::optional<uint64_t> Args::take_whole(const std::string& name, uint64_t min, uint64_t max) {
  const auto text = take_value(name);
  if (!text) return std::nullopt;
  size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text->size() || (*text)[0] == '-' || value < min || value > max)
    throw Error("option " + name + ": '" + *text + "' is not a whole number in [" + std::to_string(min) +
                ", " + std::to_string(max) + "]");
  return uint64_t(value);
}

std::string Args::take_positional(const std::string& what) {
  for (auto it = words_.begin(); it != words_.end(); ++it) {
    if (it->size() > 1 && (*it)[0] == '-') continue;
    std::string value = *it;
    words_.erase(it);
    return value;
  }
  throw Error("missing " + what);
}

void Args::finish() const {
  if (!words_.empty()) throw Error("unexpected argument '" + words_.front() + "'");
}

}  // namespace vela::cli

namespace {

void print_usage(FILE* to) {
  std::fprintf(to, "usage: vela COMMAND ...\n\ncommands:\n");
  auto sorted = vela::cli::commands();
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& c : sorted) std::fprintf(to, "  vela %s\n", c.usage.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "help") {
    print_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  for (const auto& command : vela::cli::commands()) {
    if (command.name != name) continue;
    vela::cli::Args args(std::vector<std::string>(argv + 2, argv + argc));
    try {
      return command.run(args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vela %s: error: %s\n", name.c_str(), e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "vela: unknown command '%s'\n", name.c_str());
  print_usage(stderr);
  return 2;
}
