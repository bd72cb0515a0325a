// DDPG on Pendulum-v1, trained over gRPC: continuous actions (a torque in [-2, 2]), with the
// same loop as q_learning_taxi. Start a server first (scripts/run), then:
//   build/examples/ddpg_pendulum [--target=127.0.0.1:50051] [--steps=20000] [--seed=0]
#include <iostream>

#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/train/loop.h"

DEFINE_string(target, "127.0.0.1:50051", "the gymrpc-server to use");
DEFINE_int64(steps, 20000, "training steps");
DEFINE_uint64(seed, 0, "seeds the agent and the episodes");

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  // One environment to train on, one to evaluate on, so evaluating never cuts a training
  // episode short.
  auto env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "Pendulum-v1");
  auto eval_env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "Pendulum-v1");
  if (!env.ok() || !eval_env.ok()) {
    std::cerr << "cannot make Pendulum-v1 on " << FLAGS_target << ": "
              << (env.ok() ? eval_env.status() : env.status()) << "\n";
    return 1;
  }

  // 64-64 actor and critic (ddpg.h lists the other settings). Pendulum pays a reward every
  // step, so a discount of 0.98 (a horizon of about 50 steps, a quarter of an episode) is
  // enough; Gaussian noise of 0.1 (of half the torque range) explores around the actor once
  // 1,000 random steps have filled the replay buffer.
  // The values live in rl/agents/tuned_hyperparameters.h, with the results they reach.
  auto tuned = gymrpc::agents::TunedHyperparameters("ddpg", "Pendulum-v1");
  if (!tuned.ok()) {
    std::cerr << tuned.status() << "\n";
    return 1;
  }
  gymrpc::agents::Hyperparameters hyperparameters(*tuned);
  auto agent = gymrpc::agents::MakeAgent("ddpg", (*env)->observation_space(),
                                         (*env)->action_space(), hyperparameters, FLAGS_seed);
  if (!agent.ok()) {
    std::cerr << agent.status() << "\n";
    return 1;
  }

  // Evaluate the greedy (noise-free) actor on 10 seeded episodes every 2,000 steps, keeping the
  // best; the final figure is that policy on fresh seeds.
  auto result = gymrpc::train::Train(**env, **eval_env, **agent,
                                     {.max_steps = FLAGS_steps,
                                      .seed = FLAGS_seed,
                                      .eval_every_steps = 2000,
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
