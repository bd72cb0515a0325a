// gymrpc-train: trains an agent against an environment on a gymrpc-server.
//
//   gymrpc-train --env=Taxi-v3 --agent=q_learning --episodes=5000 --learning_rate=0.5
//                --discount=0.95 --out=runs/taxi
//
// Flags of the tool are below; every other --name=value is a hyperparameter of the agent, by
// the name of its config field (an unknown one is an error that lists the agent's names).
// Evaluates the greedy policy periodically (twenty times a run unless --eval_every or --tuned
// says otherwise; --eval_every=0: never) and keeps the best evaluated one. Writes
// DIR/episodes.csv, DIR/eval.csv, DIR/policy and DIR/best_policy, and ends with the line
// "eval mean_return=<x> std=<y> episodes=<n> (best policy, from step <s>)" for the kept policy,
// "(last policy)" without evaluations. With --load=FILE it only evaluates a saved policy.
//
// A server that goes away mid-run (a restart) costs the episode in flight: the tool waits for
// it (--reconnect_seconds), makes its environments again and trains on. With --out it writes a
// checkpoint every --checkpoint_every steps (DIR/checkpoint, checkpoint.h), and the same
// command with --resume continues a run whose process died from its last checkpoint.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "common/status_macros.h"
#include "rl/train/checkpoint.h"
#include "rl/train/command_line.h"
#include "rl/train/connection_flags.h"
#include "rl/train/evaluation.h"
#include "rl/train/loop.h"
#include "rl/train/tool_main.h"
#include "rl/train/training_settings.h"
#include "rl/train/training_setup.h"
#include "rl/train/vector_loop.h"

