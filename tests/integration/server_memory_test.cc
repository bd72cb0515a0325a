// The server's memory stays flat over 10,000 make/close cycles (the load test's memory half):
// its resident set after the last cycle is within 10% of what it was after the first 1,000,
// by which time the allocator and gRPC hold their working set. bench/server_memory_bench
// measures the same figure, and per-environment costs, without a threshold.
#include <gtest/gtest.h>

#include <memory>

#include "bench/resident_memory.h"
#include "client_cpp/remote_env.h"
#include "tests/integration/server_process.h"

namespace gymrpc::client {
namespace {

constexpr int kWarmupCycles = 1000;
constexpr int kCycles = 10000;

TEST(ServerMemoryTest, MakeAndCloseCyclesLeaveTheResidentSetFlat) {
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server = testing::ServerProcess::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  auto channel = grpc::CreateChannel((*server)->target(), grpc::InsecureChannelCredentials());
  int64_t after_warmup_kib = 0;
  for (int cycle = 1; cycle <= kCycles; ++cycle) {
    // A Bullet world and a toy-text environment in turn, reset and stepped once.
    absl::StatusOr<std::unique_ptr<RemoteEnv>> env =
        RemoteEnv::Make(channel, cycle % 2 == 0 ? "CartPole-v1" : "Taxi-v3");
    ASSERT_TRUE(env.ok()) << "cycle " << cycle << ": " << env.status();
    ASSERT_TRUE((*env)->Reset(cycle).ok());
    ASSERT_TRUE((*env)->Step(int64_t{0}).ok());
    ASSERT_TRUE((*env)->Close().ok());
    if (cycle == kWarmupCycles) {
      absl::StatusOr<int64_t> rss = bench::ResidentKib((*server)->pid());
      ASSERT_TRUE(rss.ok()) << rss.status();
      after_warmup_kib = *rss;
    }
  }
  absl::StatusOr<int64_t> final_kib = bench::ResidentKib((*server)->pid());
  ASSERT_TRUE(final_kib.ok()) << final_kib.status();
  EXPECT_LE(static_cast<double>(*final_kib), 1.10 * static_cast<double>(after_warmup_kib))
      << "RSS grew from " << after_warmup_kib << " KiB after " << kWarmupCycles << " cycles to "
      << *final_kib << " KiB after " << kCycles;
  EXPECT_EQ((*server)->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::client
