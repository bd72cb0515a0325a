// SharedServerTest: a test fixture whose tests share one real gymrpc-server (started once per
// suite on 127.0.0.1, port 0) and one channel to it; the server must exit 0 on SIGTERM.
#ifndef GYMRPC_TESTS_INTEGRATION_SHARED_SERVER_TEST_H_
#define GYMRPC_TESTS_INTEGRATION_SHARED_SERVER_TEST_H_

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "client_cpp/remote_env.h"
#include "tests/integration/server_process.h"

namespace gymrpc::testing {

class SharedServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    absl::StatusOr<std::unique_ptr<ServerProcess>> server = ServerProcess::Start();
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server).release();
    channel_ = new std::shared_ptr<grpc::Channel>(
        grpc::CreateChannel(server_->target(), grpc::InsecureChannelCredentials()));
  }
  static void TearDownTestSuite() {
    delete channel_;
    channel_ = nullptr;
    if (server_ != nullptr) {
      EXPECT_EQ(server_->Stop(), 0);
    }
    delete server_;
    server_ = nullptr;
  }

  // Makes `id` on the shared server; nullptr (and a test failure) when that fails.
  static std::unique_ptr<client::RemoteEnv> MakeOrDie(const std::string& id,
                                                      const Struct& kwargs = {},
                                                      client::MakeOptions options = {}) {
    absl::StatusOr<std::unique_ptr<client::RemoteEnv>> env =
        client::RemoteEnv::Make(*channel_, id, kwargs, options);
    EXPECT_TRUE(env.ok()) << env.status();
    return env.ok() ? std::move(*env) : nullptr;
  }

  inline static ServerProcess* server_ = nullptr;
  inline static std::shared_ptr<grpc::Channel>* channel_ = nullptr;
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_SHARED_SERVER_TEST_H_
