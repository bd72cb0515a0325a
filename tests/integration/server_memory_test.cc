// The server's memory stays flat over 10,000 make/close cycles (the load test's memory half):
// its resident set after the last cycle is within 10% of what it was after the first 1,000,
// by which time the allocator and gRPC hold their working set. bench/server_memory_bench
// measures the same figure, and per-environment costs, without a threshold. And Session
// clients that write requests and never read the answers get back-pressure before the server
// holds more than about a megabyte for each of them.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "bench/resident_memory.h"
#include "client_cpp/remote_env.h"
#include "gymrpc/v1/env_service.grpc.pb.h"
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

// Writes Reset requests on `streams` Session streams, each until its writes stall (no write
// completes for half a second: back-pressure) or `max_writes`, never reading an answer.
void WriteWithoutReading(v1::EnvService::Stub& stub, const std::string& handle, int streams,
                         int max_writes) {
  struct Stream {
    grpc::ClientContext context;
    grpc::CompletionQueue queue;
    std::unique_ptr<grpc::ClientAsyncReaderWriter<v1::SessionRequest, v1::SessionResponse>> rw;
  };
  std::vector<std::unique_ptr<Stream>> open;
  for (int i = 0; i < streams; ++i) {
    auto stream = std::make_unique<Stream>();
    void* tag = nullptr;
    bool ok = false;
    stream->rw = stub.AsyncSession(&stream->context, &stream->queue, &stream->queue);
    ASSERT_TRUE(stream->queue.Next(&tag, &ok) && ok);
    v1::SessionRequest request;
    request.mutable_reset()->set_handle(handle);
    int writes = 0;
    for (; writes < max_writes; ++writes) {
      stream->rw->Write(request, &stream->rw);
      const auto deadline = std::chrono::system_clock::now() + std::chrono::milliseconds(500);
      if (stream->queue.AsyncNext(&tag, &ok, deadline) != grpc::CompletionQueue::GOT_EVENT) break;
      ASSERT_TRUE(ok);
      request.mutable_reset()->clear_handle();
    }
    EXPECT_LT(writes, max_writes) << "stream " << i << " never stalled";
    open.push_back(std::move(stream));
  }
  // The streams end with the test: cancelled, their queues drained.
  for (std::unique_ptr<Stream>& stream : open) {
    stream->context.TryCancel();
    stream->queue.Shutdown();
    void* tag = nullptr;
    bool ok = false;
    while (stream->queue.Next(&tag, &ok)) {
    }
  }
}

TEST(ServerMemoryTest, ClientsThatNeverReadTheirAnswersGetBackPressureNotTheServersMemory) {
  constexpr int kStreams = 8;
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server = testing::ServerProcess::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  auto channel = grpc::CreateChannel((*server)->target(), grpc::InsecureChannelCredentials());
  absl::StatusOr<std::unique_ptr<RemoteEnv>> env = RemoteEnv::Make(channel, "CartPole-v1");
  ASSERT_TRUE(env.ok()) << env.status();
  absl::StatusOr<int64_t> before_kib = bench::ResidentKib((*server)->pid());
  ASSERT_TRUE(before_kib.ok()) << before_kib.status();
  auto stub = v1::EnvService::NewStub(channel);
  // A server whose receive windows grow with its clients (gRPC's BDP probing) took about a
  // million of these 2-byte requests per stream, and 40 MB, before the writes stalled.
  WriteWithoutReading(*stub, (*env)->handle(), kStreams, /*max_writes=*/1'000'000);
  absl::StatusOr<int64_t> after_kib = bench::ResidentKib((*server)->pid());
  ASSERT_TRUE(after_kib.ok()) << after_kib.status();
  EXPECT_LE(*after_kib - *before_kib, kStreams * 2048)
      << "the server grew from " << *before_kib << " KiB to " << *after_kib << " KiB";
  EXPECT_EQ((*server)->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::client
