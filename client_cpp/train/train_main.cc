// gymrpc-train: trains an agent against an environment on a gymrpc-server.
//
//   gymrpc-train --env=Taxi-v3 --agent=q_learning --episodes=5000 --learning_rate=0.5
//                --discount=0.95 --out=runs/taxi
//
// Flags of the tool are below; every other --name=value is a hyperparameter of the agent, by
// the name of its config field (an unknown one is an error that lists the agent's names).
// Writes DIR/episodes.csv, DIR/eval.csv, DIR/policy and DIR/best_policy, and ends with the
// line "eval mean_return=<x> std=<y> episodes=<n>" for the kept policy. With --load=FILE it
// only evaluates a saved policy.
//
// A server that goes away mid-run (a restart) costs the episode in flight: the tool waits for
// it (--reconnect_seconds), makes its environments again and trains on. With --out it writes a
// checkpoint every --checkpoint_every steps (DIR/checkpoint, checkpoint.h), and the same
// command with --resume continues a run whose process died from its last checkpoint.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client_cpp/agents/make_agent.h"
#include "client_cpp/agents/tuned_hyperparameters.h"
#include "client_cpp/channel.h"
#include "client_cpp/multi_server_vector_env.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "client_cpp/train/checkpoint.h"
#include "client_cpp/train/kwargs_flag.h"
#include "client_cpp/train/loop.h"
#include "client_cpp/train/vector_loop.h"
#include "common/status_macros.h"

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
    "  --seed=N                seeds the agent and the training episodes (0)\n"
    "  --eval_every=N          evaluate every N steps (with --steps) or episodes (0: at the end)\n"
    "  --eval_episodes=N       episodes per evaluation (10)\n"
    "  --stop_at_eval_return=X stop once an evaluation's mean return reaches X\n"
    "  --num_envs=N            collect from N copies at once (a vector environment with\n"
    "                          same-step autoreset; not for sarsa)\n"
    "  --tuned=true            start from the README's tuned hyperparameters for this agent and\n"
    "                          environment (client_cpp/agents/tuned_hyperparameters.h); given\n"
    "                          hyperparameter flags override them\n"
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
const std::set<std::string>& ToolFlags() {
  static const auto* flags = new std::set<std::string>{"server",
                                                       "env",
                                                       "env_kwargs",
                                                       "max_episode_steps",
                                                       "agent",
                                                       "seed",
                                                       "steps",
                                                       "episodes",
                                                       "eval_every",
                                                       "eval_episodes",
                                                       "out",
                                                       "load",
                                                       "progress",
                                                       "stop_at_eval_return",
                                                       "tuned",
                                                       "num_envs",
                                                       "auth_token_file",
                                                       "tls_ca_file",
                                                       "tls_cert_file",
                                                       "tls_key_file",
                                                       "checkpoint_every",
                                                       "resume",
                                                       "reconnect_seconds",
                                                       "tensorboard"};
  return *flags;
}

// Tool flags that may be given bare: --resume means --resume=true.
bool IsSwitch(const std::string& name) {
  return name == "resume" || name == "tuned" || name == "tensorboard";
}

struct Flags {
  std::map<std::string, std::string> tool;
  std::map<std::string, std::string> agent;
};

absl::StatusOr<Flags> ParseFlags(int argc, char** argv) {
  Flags flags;
  for (int i = 1; i < argc; ++i) {
    absl::string_view arg = argv[i];
    if (!absl::ConsumePrefix(&arg, "--")) {
      return absl::InvalidArgumentError(absl::StrCat("'", argv[i], "' is not --name=value"));
    }
    if (arg.find('=') == absl::string_view::npos) {
      if (!IsSwitch(std::string(arg))) {
        return absl::InvalidArgumentError(absl::StrCat("'", argv[i], "' is not --name=value"));
      }
      flags.tool[std::string(arg)] = "true";
      continue;
    }
    const size_t equals = arg.find('=');
    const std::string name(arg.substr(0, equals));
    const std::string value(arg.substr(equals + 1));
    (ToolFlags().contains(name) ? flags.tool : flags.agent)[name] = value;
  }
  return flags;
}

std::string Get(const Flags& flags, const std::string& name, const std::string& fallback = "") {
  auto it = flags.tool.find(name);
  return it == flags.tool.end() ? fallback : it->second;
}

absl::StatusOr<int64_t> GetInt(const Flags& flags, const std::string& name, int64_t fallback) {
  const std::string text = Get(flags, name);
  if (text.empty()) return fallback;
  int64_t value = 0;
  if (!absl::SimpleAtoi(text, &value) || value < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, "=", text, ": expected a whole number >= 0"));
  }
  return value;
}

