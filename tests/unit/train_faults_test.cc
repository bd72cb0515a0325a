// The training loops through faults, against local doubles: an environment that is lost mid-run
// is made again and the run still spends its whole budget, with the episode in flight dropped;
// an interrupted evaluation starts over; reconnects are bounded; and a run resumed from its
// checkpoint goes on with the checkpoint's agent, counts and log rows.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "absl/strings/str_split.h"
#include "rl/train/checkpoint.h"
#include "rl/train/loop.h"
#include "rl/train/vector_loop.h"
#include "tests/log_files.h"
#include "tests/scratch_dir.h"
#include "tests/unit/test_envs.h"
#include "tests/unit/train_doubles.h"

namespace gymrpc::train {
namespace {

using testing::Corridor;
using testing::FadingAgent;
using ::testing::HasSubstr;

// A Corridor that is lost at its `lose_at`-th step (counted over its whole life): that step
// and every call after it fail with `failure` until Reconnect makes it again (when it
// `comes_back`), after which it needs a Reset. With `lost_again`, every step after a reconnect
// is lost too.
class LosableCorridor final : public Corridor {
 public:
  LosableCorridor(int length, int limit, int64_t lose_at, absl::Status failure)
      : Corridor(length, limit), lose_at_(lose_at), failure_(std::move(failure)) {}

  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override {
    if (lost_) return failure_;
    needs_reset_ = false;
    return Corridor::Reset(seed, options);
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    if (lost_) return failure_;
    if (needs_reset_) return absl::FailedPreconditionError("step before reset");
    if (++steps_ == lose_at_ || (lost_again && reconnects > 0)) {
      lost_ = true;
      return failure_;
    }
    return Corridor::Step(action);
  }
  absl::Status Reconnect() override {
    ++reconnects;
    if (!comes_back) return absl::DeadlineExceededError("the server did not answer within 1 s");
    lost_ = false;
    needs_reset_ = true;
    return absl::OkStatus();
  }

  bool comes_back = true;
  bool lost_again = false;
  int reconnects = 0;

 private:
  int64_t lose_at_;
  absl::Status failure_;
  int64_t steps_ = 0;
  bool lost_ = false;
  bool needs_reset_ = false;
};

TEST(TrainFaultsTest, ALostEnvironmentIsMadeAgainAndTheRunSpendsItsWholeBudget) {
  const testing::ScratchDir scratch("gymrpc_train_faults_test");
  LosableCorridor env(100, 1000, /*lose_at=*/15, absl::UnavailableError("the server went away"));
  Corridor eval_env(3, 5);
  FadingAgent agent(1000);
  std::vector<std::string> reconnect_log;
  absl::StatusOr<TrainingResult> result =
      Train(env, eval_env, agent,
            {.max_steps = 40,
             .seed = 3,
             .eval_episodes = 1,
             .out_dir = scratch.dir().string(),
             .on_reconnect = [&](const absl::Status& failure) {
               reconnect_log.push_back(std::string(failure.message()));
             }});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->steps, 40);
  EXPECT_EQ(result->reconnects, 1);
  EXPECT_EQ(env.reconnects, 1);
  EXPECT_EQ(reconnect_log, std::vector<std::string>{"the server went away"});
  // 14 steps before the loss and 26 after it; the lost step itself was never shown.
  EXPECT_EQ(agent.experiences.size(), 40u);
  // The first episode was dropped: only the second, cut by the budget, is logged.
  EXPECT_EQ(result->episodes, 1);
  const std::vector<std::string> rows = testing::DataRows(scratch.Path("episodes.csv"));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(testing::CsvField(rows[0], 0), "1");
  EXPECT_EQ(testing::CsvField(rows[0], 1), "40");
  EXPECT_EQ(testing::CsvField(rows[0], 2), "26");
  // The environment made again starts a stream of its own, seeded seed + steps done.
  EXPECT_EQ(env.seeds, (std::vector<std::optional<uint64_t>>{3, 3 + 14}));
}

TEST(TrainFaultsTest, AnEvaluationCutByALostEnvironmentStartsOver) {
  const testing::ScratchDir scratch("gymrpc_train_faults_test");
  Corridor env(4, 10);
  // The first evaluation episode (from cell 0, three steps) is lost at its second step.
  LosableCorridor eval_env(4, 10, /*lose_at=*/2, absl::NotFoundError("no environment has handle"));
  FadingAgent agent(1000);
  absl::StatusOr<TrainingResult> result = Train(env, eval_env, agent,
                                                {.max_episodes = 2,
                                                 .eval_every_episodes = 1,
                                                 .eval_episodes = 2,
                                                 .out_dir = scratch.dir().string()});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->reconnects, 1);
  EXPECT_EQ(eval_env.seeds.front(), std::optional<uint64_t>(1'000'000));
  EXPECT_EQ(std::vector(eval_env.seeds.begin() + 1, eval_env.seeds.begin() + 3),
            (std::vector<std::optional<uint64_t>>{1'000'000, 1'000'001}));
  // Two whole evaluations logged, each of both episodes.
  const std::vector<std::string> rows = testing::DataRows(scratch.Path("eval.csv"));
  ASSERT_EQ(rows.size(), 2u);
  for (const std::string& row : rows) EXPECT_EQ(testing::CsvField(row, 2), "1") << row;
  EXPECT_EQ(result->final_evaluation.returns.size(), 2u);
}

