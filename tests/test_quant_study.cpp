// `vela quant-study`: runs the tool with a small count and checks that its JSON
// names every scheme at every budget, with sane errors, for random and clip data.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <regex>
#include <string>

#include "data_dir.h"

namespace {

std::string run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), &pclose);
  if (!pipe) return {};
  std::string out;
  char buffer[4096];
  while (const size_t n = std::fread(buffer, 1, sizeof buffer, pipe.get())) out.append(buffer, n);
  return out;
}

struct Entry {
  double max_error, mean_error;
};

// "scheme/bits" -> errors, for the objects of one array ("random" or "clips").
std::map<std::string, Entry> entries(const std::string& json, const std::string& array) {
  const size_t start = json.find("\"" + array + "\": [");
  const size_t end = json.find(']', start);
  std::map<std::string, Entry> out;
  if (start == std::string::npos || end == std::string::npos) return out;
  const std::string body = json.substr(start, end - start);
  const std::regex object(
      R"re(\{"scheme": "([a-z_0-9]+)", "bits": ([0-9]+),[^}]*"max_error": ([-0-9.e+]+), "mean_error": ([-0-9.e+]+)\})re");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), object); it != std::sregex_iterator(); ++it)
    out[(*it)[1].str() + "/" + (*it)[2].str()] = {std::stod((*it)[3].str()), std::stod((*it)[4].str())};
  return out;
}

const char* const kSchemes[] = {"fixed4", "smallest_three", "smallest_three_precise", "expmap3",
                                "axis_angle"};

void check_entries(const std::map<std::string, Entry>& found, const std::string& array) {
  EXPECT_EQ(found.size(), std::size(kSchemes) * 9) << array;
  for (const char* scheme : kSchemes) {
    double previous_max = 10;
    for (int bits = 16; bits <= 48; bits += 4) {
      const auto it = found.find(std::string(scheme) + "/" + std::to_string(bits));
      ASSERT_NE(it, found.end()) << array << ": no " << scheme << " at " << bits << " bits";
      EXPECT_GT(it->second.max_error, 0.0) << array << " " << it->first;
      EXPECT_LE(it->second.max_error, 0.5) << array << " " << it->first;
      EXPECT_LE(it->second.mean_error, it->second.max_error) << array << " " << it->first;
      // More bits never hurt by more than sampling noise.
      EXPECT_LT(it->second.max_error, previous_max * 1.05) << array << " " << it->first;
      previous_max = it->second.max_error;
    }
  }
}

}  // namespace

TEST(QuantStudy, JsonHasEverySchemeAndBudget) {
  VELA_REQUIRE_DATA();
  const std::string json =
      run(std::string("\"") + VELA_CLI_PATH +
          "\" quant-study --json --count 3000 --clip-stride 10 --data \"" + vela::testing::data_dir() + "\"");
  ASSERT_FALSE(json.empty());
  EXPECT_NE(json.find("\"rotations_random\": 3000"), std::string::npos) << json;
  const std::smatch clips_count = [&] {
    std::smatch m;
    std::regex_search(json, m, std::regex(R"("rotations_clips": ([0-9]+))"));
    return m;
  }();
  ASSERT_FALSE(clips_count.empty()) << json;
  EXPECT_GT(std::stoll(clips_count[1].str()), 10000)
      << "every 10th animated rotation sample of the shared clips";
  check_entries(entries(json, "random"), "random");
  check_entries(entries(json, "clips"), "clips");
  // The axis-angle split is reported and adds up to the budget.
  EXPECT_NE(json.find(R"("scheme": "axis_angle", "bits": 32, "bits_used": 32, "axis_bits": )"),
            std::string::npos);
  // The track lists are skipped, not fatal.
  EXPECT_NE(json.find("track_list_float1f.acl.sjson"), std::string::npos);
}

TEST(QuantStudy, RejectsBadCount) {
  const std::string out =
      run(std::string("\"") + VELA_CLI_PATH + "\" quant-study --count 0 2>&1; echo \"exit=$?\"");
  EXPECT_NE(out.find("--count"), std::string::npos) << out;
  EXPECT_NE(out.find("exit=1"), std::string::npos) << out;
}
