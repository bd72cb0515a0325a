// How fast gymrpc's agents reach a result over the wire, beside the libraries a user would pick
// instead, measured in the same run: DQN on CartPole-v1 to a greedy evaluation of 475 beside
// Stable-Baselines3's DQN, and DDPG's and TD3's 20,000 Pendulum-v1 steps beside RLtools' TD3
// (anchor_runs.h). The anchors' runs are interleaved with gymrpc's, seed by seed, the order
// alternating, so that a busy spell of the shared machine falls on both; without --anchors the
// lines say "anchor not measured" and carry no ratio. Starts the real gymrpc-server on
// 127.0.0.1, port 0, and prints one JSON object per comparison on stdout (bench/README.md).
// Run: build/bench/training_speed_bench [--anchors=DIR], or scripts/bench.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "bench/anchor_runs.h"
#include "bench/bench_server.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "common/status_macros.h"
#include "gflags/gflags.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/nn/matrix_kernels.h"
#include "rl/train/loop.h"
#include "rl/train/vector_loop.h"

DEFINE_int32(seeds, 5, "training runs of each comparison, seeded 0, 1, ...");
DEFINE_int64(dqn_max_steps, 50000, "DQN's step budget; a run that does not reach 475 fails");
DEFINE_int64(dqn_eval_every, 2000, "DQN evaluates its greedy policy every this many steps");
DEFINE_int32(dqn_eval_episodes, 5, "episodes per DQN evaluation");
DEFINE_double(dqn_target_return, 475, "the evaluation mean return DQN trains to");
DEFINE_int64(ddpg_steps, 20000, "DDPG's and TD3's step budget on Pendulum-v1");
DEFINE_int32(dqn_num_envs, 16,
             "DQN collects from a vector environment of this many copies (TrainVector); 0: one "
             "environment (Train)");
DEFINE_bool(streaming, true,
            "step the training environment on a Session stream (false: one unary call a step)");
DEFINE_string(anchors, "",
              "the anchors folder (rltools_td3_pendulum, sb3_dqn_cartpole.py; scripts/bench "
              "passes <repo>/../shared/anchors when it is there); empty: anchors not measured");
DEFINE_int32(rltools_seeds, 5, "RLtools TD3 runs beside DDPG, seeded 0, 1, ...");
DEFINE_int32(sb3_seeds, 3,
             "Stable-Baselines3 DQN runs beside DQN, seeded 0, 1, ... (over a minute each)");
DEFINE_string(python, GYMRPC_PYTHON, "the interpreter with Torch and pandas, for SB3");

namespace gymrpc::bench {
namespace {

using Clock = std::chrono::steady_clock;

// An environment that counts the time spent in its calls: wrapped around the evaluation
// environment, it tells a run's evaluating from its training.
class TimedEnv final : public client::Env {
 public:
  explicit TimedEnv(client::Env& env) : env_(env) {}
  const Space& observation_space() const override { return env_.observation_space(); }
  const Space& action_space() const override { return env_.action_space(); }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override {
    const Clock::time_point start = Clock::now();
    absl::StatusOr<ResetResult> reset = env_.Reset(seed, options);
    AddSince(start);
    return reset;
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    const Clock::time_point start = Clock::now();
    absl::StatusOr<StepResult> step = env_.Step(action);
    AddSince(start);
    return step;
  }
  absl::StatusOr<RenderFrame> Render() override { return env_.Render(); }
  absl::Status Close() override { return env_.Close(); }

  double seconds() const { return seconds_; }

 private:
  void AddSince(Clock::time_point start) {
    seconds_ += std::chrono::duration<double>(Clock::now() - start).count();
  }

