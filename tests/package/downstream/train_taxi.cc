// A downstream trainer: tabular Q-learning on Taxi-v3 for a few hundred episodes on the server
// named by its first argument, through the installed RL library (gymrpc::train), with its logs,
// policies, checkpoints and TensorBoard events in the directory of its second; reads the events
// back (gymrpc::tensorboard and its generated event.pb.h) and prints what it trained.
#include <filesystem>
#include <iostream>

#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "rl/agents/q_learning.h"
#include "rl/tensorboard/event_reader.h"
#include "rl/train/loop.h"

namespace {

constexpr int kEpisodes = 300;
constexpr int kEvalEpisodes = 20;

// The episodes whose return the TensorBoard event files under `dir` hold; -1 when one cannot be
// read.
int LoggedEpisodes(const std::filesystem::path& dir) {
  int episodes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    auto events = gymrpc::tensorboard::ReadEventFile(entry.path().string());
    if (!events.ok()) {
      std::cerr << events.status() << "\n";
      return -1;
    }
    for (const gymrpc::tensorboard::Event& event : *events) {
      for (const auto& value : event.summary().value()) {
        if (value.tag() == "train/episode_return") ++episodes;
      }
    }
  }
  return episodes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: train_taxi HOST:PORT OUT_DIR\n";
    return 2;
  }
  const auto channel = gymrpc::client::MakeChannel(argv[1]);
  auto env = gymrpc::client::RemoteEnv::Make(channel, "Taxi-v3");
  auto eval_env = gymrpc::client::RemoteEnv::Make(channel, "Taxi-v3");
  if (!env.ok() || !eval_env.ok()) {
    std::cerr << (env.ok() ? eval_env.status() : env.status()) << "\n";
    return 1;
  }
  // Taxi's settings from rl/agents/tuned_hyperparameters.h, with epsilon down to its floor
  // within this short budget.
  gymrpc::agents::TabularConfig config;
  config.learning_rate.initial = 0.5;
  config.discount = 0.95;
  config.exploration.epsilon.kind = gymrpc::agents::ScheduleKind::kLinear;
  config.exploration.epsilon.floor = 0.1;
  config.exploration.epsilon.decay_duration = kEpisodes;
  auto agent = gymrpc::agents::QLearningAgent::Make((*env)->observation_space(),
                                                    (*env)->action_space(), config, /*seed=*/0);
  if (!agent.ok()) {
    std::cerr << agent.status() << "\n";
    return 1;
  }
  auto result = gymrpc::train::Train(**env, **eval_env, **agent,
                                     {.max_episodes = kEpisodes,
                                      .eval_every_episodes = 100,
                                      .eval_episodes = kEvalEpisodes,
                                      .out_dir = argv[2],
                                      .checkpoint_every_steps = 10'000,
                                      .tensorboard = true});
  if (!result.ok()) {
    std::cerr << "training failed: " << result.status() << "\n";
    return 1;
  }
  const int logged = LoggedEpisodes(std::filesystem::path(argv[2]) / "tensorboard");
  std::cout << "trained " << result->episodes << " episodes, " << result->steps
            << " steps; greedy mean return " << result->final_evaluation.mean_return << " over "
            << result->final_evaluation.returns.size() << " episodes; " << logged
            << " episode returns in TensorBoard\n";
  return result->episodes == kEpisodes && logged == kEpisodes &&
                 result->final_evaluation.returns.size() == size_t{kEvalEpisodes}
             ? 0
             : 1;
}
