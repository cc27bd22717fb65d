// A small pool of std::threads for sample_batch: workers are created on first need
// and kept; run() hands out task indices through one atomic counter, the calling
// thread works too, and run() returns when every task is done.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

namespace vela::runtime {

class ThreadPool {
 public:
  using Task = void (*)(void* context, size_t index);

  static ThreadPool& shared();
  ~ThreadPool();

  // task(context, i) for every i in [0, count), on `threads` threads in all
  // (including the caller). Calls from several threads are serialised.
  void run(size_t count, unsigned threads, Task task, void* context);

 private:
  void work(unsigned id);
  void drain();

  std::mutex run_mutex_;  // one run() at a time
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  uint64_t generation_ = 0;
  unsigned wanted_ = 0;  // workers taking part in the current run
  unsigned busy_ = 0;    // workers still inside the current run
  bool stop_ = false;
  Task task_ = nullptr;
  void* context_ = nullptr;
  size_t count_ = 0;
  std::atomic<size_t> next_{0};
};

}  // namespace vela::runtime