  client::Env& env_;
  double seconds_ = 0;
};

struct Run {
  train::TrainingResult result;
  double wall_seconds = 0;      // the whole Train call
  double training_seconds = 0;  // without the time spent in the evaluation environment
};

// Trains `agent_name` with its tuned settings on `env_id` over the wire, seed `seed`, on one
// environment or (num_envs > 0) on a vector environment of num_envs copies.
absl::StatusOr<Run> TrainOnce(const std::string& target, const std::string& agent_name,
                              const std::string& env_id, uint64_t seed,
                              const train::LoopOptions& options, int num_envs = 0) {
  ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> env,
                   client::RemoteEnv::Make(target, env_id, {}, {.streaming = FLAGS_streaming}));
  ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> eval_env,
                   client::RemoteEnv::Make(target, env_id));
  std::unique_ptr<client::RemoteVectorEnv> vector_env;
  if (num_envs > 0) {
    ASSIGN_OR_RETURN(
        vector_env,
        client::RemoteVectorEnv::Make(
            grpc::CreateChannel(target, grpc::InsecureChannelCredentials()), env_id, num_envs, {},
            {.autoreset_mode = AutoresetMode::kSameStep, .streaming = FLAGS_streaming}));
  }
  ASSIGN_OR_RETURN(auto tuned, agents::TunedHyperparameters(agent_name, env_id));
  agents::Hyperparameters settings(tuned);
  ASSIGN_OR_RETURN(
      std::unique_ptr<agents::Agent> agent,
      agents::MakeAgent(agent_name, env->observation_space(), env->action_space(), settings, seed));
  TimedEnv timed_eval(*eval_env);
  train::LoopOptions seeded = options;
  seeded.seed = seed;
  Run run;
  const Clock::time_point start = Clock::now();
  ASSIGN_OR_RETURN(run.result, vector_env != nullptr
                                   ? train::TrainVector(*vector_env, timed_eval, *agent, seeded)
                                   : train::Train(*env, timed_eval, *agent, seeded));
  run.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  run.training_seconds = run.wall_seconds - timed_eval.seconds();
  return run;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

std::string Number(double value) { return absl::StrFormat("%.7g", value); }

std::string NumberOrNull(std::optional<double> value) { return value ? Number(*value) : "null"; }

// One comparison line: the medians over gymrpc's runs, and the anchor's beside them.
struct Comparison {
  std::string name;
  std::string task;
  std::vector<double> training_seconds;
  std::vector<double> wall_seconds;
  std::vector<double> steps;
  std::vector<double> results;
  std::string result_unit;
  int reached = 0;  // runs that reached the result
  // The anchor's name, or "anchor not measured: why".
  std::string anchor;
  // The anchor's runs: its times of those that reached the result (a time to the result) or of
  // every run (a fixed budget), and its results.
  int anchor_runs = 0;
  int anchor_reached = 0;
  std::vector<double> anchor_seconds;
  std::vector<double> anchor_results;
  double target_ratio = 0;

