#include "rl/train/training_setup.h"

#include <filesystem>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/make_agent.h"
#include "rl/train/loop.h"

namespace gymrpc::train {

absl::StatusOr<EnvPair> MakeEnvPair(const std::shared_ptr<grpc::Channel>& channel,
                                    const TrainingSettings& settings) {
  EnvPair pair;
  ASSIGN_OR_RETURN(pair.train, client::RemoteEnv::Make(channel, settings.env_id,
                                                       settings.env_kwargs, settings.make_options));
  ASSIGN_OR_RETURN(pair.eval, client::RemoteEnv::Make(channel, settings.env_id, settings.env_kwargs,
                                                      settings.make_options));
  return pair;
}

absl::StatusOr<std::unique_ptr<agents::Agent>> MakeTrainingAgent(
    const TrainingSettings& settings, const Space& observation_space, const Space& action_space,
    std::map<std::string, std::string>* used) {
  agents::Hyperparameters hyperparameters(settings.hyperparameters);
  absl::StatusOr<std::unique_ptr<agents::Agent>> agent = agents::MakeAgent(
      settings.agent, observation_space, action_space, hyperparameters, settings.loop.seed);
  if (used != nullptr) *used = hyperparameters.used();
  return agent;
}

absl::StatusOr<TrainingResult> TrainOnServer(const std::shared_ptr<grpc::Channel>& channel,
                                             const TrainingSettings& settings) {
  ASSIGN_OR_RETURN(EnvPair envs, MakeEnvPair(channel, settings));
  ASSIGN_OR_RETURN(
      std::unique_ptr<agents::Agent> agent,
      MakeTrainingAgent(settings, envs.train->observation_space(), envs.train->action_space()));
  if (!settings.loop.out_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(settings.loop.out_dir, error);
    if (error) {
      return absl::UnavailableError(
          absl::StrCat("cannot create ", settings.loop.out_dir, ": ", error.message()));
    }
  }
  return Train(*envs.train, *envs.eval, *agent, settings.loop);
}

}  // namespace gymrpc::train
