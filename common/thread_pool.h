// ThreadPool: a fixed set of threads that run the iterations of ParallelFor calls, shared by
// every caller of a process (the server's vector environments all step on one pool).
//
// A call's iterations are claimed one at a time from a shared counter by the calling thread and
// by any idle worker, so the caller works instead of sleeping and never waits for a busy pool:
// each call makes progress on its own thread even when every worker is taken by other calls
// (which is also why a ParallelFor inside a ParallelFor cannot deadlock). The pool's size is the
// parallelism of one call, the caller included: ThreadPool(4) starts 3 workers; 0 and 1 start
// none, and ParallelFor runs inline. A call allocates nothing beyond, rarely, growing the queue
// of calls in progress. No exceptions: `fn` must not throw.
#ifndef GYMRPC_COMMON_THREAD_POOL_H_
#define GYMRPC_COMMON_THREAD_POOL_H_

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/functional/function_ref.h"

namespace gymrpc {

class ThreadPool {
 public:
  // Starts max(0, num_threads - 1) worker threads.
  explicit ThreadPool(int num_threads);
  // Joins the workers; no ParallelFor may be running.
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // The most threads that run one call's iterations: the workers and the caller.
  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Runs fn(0), ..., fn(n - 1), in any order and on any threads of the pool, and returns once
  // all have returned (their writes are then visible to the caller). Safe to call from several
  // threads at once, and from inside `fn`.
  void ParallelFor(int64_t n, absl::FunctionRef<void(int64_t)> fn);

 private:
  struct Job;

  void WorkerLoop();
  // Removes `job` from jobs_ if it is still there. Requires mu_.
  void Unqueue(Job* job);

  std::mutex mu_;
  std::condition_variable work_available_;
  std::vector<Job*> jobs_;  // Calls with iterations perhaps unclaimed, oldest first.
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_THREAD_POOL_H_
