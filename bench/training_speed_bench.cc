// How fast gymrpc's agents reach a result over the wire, beside the libraries a user would pick
// instead: DQN on CartPole-v1 to a greedy evaluation of 475, and DDPG's 20,000 Pendulum-v1
// steps. The libraries' figures are the ones the throughput issue measured on a 2-core machine
// like this one (Stable-Baselines3 and RLtools are not installable here: neither is a Debian
// package, and PyPI is out of reach), so unlike the other benches the reference is quoted, not
// measured in the same run. Starts the real gymrpc-server on 127.0.0.1, port 0, and prints one
// JSON object per comparison on stdout (bench/README.md). Run: build/bench/training_speed_bench
// or scripts/bench.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "bench/bench_server.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "common/status_macros.h"
#include "gflags/gflags.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/train/loop.h"
#include "rl/train/vector_loop.h"

DEFINE_int32(seeds, 5, "training runs of each comparison, seeded 0, 1, ...");
DEFINE_int64(dqn_max_steps, 50000, "DQN's step budget; a run that does not reach 475 fails");
DEFINE_int64(dqn_eval_every, 2000, "DQN evaluates its greedy policy every this many steps");
DEFINE_int32(dqn_eval_episodes, 5, "episodes per DQN evaluation");
DEFINE_double(dqn_target_return, 475, "the evaluation mean return DQN trains to");
DEFINE_int64(ddpg_steps, 20000, "DDPG's step budget on Pendulum-v1");
DEFINE_int32(dqn_num_envs, 16,
             "DQN collects from a vector environment of this many copies (TrainVector); 0: one "
             "environment (Train)");
DEFINE_bool(streaming, true,
            "step the training environment on a Session stream (false: one unary call a step)");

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

// One comparison line: the medians over the runs, and the reference beside them.
struct Comparison {
  std::string name;
  std::string task;
  std::vector<double> training_seconds;
  std::vector<double> wall_seconds;
  std::vector<double> steps;
  std::vector<double> results;
  std::string result_unit;
  int reached = 0;  // runs that reached the result
  std::string reference;
  double reference_seconds = 0;
  double target_ratio = 0;

  std::string Json() const {
    std::vector<double> rates;
    for (size_t i = 0; i < steps.size(); ++i) rates.push_back(steps[i] / training_seconds[i]);
    const double seconds = Median(training_seconds);
    return absl::StrCat("{\"name\": \"", name, "\", \"task\": \"", task,
                        "\", \"runs\": ", steps.size(), ", \"reached\": ", reached,
                        ", \"training_seconds_p50\": ", Number(seconds),
                        ", \"training_seconds_max\": ",
                        Number(*std::max_element(training_seconds.begin(), training_seconds.end())),
                        ", \"wall_seconds_p50\": ", Number(Median(wall_seconds)),
                        ", \"steps_p50\": ", Number(Median(steps)),
                        ", \"steps_per_second_p50\": ", Number(Median(rates)),
                        ", \"result_p50\": ", Number(Median(results)), ", \"result_unit\": \"",
                        result_unit, "\", \"reference\": \"", reference,
                        "\", \"reference_seconds\": ", Number(reference_seconds),
                        ", \"ratio\": ", Number(seconds / reference_seconds),
                        ", \"target_ratio\": ", Number(target_ratio), "}");
  }
};

std::string Wire() { return FLAGS_streaming ? ", streaming" : ", unary calls"; }

// The instruction set this bench and the agents in it were compiled for (CMake's GYMRPC_MARCH):
// Eigen chooses its kernels at compile time.
std::string Build() {
  const std::string march = GYMRPC_MARCH;
  return march.empty() ? "" : absl::StrCat(" (-march=", march, ")");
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
                           ") on CartPole-v1 until an "
                           "evaluation of ",
                           FLAGS_dqn_eval_episodes, " greedy episodes every ", FLAGS_dqn_eval_every,
                           " steps reaches ", FLAGS_dqn_target_return),
      .result_unit = "steps to the result",
      .reference =
          "Stable-Baselines3 2.4.1 DQN with the zoo settings reaches 475 first at "
          "30-45k steps at 1,100 steps/s: 27-41 s; the reference is the fastest",
      .reference_seconds = 30000.0 / 1100.0,
      .target_ratio = 0.1,
  };
  for (int seed = 0; seed < FLAGS_seeds; ++seed) {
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
  }
  return comparison;
}

absl::StatusOr<Comparison> DdpgPendulum(const std::string& target) {
  Comparison comparison{
      .name = absl::StrCat("training_speed/ddpg_Pendulum-v1", Build()),
      .task = absl::StrCat("DDPG (tuned, one environment over the wire", Wire(),
                           ") on Pendulum-v1 for ", FLAGS_ddpg_steps,
                           " steps, then 10 greedy episodes on fresh seeds; reached: <= -200"),
      .result_unit = "mean return of the final evaluation",
      .reference =
          "RLtools TD3 (C++, OpenBLAS, 64-64 networks), in-process: 20,000 steps in "
          "3.5 s, mean -140 over 5 seeds",
      .reference_seconds = 3.5,
      .target_ratio = 2,
  };
  for (int seed = 0; seed < FLAGS_seeds; ++seed) {
    ASSIGN_OR_RETURN(
        Run run, TrainOnce(target, "ddpg", "Pendulum-v1", seed, {.max_steps = FLAGS_ddpg_steps}));
    const double mean_return = run.result.final_evaluation.mean_return;
    comparison.reached += mean_return >= -200;
    comparison.training_seconds.push_back(run.training_seconds);
    comparison.wall_seconds.push_back(run.wall_seconds);
    comparison.steps.push_back(static_cast<double>(run.result.steps));
    comparison.results.push_back(mean_return);
  }
  return comparison;
}

}  // namespace
}  // namespace gymrpc::bench

int main(int argc, char** argv) {
  gflags::SetUsageMessage("training_speed_bench [--seeds=N] [--dqn_max_steps=N] [--ddpg_steps=N]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  auto server = gymrpc::bench::StartBenchServer();
  if (!server.ok()) {
    std::cerr << "cannot start gymrpc-server: " << server.status() << "\n";
    return 1;
  }
  int failed = 0;
  for (auto* comparison : {&gymrpc::bench::DqnCartPole, &gymrpc::bench::DdpgPendulum}) {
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
