// A client process killed mid-training: its environments are reaped after the idle timeout,
// never before, and another client's environment goes on untouched. The killed client is the
// real gymrpc-train, killed with SIGKILL, so it closes nothing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "client_cpp/remote_env.h"
#include "tests/integration/child_process.h"
#include "tests/integration/server_process.h"
#include "tests/scratch_dir.h"

namespace gymrpc::client {
namespace {

// Starts gymrpc-train on `target` with a budget it will not finish, logging to `out`; its pid,
// or -1.
pid_t StartTrainer(const std::string& target, const std::string& out) {
  const std::vector<std::string> args = {
      GYMRPC_TRAIN_PATH,   "--server=" + target, "--env=CartPole-v1", "--agent=dqn",
      "--steps=100000000", "--progress=off",     "--out=" + out};
  return testing::SpawnChild(args);
}

TEST(ClientFaultsTest, AKilledClientsEnvironmentsAreReapedAndNoOneElsesAre) {
  // Three places: ours, and the trainer's two (training and evaluation).
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server =
      testing::ServerProcess::Start({"--max_envs=3", "--idle_timeout_seconds=2"});
  ASSERT_TRUE(server.ok()) << server.status();
  auto channel = grpc::CreateChannel((*server)->target(), grpc::InsecureChannelCredentials());
  std::unique_ptr<RemoteEnv> ours = *RemoteEnv::Make(channel, "Taxi-v3");
  ASSERT_TRUE(ours->Reset(5).ok());
  std::vector<int64_t> observed;  // our episode, stepped through everything below

  const testing::ScratchDir scratch("gymrpc_client_faults_test");
  const std::string out = scratch.Path("trainer");
  const pid_t trainer = StartTrainer((*server)->target(), out);
  ASSERT_GT(trainer, 0);
  // The trainer makes both environments before training; its first finished episode shows it
  // trains.
  bool training = false;
  for (int attempt = 0; attempt < 400 && !training; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::ifstream episodes(out + "/episodes.csv");
    std::string header, first_episode;
    training = std::getline(episodes, header) && std::getline(episodes, first_episode);
  }
  ASSERT_TRUE(training) << "the trainer never logged an episode";
  EXPECT_EQ(RemoteEnv::Make(channel, "Taxi-v3").status().code(),
            absl::StatusCode::kResourceExhausted);
  ASSERT_EQ(kill(trainer, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(trainer, &status, 0), trainer);

  // Our environment stays in use (a step every 250 ms keeps it from idling) while the trainer's
  // two idle out. Its evaluation environment has been idle since it was made and may go first;
  // its training environment was stepped until the kill, so room for both comes 2 s after the
  // kill at the soonest (less the few milliseconds between its last step and the kill).
  const auto killed = std::chrono::steady_clock::now();
  int room = 0;
  double waited_seconds = 0;
  while (room < 2 && waited_seconds < 10) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    absl::StatusOr<StepResult> step = ours->Step(int64_t{1});
    ASSERT_TRUE(step.ok()) << step.status();
    observed.push_back(step->observation.AsInt64(0));
    absl::StatusOr<std::unique_ptr<RemoteEnv>> first = RemoteEnv::Make(channel, "Taxi-v3");
    absl::StatusOr<std::unique_ptr<RemoteEnv>> second = RemoteEnv::Make(channel, "Taxi-v3");
    waited_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
    room = first.ok() + second.ok();
  }
  EXPECT_EQ(room, 2) << "the killed trainer's environments were never reaped";
  EXPECT_GE(waited_seconds, 1.9) << "its training environment was reaped before the timeout";

  // Ours went on as if nothing had happened: the same episode as an untouched Taxi.
  std::unique_ptr<RemoteEnv> reference = *RemoteEnv::Make(channel, "Taxi-v3");
  ASSERT_TRUE(reference->Reset(5).ok());
  for (int64_t expected_observation : observed) {
    absl::StatusOr<StepResult> step = reference->Step(int64_t{1});
    ASSERT_TRUE(step.ok()) << step.status();
    EXPECT_EQ(step->observation.AsInt64(0), expected_observation);
  }
  EXPECT_EQ((*server)->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::client
