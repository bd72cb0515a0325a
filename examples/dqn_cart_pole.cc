// DQN on CartPole-v1, trained over gRPC: a neural agent, with the same loop as q_learning_taxi.
// Start a server first (scripts/run), then:
//   build/examples/dqn_cart_pole [--target=127.0.0.1:50051] [--steps=50000] [--seed=0]
#include <iostream>

#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/train/loop.h"

DEFINE_string(target, "127.0.0.1:50051", "the gymrpc-server to use");
DEFINE_int64(steps, 50000, "training steps");
DEFINE_uint64(seed, 0, "seeds the agent and the episodes");

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  // One environment to train on, one to evaluate on, so evaluating never cuts a training
  // episode short.
  auto env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "CartPole-v1");
  auto eval_env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "CartPole-v1");
  if (!env.ok() || !eval_env.ok()) {
    std::cerr << "cannot make CartPole-v1 on " << FLAGS_target << ": "
              << (env.ok() ? eval_env.status() : env.status()) << "\n";
    return 1;
  }

  // Stable-Baselines3 zoo's tuned CartPole-v1 settings, with a 64-64 network (dqn.h lists the
  // rest): random actions for the first 1,000 steps fill the replay buffer, then bursts of 128
  // updates every 256 steps, a target network copied every 10 steps, and epsilon down to 0.04
  // over 8,000 steps.
  // The values live in rl/agents/tuned_hyperparameters.h, with the results they reach.
  auto tuned = gymrpc::agents::TunedHyperparameters("dqn", "CartPole-v1");
  if (!tuned.ok()) {
    std::cerr << tuned.status() << "\n";
    return 1;
  }
  gymrpc::agents::Hyperparameters hyperparameters(*tuned);
  auto agent = gymrpc::agents::MakeAgent("dqn", (*env)->observation_space(), (*env)->action_space(),
                                         hyperparameters, FLAGS_seed);
  if (!agent.ok()) {
    std::cerr << agent.status() << "\n";
    return 1;
  }

  // DQN can forget what it learned, so the loop keeps the best of the greedy policies it
  // evaluates (10 seeded episodes every 2,500 steps), and reports that one.
  auto result = gymrpc::train::Train(**env, **eval_env, **agent,
                                     {.max_steps = FLAGS_steps,
                                      .seed = FLAGS_seed,
                                      .eval_every_steps = 2500,
                                      .eval_episodes = 10,
                                      .show_progress = true});
  if (!result.ok()) {
    std::cerr << "training failed: " << result.status() << "\n";
    return 1;
  }
  if (result->best_eval_step >= 0) {
    std::cout << "kept the policy of step " << result->best_eval_step << " (greedy mean return "
              << result->best_eval_mean_return << " on the evaluation episodes)\n";
  }
  std::cout << "trained " << result->episodes << " episodes (" << result->steps
            << " steps); greedy mean return " << result->final_evaluation.mean_return << " over "
            << result->final_evaluation.returns.size() << " fresh episodes\n";
  return 0;
}
