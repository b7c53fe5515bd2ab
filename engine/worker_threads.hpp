// Worker threads started by a count a user gives (`-j`, `threads=`): bounded, and a
// refused thread never ends the process.
#pragma once

#include <functional>
#include <thread>
#include <vector>

namespace isopart {

// The most workers one pool starts: four per hardware thread, at most 256 (at least 4).
int max_worker_threads();

// `requested` clamped to [1, max_worker_threads()].
int worker_count(int requested);

// Up to `count` threads (clamped by worker_count; none for count < 1) that each run `work`
// once. When the system refuses a thread (std::system_error: no memory for its stack, a
// process limit; or std::bad_alloc), no more are started and the pool goes on with those it
// has, possibly none: started() tells. The destructor joins every thread still joinable, so
// that an exception thrown while they run never destroys a joinable std::thread.
class WorkerThreads {
 public:
  WorkerThreads(int count, const std::function<void()>& work);
  ~WorkerThreads();
  WorkerThreads(const WorkerThreads&) = delete;
  WorkerThreads& operator=(const WorkerThreads&) = delete;

  int started() const { return static_cast<int>(threads_.size()); }
  void join();
  // Leaves the threads running (their work must own what it uses).
  void detach();

 private:
  std::vector<std::thread> threads_;
};

}  // namespace isopart
