// Shared by the tests that compare two ways of playing a clip bit for bit (a
// SeekIndex, a SegmentTable against plain decoding): the comparison, the times, a
// crowd sampled on two threads against one thread, and corrupt payloads.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "vela/error.h"
#include "vela/runtime.h"

namespace vela::testing {

inline bool same_bits(const std::vector<Transformf>& a, const std::vector<Transformf>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Transformf)) == 0;
}

// Whether contexts a and b (of the same clip) sample the same bits at `time`.
inline bool same_pose_at(Context& a, Context& b, double time) {
  std::vector<Transformf> x(a.clip().num_joints()), y(b.clip().num_joints());
  sample(a, time, x);
  sample(b, time, y);
  return same_bits(x, y);
}

// `searched` reset, then sampled at `time` into `pose` on another thread: a context
// decodes keys ahead only if nothing else was refreshed on its thread in between
// (runtime/context.cpp), so a reference sampled here leaves the context compared with it
// as it would be alone.
inline void sample_searched_elsewhere(Context& searched, double time, std::vector<Transformf>& pose) {
  std::thread([&] {
    searched.reset();
    sample(searched, time, pose);
  }).join();
}

// Forward at 60 Hz over the loop's end, backward, random jumps, and past both ends.
inline std::vector<double> access_pattern(const CompressedClip& clip, uint32_t seed) {
  std::vector<double> times;
  const double d = clip.duration();
  for (double t = 0.8 * d; t < 1.2 * d; t += 1.0 / 60) times.push_back(t < d ? t : t - d);
  for (double t = d; t > 0; t -= 2.7 / clip.sample_rate) times.push_back(t);
  // Forward past keys: 2.3 frames a step, and 4.3 (a SegmentTable's contexts step over
  // at most 4 frames past their fresh window and search beyond).
  for (double step : {2.3, 4.3})
    for (double t = 0; t < d; t += step / clip.sample_rate) times.push_back(t);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> any(0.0, d);
  for (int i = 0; i < 150; ++i) times.push_back(any(rng));
  times.insert(times.end(), {-1.0, 0.0, d, d + 5});
  return times;
}

// Instance i of `with` (sample_batch on two threads) and of `without` (one thread),
// both of `clip`, sampled at the same random times for 20 rounds: the same bits.
inline void expect_crowds_alike(std::vector<Context>& with, std::vector<Context>& without,
                                const CompressedClip& clip) {
  ASSERT_EQ(with.size(), without.size());
  const size_t n = with.size();
  std::vector<std::vector<Transformf>> a(n, std::vector<Transformf>(clip.num_joints())), b = a;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> any(0.0, clip.duration());
  for (int round = 0; round < 20; ++round) {
    std::vector<Instance> x, y;
    for (size_t i = 0; i < n; ++i) {
      const double t = any(rng);
      x.push_back({&with[i], t, a[i]});
      y.push_back({&without[i], t, b[i]});
    }
    sample_batch(x, 2);
    sample_batch(y, 1);
    for (size_t i = 0; i < n; ++i) ASSERT_TRUE(same_bits(a[i], b[i])) << "round " << round << " " << i;
  }
}

// Copies of `good` with one payload bit flipped (every 97th from a quarter of the
// payload on), until five of them failed to build: `build(clip)` makes the aid (a
// SeekIndex, a SegmentTable) or throws vela::Error, which must name the clip and the
// joint ("<what> of clip '<name>', joint "); where it builds, `play(clip, aid, bit)`
// checks it. Both outcomes must occur.
template <class Build, class Play>
void expect_corrupt_payloads_fail_or_play(const CompressedClip& good, const std::string& what, Build build,
                                          Play play) {
  int build_failures = 0, builds = 0;
  for (size_t bit = good.payload.size() * 2; bit < good.payload.size() * 8 && build_failures < 5; bit += 97) {
    CompressedClip clip = good;
    clip.payload[bit / 8] ^= uint8_t(1u << (bit % 8));
    std::optional<decltype(build(clip))> aid;
    try {
      aid.emplace(build(clip));
    } catch (const Error& e) {
      ++build_failures;
      const std::string message = e.what();
      EXPECT_NE(message.find(what + " of clip '" + clip.name + "', joint "), std::string::npos) << message;
      continue;
    }
    ++builds;
    play(clip, *aid, bit);
  }
  EXPECT_GT(build_failures, 0);
  EXPECT_GT(builds, 0);
}

}  // namespace vela::testing