namespace gymrpc::train {
namespace {

constexpr char kUsage[] =
    "usage: gymrpc-train --env=ID --agent=NAME (--steps=N | --episodes=N) [flags] "
    "[--<hyperparameter>=VALUE ...]\n"
    "  --server=HOST:PORT      the gymrpc-server (127.0.0.1:50051); a comma-separated list\n"
    "                          spreads the copies of --num_envs over those servers\n"
    "  --auth_token_file=FILE  the token for a server started with --auth_token_file (the\n"
    "                          file's first token)\n"
    "  --tls_ca_file=FILE      speak TLS, trusting the CAs of this PEM file\n"
    "  --tls_cert_file=FILE    with --tls_key_file: this client's certificate (mutual TLS)\n"
    "  --tls_key_file=FILE     the key of --tls_cert_file\n"
    "  --env_kwargs=K=V,...    the environment's kwargs, e.g. mode=residual,slip=[0.8,0.1,0.1,0]\n"
    "  --max_episode_steps=N   overrides the environment's time limit\n"
    "  --frame_stack=K         the agent sees the last K observations, oldest first (Gymnasium's\n"
    "                          FrameStackObservation, padded with the reset observation; 1)\n"
    "  --seed=N                seeds the agent and the training episodes (0)\n"
    "  --eval_every=N          evaluate every N steps (with --steps) or episodes and keep the\n"
    "                          best policy (--steps/20 or --episodes/20, rounded up; 0: none,\n"
    "                          keep the last policy)\n"
    "  --eval_episodes=N       episodes per evaluation (10)\n"
    "  --stop_at_eval_return=X stop once an evaluation's mean return reaches X\n"
    "  --num_envs=N            collect from N copies at once (a vector environment with\n"
    "                          same-step autoreset; not for sarsa)\n"
    "  --tuned=true            start from the README's tuned hyperparameters for this agent and\n"
    "                          environment (rl/agents/tuned_hyperparameters.h) and the results'\n"
    "                          --eval_every, --eval_episodes and --stop_at_eval_return\n"
    "                          (rl/train/tuned_loop_settings.h); given flags override them\n"
    "  --out=DIR               where the CSV logs, policies and checkpoints go (created)\n"
    "  --checkpoint_every=N    with --out: a checkpoint every N steps, after every evaluation\n"
    "                          and at the end (10000; 0: none)\n"
    "  --resume                continue the run in --out from its last checkpoint (counts,\n"
    "                          policy, logs); without one, start it\n"
    "  --tensorboard           with --out: also write TensorBoard event files in DIR/tensorboard\n"
    "                          (`tensorboard --logdir DIR` plots the returns and evaluations)\n"
    "  --reconnect_seconds=N   how long to wait for a server that went away before making the\n"
    "                          environments again (60; 0: end the run at once)\n"
    "  --load=FILE             evaluate this saved policy instead of training\n"
    "  --progress=auto|on|off  the live progress line (auto: when stderr is a terminal)\n";

// The tool's own flags; the rest are the agent's.
FlagNames ToolFlags() {
  FlagNames names;
  names.tool = TrainingFlagNames();
  names.tool.merge(ConnectionFlagNames());
  names.tool.insert({"out", "load", "progress", "resume", "tensorboard"});
  names.switches = {"resume", "tuned", "tensorboard"};
  return names;
}

// Scripts read the fields by position; `policy` says which policy was evaluated.
std::string EvalLine(const Evaluation& evaluation, const std::string& policy) {
  return absl::StrFormat("eval mean_return=%.6g std=%.6g episodes=%d (%s)", evaluation.mean_return,
                         evaluation.std_return, evaluation.returns.size(), policy);
}

std::string KeptPolicy(const TrainingResult& result) {
  if (result.best_eval_step < 0) return "last policy";
  return absl::StrCat("best policy, from step ", result.best_eval_step);
}

absl::Status Run(int argc, char** argv) {
  ASSIGN_OR_RETURN(const CommandLine flags, CommandLine::Parse(argc, argv, ToolFlags()));
  ASSIGN_OR_RETURN(const TrainingSettings settings, TrainingSettingsFromFlags(flags));
  const std::string& env_id = settings.env_id;
  const std::string& agent_name = settings.agent;
  const std::string load = flags.Get("load");
  if (load.empty() && settings.loop.max_steps == 0 && settings.loop.max_episodes == 0) {
    return absl::InvalidArgumentError("give a budget: --steps=N or --episodes=N");
  }
  const std::string progress = flags.Get("progress", "auto");
  if (progress != "auto" && progress != "on" && progress != "off") {
    return absl::InvalidArgumentError("--progress must be auto, on or off");
  }
  ASSIGN_OR_RETURN(const bool resume, flags.GetSwitch("resume"));
  if (resume && !load.empty()) {
    return absl::InvalidArgumentError("--load evaluates a policy; --resume continues a run");
  }
  if (resume && flags.Get("out").empty()) {
    return absl::InvalidArgumentError("--resume needs --out=DIR, the directory of the run");
  }
  ASSIGN_OR_RETURN(const bool tensorboard, flags.GetSwitch("tensorboard"));
  if (tensorboard && flags.Get("out").empty()) {
    return absl::InvalidArgumentError("--tensorboard writes into --out=DIR; set --out");
  }

  ASSIGN_OR_RETURN(const client::ChannelOptions channel_options, ChannelOptionsFromFlags(flags));
  // A list of servers spreads the copies of --num_envs over them; the first also holds the
  // evaluation environment.
  ASSIGN_OR_RETURN(const std::vector<std::string> servers, ServersFromFlags(flags));
  auto channel = client::MakeChannel(servers[0], channel_options);
  ASSIGN_OR_RETURN(EnvPair pair, MakeEnvPair(channel, settings));
  std::unique_ptr<client::Env>& env = pair.train;
  std::unique_ptr<client::Env>& eval_env = pair.eval;

  std::map<std::string, std::string> used;
  ASSIGN_OR_RETURN(
      std::unique_ptr<agents::Agent> agent,
      MakeTrainingAgent(settings, env->observation_space(), env->action_space(), &used));
  std::cerr << "gymrpc-train: " << agent_name << " on " << env_id << " ("
            << env->observation_space().ToString() << " -> " << env->action_space().ToString()
            << "), hyperparameters: ";
  for (const auto& [name, value] : used) std::cerr << name << "=" << value << " ";
  std::cerr << "\n";

  LoopOptions options = settings.loop;
  if (!load.empty()) {
    RETURN_IF_ERROR(agent->Load(load));
    ASSIGN_OR_RETURN(Evaluation evaluation,
                     Evaluate(*eval_env, *agent, options.eval_episodes, options.final_eval_seed));
    std::cout << EvalLine(evaluation, "loaded from " + load) << std::endl;
    return absl::OkStatus();
  }
  options.out_dir = flags.Get("out");
  options.resume = resume;
  options.tensorboard = tensorboard;
  const int64_t reconnect_seconds =
      std::chrono::duration_cast<std::chrono::seconds>(settings.make_options.reconnect.deadline)
          .count();
  options.on_reconnect = [reconnect_seconds](const absl::Status& failure) {
    std::cerr << "gymrpc-train: " << failure << "; making the environment again (waiting up to "
              << reconnect_seconds << " s for the server)\n";
  };
  if (!options.out_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options.out_dir, error);
    if (error) {
      return absl::UnavailableError(
          absl::StrCat("cannot create --out=", options.out_dir, ": ", error.message()));
    }
  }
  options.show_progress = progress == "on" || (progress == "auto" && isatty(STDERR_FILENO));
  if (options.resume) {
    absl::StatusOr<Checkpoint> checkpoint = ReadCheckpoint(options.out_dir);
    if (checkpoint.ok()) {
      std::cerr << "gymrpc-train: resuming " << options.out_dir << " from its checkpoint at step "
                << checkpoint->steps << " (" << checkpoint->episodes << " episodes)\n";
    } else if (checkpoint.status().code() == absl::StatusCode::kNotFound) {
      std::cerr << "gymrpc-train: no checkpoint in " << options.out_dir
                << " yet; starting the run\n";
    } else {
      return checkpoint.status();
    }
  }
  const int num_envs = settings.num_envs;
  TrainingResult result;
  if (servers.size() > 1 && num_envs <= 0) {
    return absl::InvalidArgumentError("a list of servers needs --num_envs, the copies to spread");
  }
  if (num_envs > 0) {
    std::vector<std::shared_ptr<grpc::Channel>> channels = {channel};
    for (size_t i = 1; i < servers.size(); ++i) {
      channels.push_back(client::MakeChannel(servers[i], channel_options));
    }
    // The single environment made above gave the spaces; training collects from the copies.
    ASSIGN_OR_RETURN(std::unique_ptr<client::VectorEnv> envs,
                     MakeTrainingVectorEnv(std::move(channels), settings));
    ASSIGN_OR_RETURN(result, TrainVector(*envs, *eval_env, *agent, options));
  } else {
    ASSIGN_OR_RETURN(result, Train(*env, *eval_env, *agent, options));
  }
  std::cerr << "gymrpc-train: " << result.episodes << " episodes, " << result.steps << " steps";
  if (result.resumed_from_step >= 0)
    std::cerr << " (resumed at step " << result.resumed_from_step << ")";
  if (result.reconnects > 0) std::cerr << "; reconnected " << result.reconnects << " times";
  if (result.best_eval_step >= 0) {
    std::cerr << "; best evaluation " << result.best_eval_mean_return << " at step "
              << result.best_eval_step;
  }
  if (result.stopped_early) std::cerr << "; stopped at the --stop_at_eval_return threshold";
  std::cerr << "\n";
  std::cout << EvalLine(result.final_evaluation, KeptPolicy(result)) << std::endl;
  return absl::OkStatus();
}

}  // namespace
}  // namespace gymrpc::train

int main(int argc, char** argv) {
  return gymrpc::train::ToolMain(argc, argv, "gymrpc-train", gymrpc::train::kUsage,
                                 [](int count, char** arguments) -> absl::StatusOr<int> {
                                   RETURN_IF_ERROR(gymrpc::train::Run(count, arguments));
                                   return 0;
                                 });
}
