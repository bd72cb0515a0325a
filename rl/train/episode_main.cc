// gymrpc-episode: plays one episode of a saved policy (or of the environment's own controller)
// on a gymrpc-server and writes what happened, step by step, as a CSV (episode_trace.h) for
// scripts/plot_episode.py to draw.
//
//   gymrpc-episode --env=Elevator-v0 --agent=ddpg --policy=runs/elevator/best_policy
//                  --seed=3000000 --out=ddpg.csv
//   gymrpc-episode --env=Elevator-v0 --policy=pid --seed=3000000 --out=pid.csv
//
// It takes gymrpc-train's flags for the environment and the agent, so the command that trained
// a policy, with --policy=DIR/best_policy (or DIR/policy) for its budget flags, plays it: the
// same --env_kwargs, --frame_stack and hyperparameters (--tuned included) that shaped the
// agent's networks.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "common/status_macros.h"
#include "rl/train/command_line.h"
#include "rl/train/connection_flags.h"
#include "rl/train/episode_trace.h"
#include "rl/train/frame_stack_observation.h"
#include "rl/train/tool_main.h"
#include "rl/train/training_settings.h"
#include "rl/train/training_setup.h"

namespace gymrpc::train {
namespace {

constexpr char kUsage[] =
    "usage: gymrpc-episode --env=ID --policy=(FILE|pid) --out=FILE.csv [flags]\n"
    "  --policy=FILE           a policy gymrpc-train saved (DIR/best_policy, DIR/policy); needs\n"
    "                          --agent and the hyperparameters it was trained with\n"
    "  --policy=pid            the environment's own controller (kwarg mode=pid; the actions,\n"
    "                          which it ignores, are the action space's middle)\n"
    "  --seed=N                the episode's reset seed (0)\n"
    "  --out=FILE              the trace, a CSV with a row per step (the reset first)\n"
    "  --server, --auth_token_file, --tls_*, --env_kwargs, --max_episode_steps,\n"
    "  --frame_stack, --agent, --tuned and hyperparameters: as gymrpc-train's\n";

FlagNames ToolFlags() {
  FlagNames names;
  names.tool = TrainingFlagNames();
  names.tool.merge(ConnectionFlagNames());
  names.tool.insert({"policy", "out"});
  names.switches = {"tuned"};
  return names;
}

// What the controller of mode=pid is sent: an action it ignores, inside the action space.
Tensor MiddleAction(const Space& space) {
  if (space.kind() == Space::Kind::kDiscrete) return Tensor::Scalar(space.start() + space.n() / 2);
  std::vector<double> values;
  for (size_t i = 0; i < space.low().size(); ++i) {
    values.push_back(std::isfinite(space.low()[i]) && std::isfinite(space.high()[i])
                         ? (space.low()[i] + space.high()[i]) / 2
                         : 0.0);
  }
  std::vector<float> single(values.begin(), values.end());
  return Tensor(DType::kFloat32, space.shape(), std::move(single));
}

absl::Status Run(int argc, char** argv) {
  ASSIGN_OR_RETURN(const CommandLine flags, CommandLine::Parse(argc, argv, ToolFlags()));
  const std::string policy = flags.Get("policy");
  const std::string out = flags.Get("out");
  if (policy.empty() || out.empty()) {
    return absl::InvalidArgumentError("--policy and --out are required");
  }
  const bool pid = policy == "pid";
  ASSIGN_OR_RETURN(TrainingSettings settings,
                   TrainingSettingsFromFlags(flags, /*needs_agent=*/!pid));
  if (pid) settings.env_kwargs["mode"] = "pid";
  ASSIGN_OR_RETURN(const client::ChannelOptions channel_options, ChannelOptionsFromFlags(flags));
  ASSIGN_OR_RETURN(const std::vector<std::string> servers, ServersFromFlags(flags));
  auto channel = client::MakeChannel(servers[0], channel_options);

  ASSIGN_OR_RETURN(std::unique_ptr<client::Env> remote,
                   client::RemoteEnv::Make(channel, settings.env_id, settings.env_kwargs,
                                           settings.make_options));
  auto recorder_owned = std::make_unique<TraceRecorder>(std::move(remote));
  TraceRecorder& recorder = *recorder_owned;
  std::unique_ptr<client::Env> env = std::move(recorder_owned);
  if (settings.frame_stack > 1) {
    ASSIGN_OR_RETURN(env, FrameStackObservation::Make(std::move(env), settings.frame_stack));
  }
  std::unique_ptr<agents::Agent> agent;
  if (!pid) {
    ASSIGN_OR_RETURN(agent,
                     MakeTrainingAgent(settings, env->observation_space(), env->action_space()));
    RETURN_IF_ERROR(agent->Load(policy));
  }

  ASSIGN_OR_RETURN(ResetResult reset, env->Reset(settings.loop.seed, {}));
  Tensor observation = std::move(reset.observation);
  double total = 0.0;
  int64_t steps = 0;
  while (true) {
    const Tensor action =
        pid ? MiddleAction(env->action_space()) : agent->Act(observation, /*explore=*/false);
    ASSIGN_OR_RETURN(StepResult step, env->Step(action));
    total += step.reward;
    ++steps;
    observation = std::move(step.observation);
    if (step.terminated || step.truncated) break;
  }
  RETURN_IF_ERROR(WriteTraceCsv(recorder.trace(), out));
  RETURN_IF_ERROR(env->Close());
  std::cout << absl::StrFormat("episode return=%.6g steps=%d trace=%s", total, steps, out)
            << std::endl;
  return absl::OkStatus();
}

}  // namespace
}  // namespace gymrpc::train

int main(int argc, char** argv) {
  return gymrpc::train::ToolMain(argc, argv, "gymrpc-episode", gymrpc::train::kUsage,
                                 [](int count, char** arguments) -> absl::StatusOr<int> {
                                   RETURN_IF_ERROR(gymrpc::train::Run(count, arguments));
                                   return 0;
                                 });
}
