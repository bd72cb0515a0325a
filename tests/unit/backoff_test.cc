// BackoffPolicy and Backoff: the waits grow by the multiplier up to the cap, jitter spreads
// them within its bounds, and a policy that cannot be followed is refused by name.
#include "client_cpp/backoff.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace gymrpc::client {
namespace {

using std::chrono::milliseconds;

TEST(BackoffTest, WaitsGrowByTheMultiplierUpToTheCap) {
  Backoff backoff({.initial_backoff = milliseconds(100),
                   .multiplier = 2.0,
                   .max_backoff = milliseconds(1'000),
                   .jitter = 0.0});
  std::vector<int64_t> waits;
  for (int i = 0; i < 7; ++i) waits.push_back(backoff.NextDelay().count());
  EXPECT_EQ(waits, (std::vector<int64_t>{100, 200, 400, 800, 1'000, 1'000, 1'000}));
}

TEST(BackoffTest, TheDefaultsStartAtAQuarterSecondAndStopAtFive) {
  BackoffPolicy policy;
  policy.jitter = 0.0;
  Backoff backoff(policy);
  EXPECT_EQ(backoff.NextDelay(), milliseconds(250));
  EXPECT_EQ(backoff.NextDelay(), milliseconds(400));
  for (int i = 0; i < 20; ++i) backoff.NextDelay();
  EXPECT_EQ(backoff.NextDelay(), milliseconds(5'000));
  EXPECT_EQ(BackoffPolicy().deadline, milliseconds(60'000));
}

TEST(BackoffTest, JitterSpreadsEachWaitWithinItsBounds) {
  const BackoffPolicy policy = {.initial_backoff = milliseconds(1'000),
                                .multiplier = 1.0,
                                .max_backoff = milliseconds(1'000),
                                .jitter = 0.2};
  std::set<int64_t> seen;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    Backoff backoff(policy, seed);
    for (int i = 0; i < 10; ++i) {
      const int64_t wait = backoff.NextDelay().count();
      EXPECT_GE(wait, 800);
      EXPECT_LE(wait, 1'200);
      seen.insert(wait);
    }
  }
  // Clients of one restarted server do not all come back at the same instant.
  EXPECT_GT(seen.size(), 50u);
}

TEST(BackoffTest, APolicyThatCannotBeFollowedIsRefusedByName) {
  EXPECT_TRUE(ValidateBackoffPolicy({}).ok());
  const std::vector<std::pair<BackoffPolicy, std::string>> bad = {
      {{.initial_backoff = milliseconds(0)}, "initial_backoff"},
      {{.multiplier = 0.5}, "multiplier"},
      {{.initial_backoff = milliseconds(500), .max_backoff = milliseconds(100)}, "max_backoff"},
      {{.jitter = 1.0}, "jitter"},
      {{.deadline = milliseconds(-1)}, "deadline"},
  };
  for (const auto& [policy, field] : bad) {
    const absl::Status status = ValidateBackoffPolicy(policy);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << field;
    EXPECT_THAT(std::string(status.message()), ::testing::HasSubstr(field));
  }
}

}  // namespace
}  // namespace gymrpc::client
