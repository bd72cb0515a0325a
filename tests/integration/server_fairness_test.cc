// Expensive calls do not hold up cheap ones: while one client makes and closes vector
// environments of 1,000 CartPoles back to back (each a Bullet world to build and free, tens of
// milliseconds of the server's time for a few bytes each way), another client's CartPole steps
// are answered in the meantime, not only between two of its calls. With the expensive calls
// answered inline on the one io thread, at most a step or two could slip in between two calls;
// answered on their own thread, many steps are. This counts steps, never times them;
// bench/'s noisy_neighbour figure measures what a neighbour does to a step's latency.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "client_cpp/remote_env.h"
#include "gymrpc/v1/env_service.grpc.pb.h"
#include "tests/integration/server_process.h"

namespace gymrpc::client {
namespace {

constexpr int kExpensiveCalls = 20;
constexpr int kCopies = 1000;
// Steps answered during each expensive call, on average, at the least: a server that answered
// them on its io thread could answer two at most.
constexpr int kStepsPerCall = 5;

TEST(ServerFairnessTest, StepsAreAnsweredWhileAnotherClientsExpensiveCallsRun) {
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server = testing::ServerProcess::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  auto neighbour_channel =
      grpc::CreateChannel((*server)->target(), grpc::InsecureChannelCredentials());
  auto stub = v1::EnvService::NewStub(neighbour_channel);
  // The stepper, on a channel of its own.
  auto channel = grpc::CreateChannel((*server)->target(), grpc::InsecureChannelCredentials());
  absl::StatusOr<std::unique_ptr<RemoteEnv>> cart_pole = RemoteEnv::Make(channel, "CartPole-v1");
  ASSERT_TRUE(cart_pole.ok()) << cart_pole.status();
  ASSERT_TRUE((*cart_pole)->Reset(0).ok());

  std::atomic<bool> expensive_call_out = false;
  std::atomic<bool> done = false;
  std::atomic<int> calls_answered = 0;
  std::thread neighbour([&] {
    for (int i = 0; i < kExpensiveCalls / 2; ++i) {
      v1::MakeRequest make;
      make.set_env_id("CartPole-v1");
      make.set_num_envs(kCopies);
      v1::MakeResponse made;
      grpc::ClientContext make_context;
      expensive_call_out = true;
      const bool made_ok = stub->Make(&make_context, make, &made).ok();
      expensive_call_out = false;
      if (!made_ok) break;
      ++calls_answered;
      v1::CloseRequest close;
      close.set_handle(made.handle());
      v1::CloseResponse closed;
      grpc::ClientContext close_context;
      expensive_call_out = true;
      const bool closed_ok = stub->Close(&close_context, close, &closed).ok();
      expensive_call_out = false;
      if (!closed_ok) break;
      ++calls_answered;
    }
    done = true;
  });
  int steps_during_calls = 0;
  // The first failed step or reset, if any; the loop stops there, and the neighbour is joined
  // before the test fails.
  absl::Status stepping;
  while (!done && stepping.ok()) {
    const bool during = expensive_call_out;
    absl::StatusOr<StepResult> step = (*cart_pole)->Step(int64_t{0});
    if (!step.ok()) {
      stepping = step.status();
      break;
    }
    // Counted only when an expensive call was out before the step went and still is once the
    // step is answered.
    if (during && expensive_call_out) ++steps_during_calls;
    if (step->terminated || step->truncated) stepping = (*cart_pole)->Reset().status();
  }
  neighbour.join();
  ASSERT_TRUE(stepping.ok()) << stepping;
  ASSERT_EQ(calls_answered, kExpensiveCalls);
  EXPECT_GE(steps_during_calls, kStepsPerCall * kExpensiveCalls);
  EXPECT_EQ((*server)->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::client
