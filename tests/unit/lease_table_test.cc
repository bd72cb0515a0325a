#include "server/lease_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "tests/unit/inert_env.h"

namespace gymrpc::server {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

using gymrpc::testing::InertEnv;

std::string AddEnv(SessionStore& store, const std::string& owner = "") {
  absl::StatusOr<std::string> handle = store.Add("Inert-v0", std::make_unique<InertEnv>(), owner);
  EXPECT_TRUE(handle.ok()) << handle.status();
  return *handle;
}

TEST(LeaseTableTest, EndingALeaseClosesItsEnvironmentsAndOnlyThose) {
  SessionStore store({.max_sessions = 10});
  LeaseTable leases(store, 10);
  const std::string lease = *leases.Open("");
  EXPECT_THAT(lease, MatchesRegex("[0-9a-f]{32}"));
  const std::string leased_a = AddEnv(store);
  const std::string leased_b = AddEnv(store);
  const std::string unleased = AddEnv(store);
  ASSERT_TRUE(leases.Bind(lease, "", leased_a).ok());
  ASSERT_TRUE(leases.Bind(lease, "", leased_b).ok());

  EXPECT_EQ(leases.End(lease), 2u);
  EXPECT_EQ(store.Get(leased_a).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store.Get(leased_b).status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(store.Get(unleased).ok());
  EXPECT_EQ(leases.size(), 0u);
  // An ended lease ends nothing more, and binds nothing.
  EXPECT_EQ(leases.End(lease), 0u);
  const absl::Status late = leases.Bind(lease, "", unleased);
  EXPECT_EQ(late.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(late.message()), HasSubstr("the lease ended"));
}

TEST(LeaseTableTest, EnvironmentsClosedMeanwhileAreNotCounted) {
  SessionStore store({.max_sessions = 10});
  LeaseTable leases(store, 10);
  const std::string lease = *leases.Open("");
  const std::string closed = AddEnv(store);
  const std::string unbound = AddEnv(store);
  const std::string open = AddEnv(store);
  for (const std::string& handle : {closed, unbound, open}) {
    ASSERT_TRUE(leases.Bind(lease, "", handle).ok());
  }
  // Closed by the store alone (the idle timeout), and closed by its client (Close unbinds).
  ASSERT_TRUE(store.Remove(closed).ok());
  ASSERT_TRUE(store.Remove(unbound).ok());
  leases.Unbind(unbound);
  EXPECT_EQ(leases.End(lease), 1u);
  EXPECT_EQ(store.size(), 0u);
}

TEST(LeaseTableTest, ALeaseIsItsOwnersAndUnknownIdsAreNotFound) {
  SessionStore store({.max_sessions = 10});
  LeaseTable leases(store, 10);
  const std::string alices = *leases.Open("alice");
  EXPECT_TRUE(leases.Check(alices, "alice").ok());
  const absl::Status bobs = leases.Check(alices, "bob");
  EXPECT_EQ(bobs.code(), absl::StatusCode::kPermissionDenied);
  EXPECT_THAT(std::string(bobs.message()), HasSubstr("belongs to another client"));
  const std::string handle = AddEnv(store, "bob");
  EXPECT_EQ(leases.Bind(alices, "bob", handle).code(), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(leases.Check("no such lease", "alice").code(), absl::StatusCode::kNotFound);
  // Alice's lease ending leaves Bob's environment alone.
  EXPECT_EQ(leases.End(alices), 0u);
  EXPECT_TRUE(store.Get(handle, "bob").ok());
}

TEST(LeaseTableTest, AtMostMaxLeasesAreOpen) {
  SessionStore store({.max_sessions = 2});
  LeaseTable leases(store, 2);
  const std::string first = *leases.Open("");
  ASSERT_TRUE(leases.Open("").ok());
  absl::StatusOr<std::string> third = leases.Open("");
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(third.status().message()), HasSubstr("maximum of 2 leases"));
  leases.End(first);
  EXPECT_TRUE(leases.Open("").ok());
}

}  // namespace
}  // namespace gymrpc::server
