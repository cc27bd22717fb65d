// The floor of a key crossing's copy, apart from vela's code: a SegmentTable row goes
// into a Context's lanes as one 4-byte store to each of its streams (8 for an expmap
// rotation: six values and two frames), each to a different cache line. This measures
// such stores alone, as the frame steps issue them (row after row), stream after stream
// (consecutive stores sharing a line), and the same bytes stored contiguously, so that
// bench/README.md can say which the copies are bound by. `ns_per_store` is the figure.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace vela::bench {
namespace {

constexpr size_t kStreams = 8;   // values of a row, as the lanes' streams
constexpr size_t kLanes = 48;    // a 44-joint clip's lanes
constexpr size_t kStride = 64;   // floats from one stream to the next (a Context's pool: lanes + a gap)
constexpr size_t kRowSets = 64;  // distinct sets of rows, cycled

struct Rows {
  explicit Rows(size_t per_set)
      : per_set(per_set), values(kRowSets * per_set * kStreams), joints(kRowSets * per_set) {
    for (size_t i = 0; i < values.size(); ++i) values[i] = float(i);
    // Each set: `per_set` distinct joints in increasing order, spread over the three blocks.
    for (size_t set = 0; set < kRowSets; ++set)
      for (size_t r = 0; r < per_set; ++r)
        joints[set * per_set + r] = uint32_t((r * kLanes / per_set + set) % kLanes);
  }
  size_t per_set;
  std::vector<float> values;
  std::vector<uint32_t> joints;
};

void report(benchmark::State& state, size_t rows) {
  const double stores = double(state.iterations()) * double(rows * kStreams);
  state.counters["ns_per_store"] =
      benchmark::Counter(stores, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Cycles through the row sets, calling store(lanes, values, joints, rows) for each.
template <class Store>
void run_lane_stores(benchmark::State& state, Store store) {
  const Rows rows(size_t(state.range(0)));
  std::vector<float> lanes(kStreams * kStride);
  size_t set = 0;
  for (auto _ : state) {
    store(lanes.data(), rows.values.data() + set * rows.per_set * kStreams,
          rows.joints.data() + set * rows.per_set, rows.per_set);
    benchmark::ClobberMemory();
    set = (set + 1) % kRowSets;
  }
  report(state, rows.per_set);
}

// Row after row, as runtime/context.cpp's frame step: each store to another stream.
void store_floor_scattered(benchmark::State& state) {
  run_lane_stores(state, [](float* lanes, const float* row, const uint32_t* joints, size_t rows) {
    for (size_t r = 0; r < rows; ++r, row += kStreams)
      for (size_t s = 0; s < kStreams; ++s) lanes[s * kStride + joints[r]] = row[s];
  });
}

// The same stores, stream after stream: consecutive ones mostly share a line.
void store_floor_by_stream(benchmark::State& state) {
  run_lane_stores(state, [](float* lanes, const float* values, const uint32_t* joints, size_t rows) {
    for (size_t s = 0; s < kStreams; ++s)
      for (size_t r = 0; r < rows; ++r) lanes[s * kStride + joints[r]] = values[r * kStreams + s];
  });
}

// The same bytes to one place, contiguous (the compiler's vector stores).
void store_floor_contiguous(benchmark::State& state) {
  const Rows rows(size_t(state.range(0)));
  std::vector<float> out(rows.per_set * kStreams);
  size_t set = 0;
  for (auto _ : state) {
    std::memcpy(out.data(), rows.values.data() + set * rows.per_set * kStreams, out.size() * sizeof(float));
    benchmark::ClobberMemory();
    set = (set + 1) % kRowSets;
  }
  report(state, rows.per_set);
}

// 15 rows: a 13_07 frame step (14 rotations, one translation); 28: a 131_01 pose.
BENCHMARK(store_floor_scattered)->Arg(15)->Arg(28);
BENCHMARK(store_floor_by_stream)->Arg(15)->Arg(28);
BENCHMARK(store_floor_contiguous)->Arg(15)->Arg(28);

}  // namespace
}  // namespace vela::bench