// A switch's value: false when absent, true when given bare or =true.
absl::StatusOr<bool> GetSwitch(const Flags& flags, const std::string& name) {
  const std::string text = Get(flags, name, "false");
  if (text != "true" && text != "false") {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, "=", text, ": expected true or false"));
  }
  return text == "true";
}

std::string EvalLine(const Evaluation& evaluation) {
  return absl::StrFormat("eval mean_return=%.6g std=%.6g episodes=%d", evaluation.mean_return,
                         evaluation.std_return, evaluation.returns.size());
}

absl::Status Run(int argc, char** argv) {
  ASSIGN_OR_RETURN(Flags flags, ParseFlags(argc, argv));
  const std::string env_id = Get(flags, "env");
  const std::string agent_name = Get(flags, "agent");
  if (env_id.empty() || agent_name.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--env and --agent are required (agents: ",
                                                   absl::StrJoin(agents::AgentNames(), ", "), ")"));
  }
  ASSIGN_OR_RETURN(Struct kwargs, ParseKwargsFlag(Get(flags, "env_kwargs")));
  ASSIGN_OR_RETURN(int64_t seed, GetInt(flags, "seed", 0));
  ASSIGN_OR_RETURN(int64_t steps, GetInt(flags, "steps", 0));
  ASSIGN_OR_RETURN(int64_t episodes, GetInt(flags, "episodes", 0));
  ASSIGN_OR_RETURN(int64_t eval_every, GetInt(flags, "eval_every", 0));
  ASSIGN_OR_RETURN(int64_t eval_episodes, GetInt(flags, "eval_episodes", 10));
  ASSIGN_OR_RETURN(int64_t max_episode_steps, GetInt(flags, "max_episode_steps", 0));
  const std::string load = Get(flags, "load");
  if (load.empty() && steps == 0 && episodes == 0) {
    return absl::InvalidArgumentError("give a budget: --steps=N or --episodes=N");
  }
  const std::string progress = Get(flags, "progress", "auto");
  if (progress != "auto" && progress != "on" && progress != "off") {
    return absl::InvalidArgumentError("--progress must be auto, on or off");
  }
  ASSIGN_OR_RETURN(const bool resume, GetSwitch(flags, "resume"));
  if (resume && !load.empty()) {
    return absl::InvalidArgumentError("--load evaluates a policy; --resume continues a run");
  }
  if (resume && Get(flags, "out").empty()) {
    return absl::InvalidArgumentError("--resume needs --out=DIR, the directory of the run");
  }
  ASSIGN_OR_RETURN(const bool tensorboard, GetSwitch(flags, "tensorboard"));
  if (tensorboard && Get(flags, "out").empty()) {
    return absl::InvalidArgumentError("--tensorboard writes into --out=DIR; set --out");
  }

  ASSIGN_OR_RETURN(int64_t reconnect_seconds, GetInt(flags, "reconnect_seconds", 60));
  client::MakeOptions make_options;
  if (max_episode_steps > 0) make_options.max_episode_steps = static_cast<int>(max_episode_steps);
  make_options.reconnect.deadline = std::chrono::seconds(reconnect_seconds);
  client::ChannelOptions channel_options;
  if (const std::string token_file = Get(flags, "auth_token_file"); !token_file.empty()) {
    ASSIGN_OR_RETURN(channel_options.auth_token, client::ReadTokenFile(token_file));
  }
  if (const std::string ca_file = Get(flags, "tls_ca_file"); !ca_file.empty()) {
    ASSIGN_OR_RETURN(channel_options.tls_root_certs, client::ReadPemFile(ca_file));
  }
  const std::string cert_file = Get(flags, "tls_cert_file");
  const std::string key_file = Get(flags, "tls_key_file");
  if (cert_file.empty() != key_file.empty() ||
      (!cert_file.empty() && channel_options.tls_root_certs.empty())) {
    return absl::InvalidArgumentError(
        "--tls_cert_file and --tls_key_file go together, and with --tls_ca_file");
  }
  if (!cert_file.empty()) {
    ASSIGN_OR_RETURN(channel_options.tls_client_cert, client::ReadPemFile(cert_file));
    ASSIGN_OR_RETURN(channel_options.tls_client_key, client::ReadPemFile(key_file));
  }
  // A list of servers spreads the copies of --num_envs over them; the first also holds the
  // evaluation environment.
  const std::vector<std::string> servers =
      absl::StrSplit(Get(flags, "server", "127.0.0.1:50051"), ',');
  auto channel = client::MakeChannel(servers[0], channel_options);
  ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> env,
                   client::RemoteEnv::Make(channel, env_id, kwargs, make_options));
  ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> eval_env,
                   client::RemoteEnv::Make(channel, env_id, kwargs, make_options));

  std::map<std::string, std::string> hyperparameter_values = flags.agent;
  ASSIGN_OR_RETURN(const bool tuned, GetSwitch(flags, "tuned"));
  if (tuned) {
    ASSIGN_OR_RETURN(auto values, agents::TunedHyperparameters(agent_name, env_id));
    hyperparameter_values.insert(values.begin(), values.end());  // Keeps the given ones.
  }
  agents::Hyperparameters hyperparameters(hyperparameter_values);
  ASSIGN_OR_RETURN(std::unique_ptr<agents::Agent> agent,
                   agents::MakeAgent(agent_name, env->observation_space(), env->action_space(),
                                     hyperparameters, static_cast<uint64_t>(seed)));
  std::cerr << "gymrpc-train: " << agent_name << " on " << env_id << " ("
            << env->observation_space().ToString() << " -> " << env->action_space().ToString()
            << "), hyperparameters: ";
  for (const auto& [name, value] : hyperparameters.used()) std::cerr << name << "=" << value << " ";
  std::cerr << "\n";

  LoopOptions options;
  options.eval_episodes = static_cast<int>(eval_episodes);
  if (!load.empty()) {
    RETURN_IF_ERROR(agent->Load(load));
    ASSIGN_OR_RETURN(Evaluation evaluation,
                     Evaluate(*eval_env, *agent, options.eval_episodes, options.final_eval_seed));
    std::cout << EvalLine(evaluation) << std::endl;
    return absl::OkStatus();
  }
  options.max_steps = steps;
  options.max_episodes = episodes;
  options.seed = static_cast<uint64_t>(seed);
  (steps > 0 ? options.eval_every_steps : options.eval_every_episodes) = eval_every;
  options.out_dir = Get(flags, "out");
  ASSIGN_OR_RETURN(options.checkpoint_every_steps, GetInt(flags, "checkpoint_every", 10'000));
  options.resume = resume;
  options.tensorboard = tensorboard;
  options.max_reconnects_in_a_row = reconnect_seconds > 0 ? options.max_reconnects_in_a_row : 0;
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
  if (const std::string stop = Get(flags, "stop_at_eval_return"); !stop.empty()) {
    double threshold = 0.0;
    if (!absl::SimpleAtod(stop, &threshold) || !std::isfinite(threshold)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--stop_at_eval_return=", stop, ": expected a number"));
    }
    if (eval_every == 0) {
      return absl::InvalidArgumentError("--stop_at_eval_return needs --eval_every");
    }
    options.stop_at_eval_return = threshold;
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
  ASSIGN_OR_RETURN(int64_t num_envs, GetInt(flags, "num_envs", 0));
  TrainingResult result;
  const client::VectorMakeOptions vector_options = {
      .max_episode_steps = make_options.max_episode_steps,
      .autoreset_mode = AutoresetMode::kSameStep,
      .reconnect = make_options.reconnect};
  if (servers.size() > 1) {
    if (num_envs <= 0) {
      return absl::InvalidArgumentError("a list of servers needs --num_envs, the copies to spread");
    }
    std::vector<std::shared_ptr<grpc::Channel>> channels;
    for (const std::string& server : servers) {
      channels.push_back(client::MakeChannel(server, channel_options));
    }
    ASSIGN_OR_RETURN(
        std::unique_ptr<client::MultiServerVectorEnv> envs,
        client::MultiServerVectorEnv::Make(std::move(channels), env_id, static_cast<int>(num_envs),
                                           kwargs, vector_options));
    ASSIGN_OR_RETURN(result, TrainVector(*envs, *eval_env, *agent, options));
  } else if (num_envs > 0) {
    // The single environment made above gave the spaces; training collects from the copies.
    ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteVectorEnv> envs,
                     client::RemoteVectorEnv::Make(channel, env_id, static_cast<int>(num_envs),
                                                   kwargs, vector_options));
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
  std::cout << EvalLine(result.final_evaluation) << std::endl;
  return absl::OkStatus();
}

}  // namespace
}  // namespace gymrpc::train

int main(int argc, char** argv) {
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << gymrpc::train::kUsage;
    return 0;
  }
  if (absl::Status status = gymrpc::train::Run(argc, argv); !status.ok()) {
    std::cerr << "gymrpc-train: " << status << "\n" << gymrpc::train::kUsage;
    return 1;
  }
  return 0;
}
