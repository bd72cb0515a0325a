#include "rl/train/training_setup.h"

#include <filesystem>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "client_cpp/multi_server_vector_env.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "common/status_macros.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/make_agent.h"
#include "rl/train/frame_stack_observation.h"
#include "rl/train/loop.h"
#include "rl/train/vector_loop.h"

namespace gymrpc::train {

absl::StatusOr<std::unique_ptr<client::Env>> MakeTrainingEnv(
    const std::shared_ptr<grpc::Channel>& channel, const TrainingSettings& settings) {
  ASSIGN_OR_RETURN(std::unique_ptr<client::Env> env,
                   client::RemoteEnv::Make(channel, settings.env_id, settings.env_kwargs,
                                           settings.make_options));
  if (settings.frame_stack == 1) return env;
  return FrameStackObservation::Make(std::move(env), settings.frame_stack);
}

absl::StatusOr<EnvPair> MakeEnvPair(const std::shared_ptr<grpc::Channel>& channel,
                                    const TrainingSettings& settings) {
  EnvPair pair;
  ASSIGN_OR_RETURN(pair.train, MakeTrainingEnv(channel, settings));
  ASSIGN_OR_RETURN(pair.eval, MakeTrainingEnv(channel, settings));
  return pair;
}

absl::StatusOr<std::unique_ptr<client::VectorEnv>> MakeTrainingVectorEnv(
    std::vector<std::shared_ptr<grpc::Channel>> channels, const TrainingSettings& settings) {
  const client::VectorMakeOptions options = {
      .max_episode_steps = settings.make_options.max_episode_steps,
      .autoreset_mode = AutoresetMode::kSameStep,
      .reconnect = settings.make_options.reconnect};
  std::unique_ptr<client::VectorEnv> envs;
  if (channels.size() == 1) {
    ASSIGN_OR_RETURN(envs,
                     client::RemoteVectorEnv::Make(channels[0], settings.env_id, settings.num_envs,
                                                   settings.env_kwargs, options));
  } else {
    ASSIGN_OR_RETURN(
        envs, client::MultiServerVectorEnv::Make(std::move(channels), settings.env_id,
                                                 settings.num_envs, settings.env_kwargs, options));
  }
  if (settings.frame_stack == 1) return envs;
  return VectorFrameStackObservation::Make(std::move(envs), settings.frame_stack);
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
  if (settings.num_envs == 0) return Train(*envs.train, *envs.eval, *agent, settings.loop);
  ASSIGN_OR_RETURN(std::unique_ptr<client::VectorEnv> copies,
                   MakeTrainingVectorEnv({channel}, settings));
  return TrainVector(*copies, *envs.eval, *agent, settings.loop);
}

}  // namespace gymrpc::train
