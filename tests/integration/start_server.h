// StartServerOrFail: ServerProcess::Start for a test. A server that does not start fails the
// test (non-fatally, with the reason) and gives null, which the test then ASSERTs against.
#ifndef GYMRPC_TESTS_INTEGRATION_START_SERVER_H_
#define GYMRPC_TESTS_INTEGRATION_START_SERVER_H_

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "tests/integration/server_process.h"

namespace gymrpc::testing {

inline std::unique_ptr<ServerProcess> StartServerOrFail(std::vector<std::string> flags = {},
                                                        int port = 0) {
  absl::StatusOr<std::unique_ptr<ServerProcess>> server =
      ServerProcess::Start(std::move(flags), port);
  EXPECT_TRUE(server.ok()) << server.status();
  return server.ok() ? *std::move(server) : nullptr;
}

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_START_SERVER_H_
