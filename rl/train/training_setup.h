// A training set up from its TrainingSettings on a gymrpc-server: the pair of environments it
// trains on (one to train on, one to evaluate on, so that evaluating never disturbs the training
// episode), the configured agent, and the whole training on one server (TrainOnServer, which
// gymrpc-sweep runs for each of its runs).
#ifndef GYMRPC_RL_TRAIN_TRAINING_SETUP_H_
#define GYMRPC_RL_TRAIN_TRAINING_SETUP_H_

#include <grpcpp/grpcpp.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/env.h"
#include "client_cpp/vector_env.h"
#include "common/space.h"
#include "rl/agents/agent.h"
#include "rl/train/training_result.h"
#include "rl/train/training_settings.h"

namespace gymrpc::train {

struct EnvPair {
  std::unique_ptr<client::Env> train;
  std::unique_ptr<client::Env> eval;
};

// settings.env_id with settings.env_kwargs on the server behind `channel`, stacking
// settings.frame_stack frames; Make's errors.
absl::StatusOr<std::unique_ptr<client::Env>> MakeTrainingEnv(
    const std::shared_ptr<grpc::Channel>& channel, const TrainingSettings& settings);

// Two such environments: one to train on, one to evaluate on.
absl::StatusOr<EnvPair> MakeEnvPair(const std::shared_ptr<grpc::Channel>& channel,
                                    const TrainingSettings& settings);

// The copies the vector loop collects from: settings.num_envs copies of settings.env_id,
// autoresetting in SAME_STEP mode, on the server behind the one channel (RemoteVectorEnv) or
// spread over several (MultiServerVectorEnv), each stacking settings.frame_stack frames; Make's
// errors.
absl::StatusOr<std::unique_ptr<client::VectorEnv>> MakeTrainingVectorEnv(
    std::vector<std::shared_ptr<grpc::Channel>> channels, const TrainingSettings& settings);

// settings.agent for these spaces with settings.hyperparameters, seeded with settings.loop.seed;
// MakeAgent's errors. `used`, when given, receives every hyperparameter the agent read with the
// value it took, also when making the agent failed.
absl::StatusOr<std::unique_ptr<agents::Agent>> MakeTrainingAgent(
    const TrainingSettings& settings, const Space& observation_space, const Space& action_space,
    std::map<std::string, std::string>* used = nullptr);

// One whole run on the server behind `channel`: makes the environments and the agent, creates
// settings.loop.out_dir (when set) and trains (Train, or TrainVector on settings.num_envs
// copies); the first error.
absl::StatusOr<TrainingResult> TrainOnServer(const std::shared_ptr<grpc::Channel>& channel,
                                             const TrainingSettings& settings);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_TRAINING_SETUP_H_
