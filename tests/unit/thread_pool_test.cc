// The worker pool: every index exactly once, inline for 0 and 1 threads, real parallelism
// otherwise, and calls from several threads at once (and from inside a call) on one pool.
#include "common/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>
#include <vector>

namespace gymrpc {
namespace {

TEST(ThreadPoolTest, RunsEveryIndexExactlyOnceAndBlocksUntilDone) {
  for (int threads : {0, 1, 2, 4}) {
    ThreadPool pool(threads);
    for (int64_t n : {0, 1, 2, 7, 1000}) {
      // Plain ints: the pool's return must publish the workers' writes.
      std::vector<int> count(static_cast<size_t>(n), 0);
      pool.ParallelFor(n, [&](int64_t i) { ++count[static_cast<size_t>(i)]; });
      EXPECT_EQ(count, std::vector<int>(static_cast<size_t>(n), 1))
          << threads << " threads, n = " << n;
    }
  }
}

TEST(ThreadPoolTest, ZeroOrOneThreadRunsInlineOnTheCaller) {
  for (int threads : {0, 1}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.num_threads(), 1);
    std::vector<std::thread::id> ids(50);
    pool.ParallelFor(50,
                     [&](int64_t i) { ids[static_cast<size_t>(i)] = std::this_thread::get_id(); });
    EXPECT_EQ(std::set<std::thread::id>(ids.begin(), ids.end()),
              std::set<std::thread::id>{std::this_thread::get_id()});
  }
}

TEST(ThreadPoolTest, IterationsRunConcurrently) {
  ThreadPool pool(2);
  EXPECT_EQ(pool.num_threads(), 2);
  // Each iteration waits until both are in flight: a pool that ran them one after the other
  // would leave the first one waiting until the deadline.
  std::atomic<int> in_flight{0};
  std::atomic<bool> met{true};
  pool.ParallelFor(2, [&](int64_t) {
    ++in_flight;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (in_flight.load() < 2) {
      if (std::chrono::steady_clock::now() > deadline) {
        met = false;
        return;
      }
      std::this_thread::yield();
    }
  });
  EXPECT_TRUE(met.load());
}

TEST(ThreadPoolTest, ManyCallersShareOnePool) {
  ThreadPool pool(4);
  constexpr int kCallers = 8;
  constexpr int kCalls = 50;
  constexpr int64_t kN = 300;
  std::vector<int64_t> wrong(kCallers, 0);
  std::vector<std::thread> callers;
  for (int c = 0; c < kCallers; ++c) {
    callers.emplace_back([&, c] {
      for (int call = 0; call < kCalls; ++call) {
        std::vector<int64_t> out(kN, -1);
        pool.ParallelFor(kN, [&](int64_t i) { out[static_cast<size_t>(i)] = i * c + call; });
        for (int64_t i = 0; i < kN; ++i) {
          if (out[static_cast<size_t>(i)] != i * c + call) ++wrong[static_cast<size_t>(c)];
        }
      }
    });
  }
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(wrong, std::vector<int64_t>(kCallers, 0));
}

TEST(ThreadPoolTest, ACallInsideACallCompletes) {
  ThreadPool pool(3);
  std::vector<std::vector<int>> grid(6, std::vector<int>(40, 0));
  pool.ParallelFor(6, [&](int64_t row) {
    pool.ParallelFor(40, [&](int64_t col) {
      grid[static_cast<size_t>(row)][static_cast<size_t>(col)] += static_cast<int>(row + col);
    });
  });
  for (size_t row = 0; row < grid.size(); ++row) {
    for (size_t col = 0; col < grid[row].size(); ++col) {
      ASSERT_EQ(grid[row][col], static_cast<int>(row + col)) << row << ", " << col;
    }
  }
}

}  // namespace
}  // namespace gymrpc
