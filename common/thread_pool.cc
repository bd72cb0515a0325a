#include "common/thread_pool.h"

#include <algorithm>
#include <atomic>

namespace gymrpc {

// One ParallelFor call, on its caller's stack. Workers attach to it under the pool's mutex and
// detach under it too, so the caller knows when no worker can touch it any more.
struct ThreadPool::Job {
  Job(int64_t n, absl::FunctionRef<void(int64_t)> fn) : n(n), fn(fn) {}

  // Runs iterations until none is left to claim. Relaxed is enough: each index is claimed once
  // by the atomic, and the mutex on detaching publishes what fn wrote.
  void RunClaims() {
    for (int64_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) fn(i);
  }

  const int64_t n;
  const absl::FunctionRef<void(int64_t)> fn;
  std::atomic<int64_t> next{0};
  int attached = 0;                      // Workers inside RunClaims; guarded by mu_.
  std::condition_variable all_detached;  // Signalled under mu_ when `attached` drops to 0.
};

ThreadPool::ThreadPool(int num_threads) {
  for (int i = 1; i < num_threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  work_available_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::ParallelFor(int64_t n, absl::FunctionRef<void(int64_t)> fn) {
  if (workers_.empty() || n <= 1) {
    for (int64_t i = 0; i < n; ++i) fn(i);
    return;
  }
  Job job(n, fn);
  {
    std::lock_guard<std::mutex> lock(mu_);
    jobs_.push_back(&job);
  }
  // The caller takes a share itself, so at most n - 1 workers can help.
  const int64_t helpers = std::min<int64_t>(n - 1, static_cast<int64_t>(workers_.size()));
  for (int64_t i = 0; i < helpers; ++i) work_available_.notify_one();
  job.RunClaims();
  std::unique_lock<std::mutex> lock(mu_);
  Unqueue(&job);
  job.all_detached.wait(lock, [&job] { return job.attached == 0; });
}

void ThreadPool::WorkerLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    work_available_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
    if (stopping_) return;
    Job* job = jobs_.front();
    ++job->attached;
    lock.unlock();
    job->RunClaims();
    lock.lock();
    // Every iteration is claimed: no other worker needs to look at this job.
    Unqueue(job);
    if (--job->attached == 0) job->all_detached.notify_one();
  }
}

void ThreadPool::Unqueue(Job* job) {
  auto it = std::find(jobs_.begin(), jobs_.end(), job);
  if (it != jobs_.end()) jobs_.erase(it);
}

}  // namespace gymrpc
