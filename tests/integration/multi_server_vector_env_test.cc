// MultiServerVectorEnv against two real servers: its copies are split between them, and copy i
// gives exactly what copy i of one vector environment on one server gives, so spreading a run
// changes nothing in it; a masked reset, bad actions and a server that dies are handled as
// documented; gymrpc-train spreads --num_envs over a --server list.
#include "client_cpp/multi_server_vector_env.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <vector>

#include "client_cpp/channel.h"
#include "client_cpp/remote_vector_env.h"
#include "common/rng.h"
#include "tests/integration/child_process.h"
#include "tests/integration/server_process.h"
#include "tests/integration/start_server.h"
#include "tests/log_files.h"
#include "tests/scratch_dir.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

Tensor RandomActions(int n, Rng& rng) {
  std::vector<int64_t> actions;
  for (int i = 0; i < n; ++i) actions.push_back(static_cast<int64_t>(rng.Integers(0, 2)));
  return Tensor::Vector(actions);
}

class MultiServerVectorEnvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (auto* server : {&first_, &second_}) {
      *server = testing::StartServerOrFail();
      ASSERT_NE(*server, nullptr);
    }
  }
  std::vector<std::shared_ptr<grpc::Channel>> Channels() const {
    return {MakeChannel(first_->target()), MakeChannel(second_->target())};
  }

  std::unique_ptr<testing::ServerProcess> first_;
  std::unique_ptr<testing::ServerProcess> second_;
};

TEST_F(MultiServerVectorEnvTest, SpreadCopiesGiveWhatOneServersCopiesGive) {
  constexpr int kCopies = 5;
  absl::StatusOr<std::unique_ptr<MultiServerVectorEnv>> spread = MultiServerVectorEnv::Make(
      Channels(), "CartPole-v1", kCopies, {}, {.autoreset_mode = AutoresetMode::kSameStep});
  ASSERT_TRUE(spread.ok()) << spread.status();
  ASSERT_EQ((*spread)->num_servers(), 2);
  EXPECT_EQ((*spread)->part(0).num_envs(), 3);  // The first server takes the odd copy.
  EXPECT_EQ((*spread)->part(1).num_envs(), 2);
  EXPECT_EQ((*spread)->first_copy(1), 3);
  EXPECT_EQ((*spread)->num_envs(), kCopies);
  absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> single =
      RemoteVectorEnv::Make(MakeChannel(first_->target()), "CartPole-v1", kCopies, {},
                            {.autoreset_mode = AutoresetMode::kSameStep});
  ASSERT_TRUE(single.ok()) << single.status();

  absl::StatusOr<VectorResetResult> spread_reset = (*spread)->Reset(7);
  absl::StatusOr<VectorResetResult> single_reset = (*single)->Reset(7);
  ASSERT_TRUE(spread_reset.ok()) << spread_reset.status();
  ASSERT_TRUE(single_reset.ok()) << single_reset.status();
  EXPECT_EQ(spread_reset->observations, single_reset->observations);
  EXPECT_EQ(spread_reset->infos.size(), static_cast<size_t>(kCopies));

  Rng rng(3);
  int episode_ends = 0;
  for (int t = 0; t < 300; ++t) {
    const Tensor actions = RandomActions(kCopies, rng);
    absl::StatusOr<VectorStepResult> a = (*spread)->Step(actions);
    absl::StatusOr<VectorStepResult> b = (*single)->Step(actions);
    ASSERT_TRUE(a.ok()) << a.status();
    ASSERT_TRUE(b.ok()) << b.status();
    ASSERT_EQ(a->observations, b->observations) << "step " << t;
    ASSERT_EQ(a->rewards, b->rewards);
    ASSERT_EQ(a->terminated, b->terminated);
    ASSERT_EQ(a->truncated, b->truncated);
    ASSERT_EQ(a->infos.size(), b->infos.size());
    for (bool ended : a->terminated) episode_ends += ended;
  }
  EXPECT_GT(episode_ends, 10);  // Random play ends CartPole episodes: autoresets were compared.
  EXPECT_TRUE((*spread)->Close().ok());
}

