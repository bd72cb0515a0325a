#include "rl/sweep/scheduler.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace gymrpc::sweep {

void RunInParallel(int64_t jobs, int parallel, int num_servers,
                   const std::function<void(int64_t job, int server)>& run,
                   const std::function<void()>& tick, std::chrono::milliseconds tick_every) {
  std::atomic<int64_t> next{0};
  std::mutex mu;
  std::condition_variable all_done;
  int working = static_cast<int>(std::min<int64_t>(std::max(parallel, 1), jobs));
  std::vector<std::thread> workers;
  for (int w = 0, n = working; w < n; ++w) {
    workers.emplace_back([&] {
      for (int64_t job = next++; job < jobs; job = next++) {
        run(job, static_cast<int>(job % num_servers));
      }
      std::lock_guard<std::mutex> lock(mu);
      if (--working == 0) all_done.notify_all();
    });
  }
  {
    std::unique_lock<std::mutex> lock(mu);
    while (working > 0) {
      all_done.wait_for(lock, tick_every);
      if (working > 0 && tick) {
        lock.unlock();
        tick();
        lock.lock();
      }
    }
  }
  for (std::thread& worker : workers) worker.join();
}

}  // namespace gymrpc::sweep