TEST(TrainFaultsTest, ReconnectsInARowWithoutATrainingStepAreBounded) {
  for (int bound : {0, 3}) {
    LosableCorridor env(100, 1000, /*lose_at=*/5, absl::UnavailableError("the server went away"));
    env.lost_again = true;
    Corridor eval_env(3, 5);
    FadingAgent agent(1000);
    absl::Status status =
        Train(env, eval_env, agent,
              {.max_steps = 100, .eval_episodes = 1, .max_reconnects_in_a_row = bound})
            .status();
    EXPECT_EQ(status.code(), absl::StatusCode::kUnavailable) << bound;
    EXPECT_EQ(env.reconnects, bound);
    if (bound > 0) {
      EXPECT_THAT(std::string(status.message()), HasSubstr("after 3 reconnects"));
    }
  }
}

TEST(TrainFaultsTest, AFailureThatIsNoLostEnvironmentEndsTheRun) {
  LosableCorridor env(100, 1000, /*lose_at=*/5, absl::InvalidArgumentError("bad action"));
  Corridor eval_env(3, 5);
  FadingAgent agent(1000);
  const absl::Status status =
      Train(env, eval_env, agent, {.max_steps = 100, .eval_episodes = 1}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(env.reconnects, 0);
}

TEST(TrainFaultsTest, AnEnvironmentThatDoesNotComeBackEndsTheRunWithBothReasons) {
  LosableCorridor env(100, 1000, /*lose_at=*/5, absl::UnavailableError("the server went away"));
  env.comes_back = false;
  Corridor eval_env(3, 5);
  FadingAgent agent(1000);
  const absl::Status status =
      Train(env, eval_env, agent, {.max_steps = 100, .eval_episodes = 1}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(std::string(status.message()), HasSubstr("the server went away"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("did not answer within 1 s"));
}

TEST(TrainFaultsTest, AResumedRunGoesOnFromItsCheckpoint) {
  const testing::ScratchDir scratch("gymrpc_train_faults_test");
  const std::string out = scratch.dir().string();
  LoopOptions options = {
      .max_steps = 40, .eval_episodes = 1, .out_dir = out, .checkpoint_every_steps = 15};
  // The first run's agent is skilled for three episodes of three steps, then stays put through
  // episodes of ten. Episode 4 (steps 10 to 19) ends after the checkpoint at step 15, and the
  // run dies at step 22, like a killed process, before its next checkpoint.
  LosableCorridor dying(4, 10, /*lose_at=*/22, absl::InternalError("the process died"));
  Corridor eval_env(4, 10);
  FadingAgent first(3);
  ASSERT_EQ(Train(dying, eval_env, first, options).status().code(), absl::StatusCode::kInternal);
  absl::StatusOr<Checkpoint> checkpoint = ReadCheckpoint(out);
  ASSERT_TRUE(checkpoint.ok()) << checkpoint.status();
  EXPECT_EQ(checkpoint->steps, 15);
  EXPECT_EQ(checkpoint->episodes, 3);
  const std::vector<std::string> before = testing::DataRows(scratch.Path("episodes.csv"));
  ASSERT_EQ(before.size(), 4u);

  // A fresh agent that would be skilled: only the checkpoint's policy makes it stay put.
  Corridor env(4, 10);
  FadingAgent second(1000);
  options.resume = true;
  absl::StatusOr<TrainingResult> result = Train(env, eval_env, second, options);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->resumed_from_step, 15);
  EXPECT_EQ(result->steps, 40);
  EXPECT_EQ(result->episodes, 6);
  EXPECT_EQ(env.seeds.front(), std::optional<uint64_t>(0 + 15));
  // Rows 1 to 3 are the first run's; its row 4, logged after the checkpoint, was replaced.
  const std::vector<std::string> after = testing::DataRows(scratch.Path("episodes.csv"));
  ASSERT_EQ(after.size(), 6u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(after[i], before[i]);
  const std::vector<std::string> lengths = {"10", "10", "5"};
  for (int i = 3; i < 6; ++i) {
    EXPECT_EQ(testing::CsvField(after[i], 0), std::to_string(i + 1)) << after[i];
    EXPECT_EQ(testing::CsvField(after[i], 1), std::to_string(15 + 10 * (i - 2) - (i == 5 ? 5 : 0)));
    EXPECT_EQ(testing::CsvField(after[i], 2), lengths[i - 3]) << after[i];
    EXPECT_EQ(testing::CsvField(after[i], 3), "0") << after[i];
  }
  EXPECT_EQ(ReadCheckpoint(out)->steps, 40);
}

TEST(TrainFaultsTest, ResumingWithoutACheckpointStartsTheRunAndNeedsADirectory) {
  const testing::ScratchDir scratch("gymrpc_train_faults_test");
  Corridor env(4, 10);
  Corridor eval_env(4, 10);
  FadingAgent agent(1000);
  absl::StatusOr<TrainingResult> result = Train(
      env, eval_env, agent,
      {.max_steps = 10, .eval_episodes = 1, .out_dir = scratch.dir().string(), .resume = true});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->resumed_from_step, -1);
  EXPECT_EQ(result->steps, 10);
  EXPECT_EQ(Train(env, eval_env, agent, {.max_steps = 10, .resume = true}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

// Copies that are lost at the vector environment's `lose_at`-th step, and made again (from
// `make`) by Reconnect.
class LosableVectorEnv final : public client::VectorEnv {
 public:
  LosableVectorEnv(std::function<std::unique_ptr<client::VectorEnv>()> make, int lose_at)
      : make_(std::move(make)), env_(make_()), lose_at_(lose_at) {}
  int num_envs() const override { return env_->num_envs(); }
  AutoresetMode autoreset_mode() const override { return env_->autoreset_mode(); }
  const Space& single_observation_space() const override {
    return env_->single_observation_space();
  }
  const Space& single_action_space() const override { return env_->single_action_space(); }
  absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed, const Struct& options,
                                          const std::vector<bool>& mask) override {
    seeds.push_back(seed);
    return env_->Reset(seed, options, mask);
  }
  absl::StatusOr<VectorStepResult> Step(const Tensor& actions) override {
    if (++steps_ == lose_at_) return absl::UnavailableError("the server went away");
    return env_->Step(actions);
  }
  absl::Status Reconnect() override {
    ++reconnects;
    env_ = make_();
    return absl::OkStatus();
  }

  std::vector<std::optional<uint64_t>> seeds;
  int reconnects = 0;

 private:
  std::function<std::unique_ptr<client::VectorEnv>()> make_;
  std::unique_ptr<client::VectorEnv> env_;
  int lose_at_;
  int steps_ = 0;
};

// Always pushes left and counts the episodes it is told ended.
class CountingAgent final : public agents::Agent {
 public:
  Tensor Act(const Tensor&, bool) override { return Tensor::Scalar(int64_t{0}); }
  void Observe(const agents::Experience&) override { ++observed; }
  void EndEpisode() override { ++episodes; }
  absl::Status Save(const std::string&) const override { return absl::OkStatus(); }
  absl::Status Load(const std::string&) override { return absl::OkStatus(); }

  int observed = 0;
  int episodes = 0;
};

TEST(TrainFaultsTest, LostVectorCopiesAreMadeAgainAndTheRunSpendsItsWholeBudget) {
  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  auto make = [&registry]() -> std::unique_ptr<client::VectorEnv> {
    return std::make_unique<testing::InProcessVectorEnv>(*envs::MakeVectorEnv(
        registry, "CartPole-v1", 3, {}, /*max_episode_steps=*/50, AutoresetMode::kSameStep));
  };
  // Lost at the fifth vector step: four steps of all three copies are done.
  LosableVectorEnv copies(make, /*lose_at=*/5);
  testing::InProcessEnv eval_env(*registry.Make("CartPole-v1", {}, "", 50));
  CountingAgent agent;
  absl::StatusOr<TrainingResult> result =
      TrainVector(copies, eval_env, agent, {.max_steps = 60, .seed = 5, .eval_episodes = 1});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->steps, 60);
  EXPECT_EQ(result->reconnects, 1);
  EXPECT_EQ(copies.reconnects, 1);
  EXPECT_EQ(agent.observed, 60);
  EXPECT_EQ(copies.seeds, (std::vector<std::optional<uint64_t>>{5, 5 + 12}));
  // The three episodes in flight were dropped: the agent was told they ended, the run did not
  // count them.
  EXPECT_EQ(agent.episodes, result->episodes + 3);
}

}  // namespace
}  // namespace gymrpc::train
