#include "worker_threads.hpp"

#include <algorithm>
#include <new>
#include <system_error>

namespace isopart {

int max_worker_threads() {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::clamp(4 * cores, 4, 256);
}

int worker_count(int requested) {
  return std::clamp(requested, 1, max_worker_threads());
}

WorkerThreads::WorkerThreads(int count, const std::function<void()>& work) {
  const int wanted = count < 1 ? 0 : worker_count(count);
  threads_.reserve(static_cast<std::size_t>(wanted));
  for (int t = 0; t < wanted; ++t) {
    try {
      threads_.emplace_back(work);
    } catch (const std::system_error&) {  // no stack, a process limit
      break;                              // go on with the threads started so far
    } catch (const std::bad_alloc&) {     // no memory for the thread's state
      break;
    }
  }
}

WorkerThreads::~WorkerThreads() {
  join();
}

void WorkerThreads::join() {
  for (std::thread& thread : threads_)
    if (thread.joinable()) thread.join();
}

void WorkerThreads::detach() {
  for (std::thread& thread : threads_)
    if (thread.joinable()) thread.detach();
}

}  // namespace isopart
