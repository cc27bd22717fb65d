// What a pose's stores cost on this machine, apart from vela's code (bench/README.md,
// "What limits"):
// - store_floor_vector: a 44-joint pose's output as PoseSoA, 10 streams of 48 lanes
//   written by whole-vector stores (30 of 64 bytes on AVX-512, 60 of 32 on AVX2), as
//   the sampling kernels write it. `ns_per_64_bytes`.
// - forward_*: a chain of vector load, add, store through one 64-byte block of lanes.
//   When a key crossing's row is copied into the lanes by 4-byte stores and the kernel
//   then loads the block as a vector, the load cannot be forwarded from those stores:
//   it waits until they reach the cache (forward_lane_store). A whole-vector store is
//   forwarded (forward_vector_store), and so is a lane blended into the block in
//   registers and stored whole (forward_blended_store), which costs a load and a
//   whole store per stream instead. `ns_per_link` is one link of the chain.
// The AVX-512 functions are compiled for it alone (a target attribute) and report an
// error where the CPU lacks it.
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace vela::bench {
namespace {

constexpr size_t kOutputStreams = 10;  // rotation x y z w, translation x y z, scale x y z
constexpr size_t kLanes = 48;          // a 44-joint clip's lanes
constexpr size_t kStride = 64;         // floats from one stream to the next (a gap after the lanes)

alignas(64) float g_output[kOutputStreams * kStride];
alignas(64) float g_block[16];

bool has_avx512() { return __builtin_cpu_supports("avx512f"); }
bool has_avx2() { return __builtin_cpu_supports("avx2"); }

void report_rate(benchmark::State& state, const char* name, double per_iteration) {
  state.counters[name] = benchmark::Counter(double(state.iterations()) * per_iteration,
                                            benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One pose's output stores, kBytes a store: GCC's generic vectors, inlined into a
// function compiled for the ISA, become its whole-vector stores.
template <size_t kBytes>
[[gnu::always_inline]] inline void store_poses(benchmark::State& state) {
  using Vector [[gnu::vector_size(kBytes)]] = float;
  constexpr size_t kFloats = kBytes / sizeof(float);
  Vector v = Vector{} + 1.0f;
  for (auto _ : state) {
    for (size_t b = 0; b < kLanes; b += kFloats)
      for (size_t s = 0; s < kOutputStreams; ++s) std::memcpy(g_output + s * kStride + b, &v, kBytes);
    benchmark::ClobberMemory();
    v = v + v;
  }
}
[[gnu::target("avx512f")]] void store_poses_avx512(benchmark::State& state) { store_poses<64>(state); }
[[gnu::target("avx2")]] void store_poses_avx2(benchmark::State& state) { store_poses<32>(state); }

template <void (*kStore)(benchmark::State&)>
void store_floor_vector(benchmark::State& state, bool supported, const char* missing) {
  if (!supported) return state.SkipWithError(missing);
  kStore(state);
  report_rate(state, "ns_per_64_bytes", double(kOutputStreams * kLanes / 16));
}
void store_floor_vector_avx512(benchmark::State& state) {
  store_floor_vector<store_poses_avx512>(state, has_avx512(), "this CPU has no AVX-512");
}
void store_floor_vector_avx2(benchmark::State& state) {
  store_floor_vector<store_poses_avx2>(state, has_avx2(), "this CPU has no AVX2");
}

// One link: load the block, add, write it back as `kind` says; the next link's load
// reads what this one stored.
enum class Write { lane, vector, blended };

template <Write kWrite>
[[gnu::target("avx512f")]] void forward_chain_avx512(benchmark::State& state) {
  const __m512 step = _mm512_set1_ps(1e-9f);
  for (auto _ : state) {
    for (int link = 0; link < 64; ++link) {
      const __m512 v = _mm512_add_ps(_mm512_load_ps(g_block), step);
      if constexpr (kWrite == Write::lane) {
        g_block[5] = _mm512_cvtss_f32(v);  // one 4-byte store, as a row's copy
      } else if constexpr (kWrite == Write::vector) {
        _mm512_store_ps(g_block, v);
      } else {  // lane 5 of the loaded block replaced in registers, the block stored whole
        _mm512_store_ps(g_block, _mm512_mask_mov_ps(_mm512_load_ps(g_block), __mmask16(1u << 5), v));
      }
      benchmark::ClobberMemory();
    }
  }
}

template <Write kWrite>
void forward(benchmark::State& state) {
  if (!has_avx512()) return state.SkipWithError("this CPU has no AVX-512");
  forward_chain_avx512<kWrite>(state);
  report_rate(state, "ns_per_link", 64.0);
}

void forward_lane_store(benchmark::State& state) { forward<Write::lane>(state); }
void forward_vector_store(benchmark::State& state) { forward<Write::vector>(state); }
void forward_blended_store(benchmark::State& state) { forward<Write::blended>(state); }

BENCHMARK(store_floor_vector_avx512);
BENCHMARK(store_floor_vector_avx2);
BENCHMARK(forward_lane_store);
BENCHMARK(forward_vector_store);
BENCHMARK(forward_blended_store);

}  // namespace
}  // namespace vela::bench
