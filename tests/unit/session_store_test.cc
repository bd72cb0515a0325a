#include "server/session_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <thread>

#include "tests/unit/inert_env.h"

namespace gymrpc::server {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

using gymrpc::testing::InertEnv;

TEST(SessionStoreTest, HandlesAreUniqueAndOpaque) {
  SessionStore store({.max_sessions = 100});
  std::set<std::string> handles;
  for (int i = 0; i < 100; ++i) {
    absl::StatusOr<std::string> handle = store.Add("Inert-v0", std::make_unique<InertEnv>());
    ASSERT_TRUE(handle.ok()) << handle.status();
    EXPECT_THAT(*handle, MatchesRegex("[0-9a-f]{32}"));
    handles.insert(*handle);
  }
  EXPECT_EQ(handles.size(), 100u);
  EXPECT_EQ(store.size(), 100u);
}

TEST(SessionStoreTest, TheLimitIsResourceExhaustedAndFreedByRemove) {
  SessionStore store({.max_sessions = 2});
  const std::string a = *store.Add("Inert-v0", std::make_unique<InertEnv>());
  ASSERT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>()).ok());
  absl::StatusOr<std::string> third = store.Add("Inert-v0", std::make_unique<InertEnv>());
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(third.status().message()), HasSubstr("maximum of 2"));
  ASSERT_TRUE(store.Remove(a).ok());
  EXPECT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>()).ok());
}

TEST(SessionStoreTest, EachOwnerHasItsOwnLimitWithinTheTotal) {
  SessionStore store({.max_sessions = 5, .max_sessions_per_owner = 2});
  const std::string a1 = *store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 1");
  ASSERT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 1").ok());
  absl::StatusOr<std::string> third =
      store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 1");
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(third.status().message()), HasSubstr("--max_envs_per_client"));
  // Another owner is not held back by the first one's.
  EXPECT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 2").ok());
  ASSERT_TRUE(store.Remove(a1, "token 1").ok());
  EXPECT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 1").ok());
  EXPECT_EQ(store.size(), 3u);
}

TEST(SessionStoreTest, EnvironmentsCountWhatTheyCostAgainstTheByteBudgets) {
  SessionStore store({.max_bytes = 1000, .max_bytes_per_owner = 600});
  const std::string a = *store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 1", 400);
  EXPECT_EQ(store.held_bytes(), 400);
  // The owner's budget, then the server's, each naming its flag and adding nothing.
  absl::StatusOr<std::string> over_mine =
      store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 1", 300);
  EXPECT_EQ(over_mine.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(over_mine.status().message()), HasSubstr("--max_env_bytes_per_client"));
  EXPECT_TRUE(store.CheckRoom("token 1", 1, 200).ok());
  ASSERT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 2", 500).ok());
  const absl::Status over_all = store.CheckRoom("token 3", 1, 200);
  EXPECT_EQ(over_all.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(over_all.message()), HasSubstr("(--max_env_bytes)"));
  EXPECT_EQ(store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 3", 200).status().code(),
            absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(store.size(), 2u);
  EXPECT_EQ(store.held_bytes(), 900);
  // Closing gives the bytes back.
  ASSERT_TRUE(store.Remove(a, "token 1").ok());
  EXPECT_EQ(store.held_bytes(), 500);
  EXPECT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 3", 500).ok());
}

TEST(SessionStoreTest, ReapingGivesTheBytesBack) {
  auto now = std::make_shared<SessionStore::Clock::time_point>();
  SessionStore store(
      {.max_bytes = 100, .idle_timeout = std::chrono::hours(1), .now = [now] { return *now; }});
  ASSERT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>(), "", 100).ok());
  EXPECT_FALSE(store.CheckRoom("", 1, 1).ok());
  *now += std::chrono::hours(2);
  EXPECT_EQ(store.CloseIdle(), 1u);
  EXPECT_EQ(store.held_bytes(), 0);
  EXPECT_TRUE(store.Add("Inert-v0", std::make_unique<InertEnv>(), "", 100).ok());
}