  std::string Json() const {
    std::vector<double> rates;
    for (size_t i = 0; i < steps.size(); ++i) rates.push_back(steps[i] / training_seconds[i]);
    const double seconds = Median(training_seconds);
    std::optional<double> anchor_p50;
    if (!anchor_seconds.empty()) anchor_p50 = Median(anchor_seconds);
    std::optional<double> anchor_result;
    if (!anchor_results.empty()) anchor_result = Median(anchor_results);
    std::optional<double> ratio;
    if (anchor_p50) ratio = seconds / *anchor_p50;
    return absl::StrCat(
        "{\"name\": \"", name, "\", \"task\": \"", task, "\", \"runs\": ", steps.size(),
        ", \"reached\": ", reached, ", \"training_seconds_p50\": ", Number(seconds),
        ", \"training_seconds_max\": ",
        Number(*std::max_element(training_seconds.begin(), training_seconds.end())),
        ", \"wall_seconds_p50\": ", Number(Median(wall_seconds)),
        ", \"steps_p50\": ", Number(Median(steps)),
        ", \"steps_per_second_p50\": ", Number(Median(rates)),
        ", \"result_p50\": ", Number(Median(results)), ", \"result_unit\": \"", result_unit,
        "\", \"kernels\": \"", std::string(nn::KernelIsaName(nn::Kernels().isa)),
        "\", \"anchor\": \"", anchor, "\", \"anchor_runs\": ", anchor_runs,
        ", \"anchor_reached\": ", anchor_reached,
        ", \"anchor_seconds_p50\": ", NumberOrNull(anchor_p50),
        ", \"anchor_result_p50\": ", NumberOrNull(anchor_result),
        ", \"ratio\": ", NumberOrNull(ratio), ", \"target_ratio\": ", Number(target_ratio), "}");
  }
};

// Runs gymrpc's seeds and the anchor's, interleaved: seed i of each side in turn, the anchor
// first on odd seeds, so that neither side always runs right after the other.
absl::Status Interleave(int seeds, int anchor_seeds,
                        const std::function<absl::Status(int)>& run_gymrpc,
                        const std::function<absl::Status(int)>& run_anchor) {
  for (int seed = 0; seed < std::max(seeds, anchor_seeds); ++seed) {
    const bool anchor_first = seed % 2 == 1;
    if (anchor_first && seed < anchor_seeds) RETURN_IF_ERROR(run_anchor(seed));
    if (seed < seeds) RETURN_IF_ERROR(run_gymrpc(seed));
    if (!anchor_first && seed < anchor_seeds) RETURN_IF_ERROR(run_anchor(seed));
  }
  return absl::OkStatus();
}

const Anchors& TheAnchors() {
  static const Anchors* const anchors = new Anchors(FLAGS_anchors, FLAGS_python);
  return *anchors;
}

std::string AnchorName(const char* name) {
  return TheAnchors().available() ? name
                                  : absl::StrCat("anchor not measured: ", TheAnchors().missing());
}

std::string Wire() { return FLAGS_streaming ? ", streaming" : ", unary calls"; }

// What the names say of the build: the instruction set it was compiled for when it is not the
// default (CMake's GYMRPC_MARCH), and the portable kernels when GYMRPC_NN_KERNELS forced them on
// a CPU that runs the AVX2 ones (matrix_kernels.h).
std::string Build() {
  const std::string march = GYMRPC_MARCH;
  std::string build = march.empty() ? "" : absl::StrCat(" (-march=", march, ")");
  if (nn::Kernels().isa == nn::KernelIsa::kPortable &&
      nn::KernelIsaSupported(nn::KernelIsa::kAvx2Fma)) {
    absl::StrAppend(&build, " (portable kernels)");
  }
  return build;
}

std::string DqnCollection() {
  return FLAGS_dqn_num_envs > 0
             ? absl::StrCat("a vector environment of ", FLAGS_dqn_num_envs, " copies")
             : "one environment";
}

absl::StatusOr<Comparison> DqnCartPole(const std::string& target) {
  Comparison comparison{
      .name = absl::StrCat("training_speed/dqn_CartPole-v1", Build()),
      .task = absl::StrCat("DQN (tuned, ", DqnCollection(), " over the wire", Wire(),
                           ") on CartPole-v1 until an evaluation of ", FLAGS_dqn_eval_episodes,
                           " greedy episodes every ", FLAGS_dqn_eval_every, " steps reaches ",
                           FLAGS_dqn_target_return,
                           "; the anchor to 475 the same way (5 greedy "
                           "episodes every 2,000 steps), within the same step budget"),
      .result_unit = "steps to the result",
      .anchor = AnchorName(Anchors::kSb3Name),
      .target_ratio = 0.05,
  };
  const int anchor_seeds = TheAnchors().available() ? FLAGS_sb3_seeds : 0;
  RETURN_IF_ERROR(Interleave(
      FLAGS_seeds, anchor_seeds,
      [&](int seed) -> absl::Status {
        ASSIGN_OR_RETURN(Run run, TrainOnce(target, "dqn", "CartPole-v1", seed,
                                            {.max_steps = FLAGS_dqn_max_steps,
                                             .eval_every_steps = FLAGS_dqn_eval_every,
                                             .eval_episodes = FLAGS_dqn_eval_episodes,
                                             .stop_at_eval_return = FLAGS_dqn_target_return},
                                            FLAGS_dqn_num_envs));
        comparison.reached += run.result.stopped_early;
        comparison.training_seconds.push_back(run.training_seconds);
        comparison.wall_seconds.push_back(run.wall_seconds);
        comparison.steps.push_back(static_cast<double>(run.result.steps));
        comparison.results.push_back(static_cast<double>(run.result.steps));
        return absl::OkStatus();
      },
      [&](int seed) -> absl::Status {
        ASSIGN_OR_RETURN(AnchorRun run, TheAnchors().Sb3DqnCartPole(seed, FLAGS_dqn_max_steps));
        ++comparison.anchor_runs;
        if (run.reached) {
          ++comparison.anchor_reached;
          comparison.anchor_seconds.push_back(run.seconds);
          comparison.anchor_results.push_back(run.result);
        }
        return absl::OkStatus();
      }));
  return comparison;
}

// `agent` (tuned) for --ddpg_steps Pendulum-v1 steps on one environment against RLtools' TD3.
absl::StatusOr<Comparison> PendulumAgainstRltools(const std::string& target,
                                                  const std::string& agent,
                                                  const std::string& agent_name) {
  Comparison comparison{
      .name = absl::StrCat("training_speed/", agent, "_Pendulum-v1", Build()),
      .task = absl::StrCat(agent_name, " (tuned, one environment over the wire", Wire(),
                           ") on Pendulum-v1 for ", FLAGS_ddpg_steps,
                           " steps, then 10 greedy episodes on fresh seeds; reached: >= -200; the "
                           "anchor's 20,000 steps (64-64 networks) in-process, the same result"),
      .result_unit = "mean return of the final evaluation",
      .anchor = AnchorName(Anchors::kRltoolsName),
      .target_ratio = 1,
  };
  const int anchor_seeds = TheAnchors().available() ? FLAGS_rltools_seeds : 0;
  RETURN_IF_ERROR(Interleave(
      FLAGS_seeds, anchor_seeds,
      [&](int seed) -> absl::Status {
        ASSIGN_OR_RETURN(Run run, TrainOnce(target, agent, "Pendulum-v1", seed,
                                            {.max_steps = FLAGS_ddpg_steps}));
        const double mean_return = run.result.final_evaluation.mean_return;
        comparison.reached += mean_return >= -200;
        comparison.training_seconds.push_back(run.training_seconds);
        comparison.wall_seconds.push_back(run.wall_seconds);
        comparison.steps.push_back(static_cast<double>(run.result.steps));
        comparison.results.push_back(mean_return);
        return absl::OkStatus();
      },
      [&](int seed) -> absl::Status {
        ASSIGN_OR_RETURN(AnchorRun run, TheAnchors().RltoolsTd3Pendulum(seed));
        ++comparison.anchor_runs;
        comparison.anchor_reached += run.reached;
        comparison.anchor_seconds.push_back(run.seconds);
        comparison.anchor_results.push_back(run.result);
        return absl::OkStatus();
      }));
  return comparison;
}

absl::StatusOr<Comparison> DdpgPendulum(const std::string& target) {
  return PendulumAgainstRltools(target, "ddpg", "DDPG");
}

// The anchor's own algorithm: TD3 against TD3.
absl::StatusOr<Comparison> Td3Pendulum(const std::string& target) {
  return PendulumAgainstRltools(target, "td3", "TD3");
}

}  // namespace
}  // namespace gymrpc::bench

int main(int argc, char** argv) {
  gflags::SetUsageMessage(
      "training_speed_bench [--anchors=DIR] [--seeds=N] [--dqn_max_steps=N] [--ddpg_steps=N]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  auto server = gymrpc::bench::StartBenchServer();
  if (!server.ok()) {
    std::cerr << "cannot start gymrpc-server: " << server.status() << "\n";
    return 1;
  }
  int failed = 0;
  for (auto* comparison :
       {&gymrpc::bench::DqnCartPole, &gymrpc::bench::DdpgPendulum, &gymrpc::bench::Td3Pendulum}) {
    absl::StatusOr<gymrpc::bench::Comparison> done = comparison((*server)->target());
    if (done.ok()) {
      std::cout << done->Json() << std::endl;
    } else {
      std::cerr << "training_speed_bench: " << done.status() << "\n";
      ++failed;
    }
  }
  if (const absl::Status stopped = gymrpc::bench::StopBenchServer(**server); !stopped.ok()) {
    std::cerr << stopped << "\n";
    return 1;
  }
  return failed;
}
