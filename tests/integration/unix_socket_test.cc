// A same-host transport: --listen=unix:PATH beside TCP, the same server and its environments on
// both (unary and streaming), a stale socket file from a killed server replaced, and a socket
// the server cannot create stopping it with a message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "client_cpp/remote_env.h"
#include "gymrpc/v1/env_service.grpc.pb.h"
#include "tests/integration/child_process.h"
#include "tests/integration/server_process.h"
#include "tests/integration/start_server.h"
#include "tests/scratch_dir.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

class UnixSocketTest : public ::testing::Test {
 protected:
  std::string SocketTarget() const { return "unix:" + (scratch_.dir() / "gymrpc.sock").string(); }

  testing::ScratchDir scratch_{"unix_socket_test"};
};

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream file(path);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

// Taxi's start for seed 42 and its first step's reward, played over `target`; -1 on failure.
std::pair<int64_t, double> TaxiStartOn(const std::string& target, bool streaming) {
  absl::StatusOr<std::unique_ptr<RemoteEnv>> env =
      RemoteEnv::Make(target, "Taxi-v3", {}, {.streaming = streaming});
  EXPECT_TRUE(env.ok()) << target << ": " << env.status();
  if (!env.ok()) return {-1, 0};
  absl::StatusOr<ResetResult> reset = (*env)->Reset(42);
  absl::StatusOr<StepResult> step = (*env)->Step(int64_t{1});
  EXPECT_TRUE(reset.ok() && step.ok());
  EXPECT_TRUE((*env)->Close().ok());
  if (!reset.ok() || !step.ok()) return {-1, 0};
  return {reset->observation.AsInt64(0), step->reward};
}

TEST_F(UnixSocketTest, ServesOnTheSocketAndOnTcpAtOnce) {
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--listen=" + SocketTarget()});
  ASSERT_NE(server, nullptr);
  const std::pair<int64_t, double> over_tcp = TaxiStartOn(server->target(), false);
  ASSERT_GE(over_tcp.first, 0);
  for (bool streaming : {false, true}) {
    EXPECT_EQ(TaxiStartOn(SocketTarget(), streaming), over_tcp) << streaming;
    EXPECT_EQ(TaxiStartOn(server->target(), streaming), over_tcp) << streaming;
  }
  // One server behind both: an environment made over the socket resets over TCP.
  absl::StatusOr<std::unique_ptr<RemoteEnv>> made = RemoteEnv::Make(SocketTarget(), "Taxi-v3");
  ASSERT_TRUE(made.ok()) << made.status();
  auto stub = v1::EnvService::NewStub(
      grpc::CreateChannel(server->target(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  v1::ResetRequest request;
  request.set_handle((*made)->handle());
  v1::ResetResponse response;
  EXPECT_TRUE(stub->Reset(&context, request, &response).ok());
}

TEST_F(UnixSocketTest, GymrpcTrainTrainsOverTheSocket) {
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--listen=" + SocketTarget()});
  ASSERT_NE(server, nullptr);
  const std::filesystem::path out = scratch_.dir() / "stdout";
  const std::filesystem::path err = scratch_.dir() / "stderr";
  EXPECT_EQ(testing::RunChild({GYMRPC_TRAIN_PATH, "--server=" + SocketTarget(), "--env=Taxi-v3",
                               "--agent=q_learning", "--episodes=50", "--seed=0"},
                              out, err, std::chrono::seconds(120)),
            0);
  EXPECT_THAT(ReadAll(err), HasSubstr("gymrpc-train: 50 episodes"));
  EXPECT_THAT(ReadAll(out), HasSubstr("eval mean_return="));
}

TEST_F(UnixSocketTest, ASocketLeftByAKilledServerIsReplaced) {
  std::unique_ptr<testing::ServerProcess> first =
      testing::StartServerOrFail({"--listen=" + SocketTarget()});
  ASSERT_NE(first, nullptr);
  first->Kill();
  ASSERT_TRUE(std::filesystem::is_socket(scratch_.dir() / "gymrpc.sock"));
  std::unique_ptr<testing::ServerProcess> second =
      testing::StartServerOrFail({"--listen=" + SocketTarget()});
  ASSERT_NE(second, nullptr);
  EXPECT_GE(TaxiStartOn(SocketTarget(), /*streaming=*/false).first, 0);
}

TEST_F(UnixSocketTest, ASocketInAMissingDirectoryStopsTheServerWithAMessage) {
  const std::string missing = "unix:" + (scratch_.dir() / "no" / "such" / "gymrpc.sock").string();
  const std::filesystem::path out = scratch_.dir() / "stdout";
  const std::filesystem::path err = scratch_.dir() / "stderr";
  const int exit_code = testing::RunChild({GYMRPC_SERVER_PATH, "--port=0", "--listen=" + missing},
                                          out, err, std::chrono::seconds(30));
  EXPECT_EQ(exit_code, 1);
  const std::string printed = ReadAll(err);
  EXPECT_THAT(printed, HasSubstr("cannot listen on"));
  EXPECT_THAT(printed, HasSubstr(missing));
}

TEST_F(UnixSocketTest, ABadListenFlagStopsTheServerNamingTheEntry) {
  for (const auto& [flag, why] : std::vector<std::pair<std::string, std::string>>{
           {"--listen=unix:", "\"unix:\" has no socket path"},
           {"--listen=localhost", "\"localhost\" has no port"},
           {"--listen=127.0.0.1:70000", "has no port in [0, 65535]"},
           {"--listen=::1:5000", "an IPv6 address without brackets"},
           {"--listen=" + SocketTarget() + ",", "\"\" is empty"}}) {
    const std::filesystem::path out = scratch_.dir() / "stdout";
    const std::filesystem::path err = scratch_.dir() / "stderr";
    EXPECT_EQ(testing::RunChild({GYMRPC_SERVER_PATH, "--port=0", flag}, out, err,
                                std::chrono::seconds(30)),
              1)
        << flag;
    EXPECT_THAT(ReadAll(err), HasSubstr(why)) << flag;
  }
}

TEST_F(UnixSocketTest, SeveralListenersServeAtOnce) {
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--listen=127.0.0.1:0," + SocketTarget()});
  ASSERT_NE(server, nullptr);
  EXPECT_EQ(TaxiStartOn(SocketTarget(), /*streaming=*/true),
            TaxiStartOn(server->target(), /*streaming=*/true));
}

}  // namespace
}  // namespace gymrpc::client
