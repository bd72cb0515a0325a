// DDPG on the elevator, trained over gRPC as a residual agent: the environment's own PID drives
// the motor and the agent learns a correction on top of it (residual reinforcement learning, the
// PID-plus-agent setting of *Reinforcement Learning for Control of Mechatronic Systems* (master's
// thesis, Università Politecnica delle Marche, with Siemens Digital Industries Software),
// section 3.1.1), then both are compared on the same seeded episodes. Start a server first
// (scripts/run), then:
//   build/examples/ddpg_elevator [--target=127.0.0.1:50051] [--steps=21000] [--seed=0]
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/train/evaluation.h"
#include "rl/train/loop.h"

DEFINE_string(target, "127.0.0.1:50051", "the gymrpc-server to use");
DEFINE_int64(steps, 21000, "training steps (700 per 70 s episode)");
DEFINE_uint64(seed, 0, "seeds the agent and the episodes");
DEFINE_int32(compare_episodes, 10, "seeded episodes on which the agent and the PID are compared");

namespace {

// Drives `agent` greedily on `env` and prints the mean |position - setpoint| (observations 1
// and 0) and the return.
bool Report(const char* name, gymrpc::client::Env& env, gymrpc::agents::Agent& agent) {
  double error_sum = 0.0;
  int64_t steps = 0;
  auto evaluation = gymrpc::train::Evaluate(
      env, agent, FLAGS_compare_episodes, /*first_seed=*/3'000'000,
      [&](int, const gymrpc::StepResult& step) {
        error_sum += std::abs(step.observation.AsDouble(1) - step.observation.AsDouble(0));
        ++steps;
      });
  if (!evaluation.ok()) {
    std::cerr << "evaluation failed: " << evaluation.status() << "\n";
    return false;
  }
  std::cout << name << ": mean |position - setpoint| " << 1000.0 * error_sum / steps
            << " mm, mean return " << evaluation->mean_return << " over "
            << evaluation->returns.size() << " episodes\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  // Residual mode adds the action to the PID's torque. The PID already holds the car within
  // millimetres, so the correction is limited to +-5 N m (of the motor's 50): with the full
  // range an untrained actor's corrections would swamp the command.
  const gymrpc::Struct residual = {{"mode", "residual"}, {"action_limit", 5.0}};
  auto env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "Elevator-v0", residual);
  auto eval_env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "Elevator-v0", residual);
  // The same environment driven by the PID alone (it ignores the action), for the comparison.
  auto pid_env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "Elevator-v0",
                                                 {{"mode", "pid"}, {"action_limit", 5.0}});
  for (const auto* made : {&env, &eval_env, &pid_env}) {
    if (!made->ok()) {
      std::cerr << "cannot make Elevator-v0 on " << FLAGS_target << ": " << made->status() << "\n";
      return 1;
    }
  }

  // The observation mixes metres of shaft (0 to 12), constant torque limits (+-50) and a gear
  // ratio (20) with velocities near 1; observation_scaling=bounds maps each bounded element
  // onto [-1, 1] (constants to 0) so that none of them dominates the networks' inputs.
  // The values live in rl/agents/tuned_hyperparameters.h, with the results they reach.
  auto tuned = gymrpc::agents::TunedHyperparameters("ddpg", "Elevator-v0");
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

  // Evaluate every 3 episodes on 5 seeded ones and keep the best policy.
  auto result = gymrpc::train::Train(**env, **eval_env, **agent,
                                     {.max_steps = FLAGS_steps,
                                      .seed = FLAGS_seed,
                                      .eval_every_steps = 2100,
                                      .eval_episodes = 5,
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
  return Report("pid + ddpg", **eval_env, **agent) && Report("pid alone", **pid_env, **agent) ? 0
                                                                                              : 1;
}
