// The vector training loop: Train's counterpart for N copies of an environment at once
// (client_cpp/vector_env.h). Each VectorStep carries one action per copy, so a round trip to
// the server moves N environment steps; the agent sees each copy's step as one Experience, in
// copy order. Budgets count environment steps (N per vector step) and finished episodes;
// evaluations, the kept best policy, logs and the final evaluation are Train's
// (LoopOptions, loop_options.h), on a single evaluation environment, and so are reconnects,
// checkpoints and resuming: copies that were lost (VectorEnv::Reconnect) drop every episode in
// flight, and the new copies are reset with seed + steps done + i.
//
// The copies must autoreset in SAME_STEP mode: a copy whose episode ends returns the reset
// observation, and the transition's own next observation comes from info["final_obs"], so a
// truncated episode still bootstraps from where it was cut (NEXT_STEP would need one wasted
// step per episode and DISABLED a reset call). Agents that learn only from the Experience they
// are shown (Agent::LearnsFromInterleavedSteps: Q-learning, DQN with 1-step targets, DDPG, TD3,
// SAC) qualify; SARSA and n-step DQN, which learn from consecutive steps of one episode, do not.
#ifndef GYMRPC_RL_TRAIN_VECTOR_LOOP_H_
#define GYMRPC_RL_TRAIN_VECTOR_LOOP_H_

#include "absl/status/statusor.h"
#include "client_cpp/env.h"
#include "client_cpp/vector_env.h"
#include "rl/agents/agent.h"
#include "rl/train/loop_options.h"
#include "rl/train/training_result.h"

namespace gymrpc::train {

// Trains `agent` on `envs` (copy i of the first reset seeded with options.seed + i);
// InvalidArgument for copies not in SAME_STEP mode or an agent that cannot learn from
// interleaved steps.
absl::StatusOr<TrainingResult> TrainVector(client::VectorEnv& envs, client::Env& eval_env,
                                           agents::Agent& agent, const LoopOptions& options);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_VECTOR_LOOP_H_
