// sample_batch: a crowd of instances, optionally over the shared thread pool. Each
// instance is sampled exactly as sample() would, so results do not depend on the
// thread count.
#include <exception>
#include <mutex>
#include <string>

#include "runtime/context_state.h"
#include "runtime/thread_pool.h"
#include "vela/error.h"

namespace vela {

void sample_batch(std::span<const Instance> instances, unsigned threads) {
  // Checked here, on the caller's thread, so that workers never throw.
  for (size_t i = 0; i < instances.size(); ++i) {
    const Instance& in = instances[i];
    if (!in.context) throw Error("sample_batch: instance " + std::to_string(i) + " has no context");
    if (in.out.size() < in.context->clip().num_joints())
      throw Error("sample_batch: instance " + std::to_string(i) + ": output holds " +
                  std::to_string(in.out.size()) + " joints, its clip has " +
                  std::to_string(in.context->clip().num_joints()));
  }
  struct Work {
    const Instance* instances;
    std::mutex mutex;
    std::exception_ptr error;  // the first failure (a corrupt clip), rethrown here
  } work{instances.data(), {}, {}};
  const auto task = [](void* p, size_t i) {
    Work& w = *static_cast<Work*>(p);
    const Instance& in = w.instances[i];
    try {
      sample(*in.context, in.time, in.out);
    } catch (...) {
      std::lock_guard<std::mutex> lock(w.mutex);
      if (!w.error) w.error = std::current_exception();
    }
  };
  runtime::ThreadPool::shared().run(instances.size(), threads, task, &work);
  if (work.error) std::rethrow_exception(work.error);
}

}  // namespace vela
