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

#include "absl/status/statusor.h"
#include "client_cpp/remote_env.h"
#include "common/space.h"
#include "rl/agents/agent.h"
#include "rl/train/training_result.h"
#include "rl/train/training_settings.h"

namespace gymrpc::train {

struct EnvPair {
  std::unique_ptr<client::RemoteEnv> train;
  std::unique_ptr<client::RemoteEnv> eval;
};

// Both environments on the server behind `channel`; Make's errors.
absl::StatusOr<EnvPair> MakeEnvPair(const std::shared_ptr<grpc::Channel>& channel,
                                    const TrainingSettings& settings);

// settings.agent for these spaces with settings.hyperparameters, seeded with settings.loop.seed;
// MakeAgent's errors. `used`, when given, receives every hyperparameter the agent read with the
// value it took, also when making the agent failed.
absl::StatusOr<std::unique_ptr<agents::Agent>> MakeTrainingAgent(
    const TrainingSettings& settings, const Space& observation_space, const Space& action_space,
    std::map<std::string, std::string>* used = nullptr);

// One whole run on one environment of the server behind `channel`: makes the environments and
// the agent, creates settings.loop.out_dir (when set) and trains (Train); the first error.
absl::StatusOr<TrainingResult> TrainOnServer(const std::shared_ptr<grpc::Channel>& channel,
                                             const TrainingSettings& settings);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_TRAINING_SETUP_H_
