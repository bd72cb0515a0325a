// --listen's addresses: Unix sockets and TCP addresses, their listening-line names, and the
// entries refused with what is wrong with them.
#include "server/listen_address.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gymrpc::server {
namespace {

using ::testing::HasSubstr;

TEST(ListenAddressTest, ParsesSocketsAndTcpAddresses) {
  absl::StatusOr<std::vector<ListenAddress>> addresses =
      ParseListenAddresses("unix:/run/gymrpc.sock,unix:///tmp/a.sock,0.0.0.0:50052,[::1]:0");
  ASSERT_TRUE(addresses.ok()) << addresses.status();
  ASSERT_EQ(addresses->size(), 4u);
  EXPECT_EQ((*addresses)[0].uri, "unix:/run/gymrpc.sock");
  EXPECT_TRUE((*addresses)[0].unix_socket);
  EXPECT_EQ((*addresses)[1].uri, "unix:/tmp/a.sock");
  EXPECT_EQ((*addresses)[2].uri, "0.0.0.0:50052");
  EXPECT_FALSE((*addresses)[2].unix_socket);
  EXPECT_EQ((*addresses)[3].uri, "[::1]:0");
}

TEST(ListenAddressTest, TheListeningLineNamesTheKernelsPortForPortZero) {
  EXPECT_EQ(ListeningName({.uri = "[::1]:0"}, 41234), "[::1]:41234");
  EXPECT_EQ(ListeningName({.uri = "127.0.0.1:0"}, 5), "127.0.0.1:5");
  EXPECT_EQ(ListeningName({.uri = "unix:/run/g.sock", .unix_socket = true}, 1), "unix:/run/g.sock");
}

TEST(ListenAddressTest, RefusesEntriesItCannotListenOnNamingThem) {
  for (const auto& [list, why] : std::vector<std::pair<std::string, std::string>>{
           {"", "\"\" is empty"},
           {"unix:/a.sock,", "\"\" is empty"},
           {"unix:", "\"unix:\" has no socket path"},
           {"unix://", "\"unix://\" has no socket path"},
           {"localhost", "\"localhost\" has no port"},
           {":80", "\":80\" has no host"},
           {"host:http", "has no port in [0, 65535]"},
           {"host:65536", "has no port in [0, 65535]"},
           {"::1:80", "an IPv6 address without brackets"}}) {
    absl::StatusOr<std::vector<ListenAddress>> parsed = ParseListenAddresses(list);
    ASSERT_FALSE(parsed.ok()) << list;
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument) << list;
    EXPECT_THAT(std::string(parsed.status().message()), HasSubstr(why)) << list;
  }
}

}  // namespace
}  // namespace gymrpc::server