TEST_F(MultiServerVectorEnvTest, AMaskedResetAsksOnlyTheServersItResets) {
  absl::StatusOr<std::unique_ptr<MultiServerVectorEnv>> spread = MultiServerVectorEnv::Make(
      Channels(), "Taxi-v3", 4, {}, {.autoreset_mode = AutoresetMode::kDisabled});
  ASSERT_TRUE(spread.ok()) << spread.status();
  absl::StatusOr<VectorResetResult> reset = (*spread)->Reset(11);
  ASSERT_TRUE(reset.ok()) << reset.status();
  // Only copy 3 (on the second server) is reset, with seed 20 + 3; copies 0-2 keep theirs.
  absl::StatusOr<VectorResetResult> masked = (*spread)->Reset(20, {}, {false, false, false, true});
  ASSERT_TRUE(masked.ok()) << masked.status();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(masked->observations.AsInt64(i), reset->observations.AsInt64(i)) << i;
  }
  absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> reference =
      RemoteVectorEnv::Make(MakeChannel(first_->target()), "Taxi-v3", 4);
  ASSERT_TRUE(reference.ok());
  EXPECT_EQ(masked->observations.AsInt64(3), (*reference)->Reset(20)->observations.AsInt64(3));
  EXPECT_EQ((*spread)->Reset(1, {}, {true}).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(MultiServerVectorEnvTest, MistakesAndALostServerAreNamed) {
  EXPECT_EQ(MultiServerVectorEnv::Make({}, "Taxi-v3", 2).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MultiServerVectorEnv::Make(Channels(), "Taxi-v3", 1).status().code(),
            absl::StatusCode::kInvalidArgument);
  absl::StatusOr<std::unique_ptr<MultiServerVectorEnv>> unknown =
      MultiServerVectorEnv::Make(Channels(), "NoSuchEnv-v0", 2);
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(unknown.status().message()), HasSubstr("server 0"));

  absl::StatusOr<std::unique_ptr<MultiServerVectorEnv>> spread =
      MultiServerVectorEnv::Make(Channels(), "Taxi-v3", 4);
  ASSERT_TRUE(spread.ok()) << spread.status();
  ASSERT_TRUE((*spread)->Reset(0).ok());
  EXPECT_EQ((*spread)->Step(Tensor::Vector(std::vector<int64_t>{0, 1, 2})).status().code(),
            absl::StatusCode::kInvalidArgument);
  ASSERT_EQ(second_->Stop(), 0);
  absl::StatusOr<VectorStepResult> step =
      (*spread)->Step(Tensor::Vector(std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(step.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(step.status().message()), HasSubstr("server 1"));
}

// Runs gymrpc-train to the end, its stderr to `stderr_path`; its exit code.
int Train(const std::vector<std::string>& flags, const std::string& stderr_path) {
  std::vector<std::string> args = {GYMRPC_TRAIN_PATH};
  args.insert(args.end(), flags.begin(), flags.end());
  const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const pid_t pid = testing::SpawnChild(args, /*stdout_fd=*/-1, err);
  if (err >= 0) close(err);
  int status = 0;
  if (pid <= 0 || waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(MultiServerVectorEnvTest, GymrpcTrainSpreadsItsCopiesOverTheServerList) {
  const testing::ScratchDir scratch("gymrpc_multi_server_test");
  const std::vector<std::string> run = {"--env=CartPole-v1", "--agent=dqn",
                                        "--steps=600",       "--num_envs=4",
                                        "--progress=off",    "--out=" + scratch.Path("run")};
  std::vector<std::string> both = run;
  both.push_back("--server=" + first_->target() + "," + second_->target());
  EXPECT_EQ(Train(both, scratch.Path("both.err")), 0)
      << testing::ReadFile(scratch.Path("both.err"));
  // A second server that has room for one environment only: the trainer asks it for two
  // copies (4 over 2 servers), and the refusal names it.
  std::unique_ptr<testing::ServerProcess> small = testing::StartServerOrFail({"--max_envs=1"});
  ASSERT_NE(small, nullptr);
  std::vector<std::string> crowded = run;
  crowded.push_back("--server=" + first_->target() + "," + small->target());
  EXPECT_EQ(Train(crowded, scratch.Path("crowded.err")), 1);
  const std::string refusal = testing::ReadFile(scratch.Path("crowded.err"));
  EXPECT_THAT(refusal, HasSubstr("server 1"));
  EXPECT_THAT(refusal, HasSubstr("RESOURCE_EXHAUSTED"));
}

}  // namespace
}  // namespace gymrpc::client
