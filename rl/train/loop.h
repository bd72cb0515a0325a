// The training loop: drives any agent against any environment (client_cpp/env.h) for a budget
// of steps or episodes, logs every episode, evaluates the greedy policy on separately seeded
// episodes as it goes, keeps the best policy it saw (as Stable-Baselines3's EvalCallback does,
// and as *Reinforcement Learning for Control of Mechatronic Systems* (master's thesis, Università
// Politecnica delle Marche, with Siemens Digital Industries Software), section 3.1.3, evaluates
// "the best policy found during the process") and evaluates that one at the end. It survives its
// server restarting (the environments are made again and training goes on with the agent in memory)
// and its own process dying (checkpoints, from which a new process resumes the run).
#ifndef GYMRPC_RL_TRAIN_LOOP_H_
#define GYMRPC_RL_TRAIN_LOOP_H_

#include "absl/status/statusor.h"
#include "client_cpp/env.h"
#include "rl/agents/agent.h"
#include "rl/train/loop_options.h"
#include "rl/train/training_result.h"

namespace gymrpc::train {

// Trains `agent` on `env`; evaluations run on `eval_env` (a second environment of the same
// kind, so that evaluating never disturbs the training episode in progress).
absl::StatusOr<TrainingResult> Train(client::Env& env, client::Env& eval_env, agents::Agent& agent,
                                     const LoopOptions& options);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_LOOP_H_
