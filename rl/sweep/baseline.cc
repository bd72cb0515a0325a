#include "rl/sweep/baseline.h"

#include "absl/strings/str_cat.h"
#include "client_cpp/remote_env.h"
#include "common/status_macros.h"
#include "rl/sweep/evaluation_file.h"
#include "rl/train/training_setup.h"

namespace gymrpc::sweep {

namespace {

absl::StatusOr<Baseline> Evaluate(const std::string& name,
                                  const std::shared_ptr<grpc::Channel>& channel,
                                  const train::TrainingSettings& settings) {
  train::TrainingSettings baseline_settings = settings;
  if (name == "pid") baseline_settings.env_kwargs["mode"] = "pid";
  ASSIGN_OR_RETURN(std::unique_ptr<client::Env> env,
                   train::MakeTrainingEnv(channel, baseline_settings));
  ASSIGN_OR_RETURN(
      std::unique_ptr<agents::Agent> agent,
      train::MakeTrainingAgent(settings, env->observation_space(), env->action_space()));
  if (name != "pid") RETURN_IF_ERROR(agent->Load(name));
  Baseline baseline{.name = name, .evaluation = {}, .max_return = 0.0};
  ASSIGN_OR_RETURN(baseline.evaluation, train::Evaluate(*env, *agent, settings.loop.eval_episodes,
                                                        settings.loop.final_eval_seed));
  baseline.max_return = MaxReturn(baseline.evaluation);
  return baseline;
}

}  // namespace

absl::StatusOr<Baseline> EvaluateBaseline(const std::string& name,
                                          const std::shared_ptr<grpc::Channel>& channel,
                                          const train::TrainingSettings& settings) {
  absl::StatusOr<Baseline> baseline = Evaluate(name, channel, settings);
  if (!baseline.ok()) {
    return absl::Status(baseline.status().code(),
                        absl::StrCat("--baseline=", name, ": ", baseline.status().message()));
  }
  return baseline;
}

}  // namespace gymrpc::sweep
