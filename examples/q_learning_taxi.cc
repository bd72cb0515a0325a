// Tabular Q-learning on Taxi-v3, trained over gRPC: the experiment of the article *Model-free RL:
// an overview*, in C++. Start a server first (scripts/run), then:
//   build/examples/q_learning_taxi [--target=127.0.0.1:50051] [--episodes=2000] [--seed=0]
#include <iostream>

#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/train/loop.h"

DEFINE_string(target, "127.0.0.1:50051", "the gymrpc-server to use");
DEFINE_int64(episodes, 2000, "training episodes");
DEFINE_uint64(seed, 0, "seeds the agent and the episodes");

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  // One environment to train on, one to evaluate on, so evaluating never cuts a training
  // episode short.
  auto env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "Taxi-v3");
  auto eval_env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "Taxi-v3");
  if (!env.ok() || !eval_env.ok()) {
    std::cerr << "cannot make Taxi-v3 on " << FLAGS_target << ": "
              << (env.ok() ? eval_env.status() : env.status()) << "\n";
    return 1;
  }

  // The article's settings: learning rate 0.5, discount 0.95, epsilon decayed linearly from 1
  // (kept above 0.1, so that every action keeps being tried now and then).
  // The values live in rl/agents/tuned_hyperparameters.h, with the results they reach.
  auto tuned = gymrpc::agents::TunedHyperparameters("q_learning", "Taxi-v3");
  if (!tuned.ok()) {
    std::cerr << tuned.status() << "\n";
    return 1;
  }
  gymrpc::agents::Hyperparameters hyperparameters(*tuned);
  auto agent = gymrpc::agents::MakeAgent("q_learning", (*env)->observation_space(),
                                         (*env)->action_space(), hyperparameters, FLAGS_seed);
  if (!agent.ok()) {
    std::cerr << agent.status() << "\n";
    return 1;
  }

  // Train, evaluating the greedy policy on 100 seeded episodes every 250 episodes and keeping
  // the best one.
  auto result = gymrpc::train::Train(**env, **eval_env, **agent,
                                     {.max_episodes = FLAGS_episodes,
                                      .seed = FLAGS_seed,
                                      .eval_every_episodes = 250,
                                      .eval_episodes = 100,
                                      .show_progress = true});
  if (!result.ok()) {
    std::cerr << "training failed: " << result.status() << "\n";
    return 1;
  }
  std::cout << "trained " << result->episodes << " episodes (" << result->steps
            << " steps); greedy mean return " << result->final_evaluation.mean_return << " over "
            << result->final_evaluation.returns.size() << " fresh episodes\n";
  return 0;
}