TEST(SessionStoreTest, UnknownEmptyAndClosedHandlesAreTold) {
  SessionStore store({});
  EXPECT_EQ(store.Get("").status().code(), absl::StatusCode::kInvalidArgument);
  absl::StatusOr<std::shared_ptr<Session>> unknown = store.Get("deadbeef");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(unknown.status().message()), HasSubstr("no environment has handle"));
  const std::string handle = *store.Add("Inert-v0", std::make_unique<InertEnv>());
  ASSERT_TRUE(store.Get(handle).ok());
  ASSERT_TRUE(store.Remove(handle).ok());
  absl::StatusOr<std::shared_ptr<Session>> closed = store.Get(handle);
  EXPECT_EQ(closed.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(closed.status().message()), HasSubstr("is closed"));
  EXPECT_EQ(store.Remove(handle).code(), absl::StatusCode::kNotFound);
  // A huge handle is not echoed whole.
  const std::string huge(100000, 'x');
  EXPECT_LT(store.Get(huge).status().message().size(), 200u);
}

TEST(SessionStoreTest, OnlyTheOwnerUsesOrClosesASession) {
  SessionStore store({});
  const std::string handle = *store.Add("Inert-v0", std::make_unique<InertEnv>(), "token 1");
  for (const std::string& other : {std::string("token 2"), std::string()}) {
    absl::StatusOr<std::shared_ptr<Session>> denied = store.Get(handle, other);
    EXPECT_EQ(denied.status().code(), absl::StatusCode::kPermissionDenied) << other;
    EXPECT_THAT(std::string(denied.status().message()), HasSubstr("belongs to another client"));
    EXPECT_EQ(store.Remove(handle, other).code(), absl::StatusCode::kPermissionDenied);
  }
  EXPECT_EQ(store.size(), 1u);
  ASSERT_TRUE(store.Get(handle, "token 1").ok());
  EXPECT_TRUE(store.Remove(handle, "token 1").ok());
}

TEST(SessionStoreTest, IdleSessionsCloseAfterTheTimeoutAndNotBefore) {
  auto now = std::make_shared<SessionStore::Clock::time_point>();
  // An hour of timeout: the reaper thread does not fire during the test; CloseIdle is called
  // by hand with the fake clock.
  SessionStore store({.idle_timeout = std::chrono::hours(1), .now = [now] { return *now; }});
  const std::string idle = *store.Add("Inert-v0", std::make_unique<InertEnv>());
  const std::string busy = *store.Add("Inert-v0", std::make_unique<InertEnv>());
  *now += std::chrono::minutes(30);
  ASSERT_TRUE(store.Get(busy).ok());  // Marks `busy` as used at minute 30.
  *now += std::chrono::minutes(30);
  EXPECT_EQ(store.CloseIdle(), 0u);  // Exactly an hour is not more than the timeout.
  *now += std::chrono::minutes(1);
  EXPECT_EQ(store.CloseIdle(), 1u);
  absl::StatusOr<std::shared_ptr<Session>> reaped = store.Get(idle);
  EXPECT_EQ(reaped.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(reaped.status().message()), HasSubstr("without a call"));
  EXPECT_TRUE(store.Get(busy).ok());
}

TEST(SessionStoreTest, TheReaperThreadClosesIdleSessions) {
  SessionStore store({.idle_timeout = std::chrono::milliseconds(20)});
  const std::string handle = *store.Add("Inert-v0", std::make_unique<InertEnv>());
  // Bounded wait: the reaper checks every 10 ms; give it up to 5 s on a loaded machine.
  for (int i = 0; i < 500 && store.size() > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(store.size(), 0u);
  EXPECT_EQ(store.Get(handle).status().code(), absl::StatusCode::kNotFound);
}

TEST(SessionStoreTest, ASessionInUseOutlivesItsRemoval) {
  SessionStore store({});
  const std::string handle = *store.Add("Inert-v0", std::make_unique<InertEnv>());
  std::shared_ptr<Session> session = *store.Get(handle);
  ASSERT_TRUE(store.Remove(handle).ok());
  std::lock_guard lock(session->mu);
  EXPECT_TRUE(session->env->Step(Tensor::Scalar(int64_t{0})).ok());
}

}  // namespace
}  // namespace gymrpc::server
