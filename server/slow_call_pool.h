// SlowCallPool: the threads that answer the calls which may take milliseconds (Make,
// GetTransitionModel, Close: building an environment or its transition model, freeing a large
// one), so that they never hold up the io threads, which answer every client's steps inline.
// With one io thread, a client looping Makes of 100x100 GridWorlds and their transition
// models used to stall every other client's steps for their whole length (a CartPole step's p99
// went from 0.95 to 115 ms); bench/README.md's noisy_neighbour figure measures what is left.
// Tasks run in the order they come, each on one of the threads. Header-only, as the call
// plumbing that uses it (unary_call.h), which bench/'s gRPC echo server shares.
#ifndef GYMRPC_SERVER_SLOW_CALL_POOL_H_
#define GYMRPC_SERVER_SLOW_CALL_POOL_H_

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace gymrpc::server {

class SlowCallPool {
 public:
  // Starts max(1, threads) threads.
  explicit SlowCallPool(int threads) {
    for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { Loop(); });
  }
  // Runs what is queued, then joins the threads.
  ~SlowCallPool() {
    {
      std::lock_guard lock(mu_);
      stopping_ = true;
    }
    work_available_.notify_all();
    for (std::thread& thread : threads_) thread.join();
  }
  SlowCallPool(const SlowCallPool&) = delete;
  SlowCallPool& operator=(const SlowCallPool&) = delete;

  int threads() const { return static_cast<int>(threads_.size()); }

  // Runs `task` on one of the threads, once those before it have started.
  void Run(std::function<void()> task) {
    {
      std::lock_guard lock(mu_);
      tasks_.push_back(std::move(task));
    }
    work_available_.notify_one();
  }

 private:
  void Loop() {
    std::unique_lock lock(mu_);
    for (;;) {
      work_available_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;  // stopping, with nothing left to run
      std::function<void()> task = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      task();
      lock.lock();
    }
  }

  std::mutex mu_;
  std::condition_variable work_available_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_SLOW_CALL_POOL_H_
