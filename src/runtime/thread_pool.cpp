#include "runtime/thread_pool.h"

namespace vela::runtime {

ThreadPool& ThreadPool::shared() {
  static ThreadPool pool;
  return pool;
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::drain() {
  for (size_t i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1)) task_(context_, i);
}

void ThreadPool::work(unsigned id) {
  uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (generation_ != seen && id < wanted_); });
    if (stop_) return;
    seen = generation_;
    lock.unlock();
    drain();
    lock.lock();
    if (--busy_ == 0) done_.notify_all();
  }
}

void ThreadPool::run(size_t count, unsigned threads, Task task, void* context) {
  std::lock_guard<std::mutex> serial(run_mutex_);
  const unsigned helpers = threads > 1 ? threads - 1 : 0;
  if (helpers == 0 || count < 2) {
    for (size_t i = 0; i < count; ++i) task(context, i);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  while (workers_.size() < helpers) {
    const unsigned id = unsigned(workers_.size());
    workers_.emplace_back([this, id] { work(id); });
  }
  task_ = task;
  context_ = context;
  count_ = count;
  next_.store(0);
  wanted_ = helpers;
  busy_ = helpers;
  ++generation_;
  lock.unlock();
  wake_.notify_all();
  drain();
  lock.lock();
  done_.wait(lock, [&] { return busy_ == 0; });
}

}  // namespace vela::runtime
