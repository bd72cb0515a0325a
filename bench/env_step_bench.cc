// The in-process cost of Env::Step for every registered environment, without the wire: each
// environment is made through the Registry (so with the TimeLimit and OrderEnforcing wrappers the
// server also puts around it), reset with a fixed seed and stepped with seeded random actions
// from its action space. Run: build/bench/env_step_bench (see bench/README.md).
//
// Benchmarks, one of each per environment id, registered at run time:
//   BM_Step/<id>   one iteration is one Step; items_per_second counts steps. When an episode
//                  ends the environment is reset inside the timed loop (stopping the timer
//                  would cost more than a cheap step); the `resets` counter says how often that
//                  happened, and BM_Reset/<id> measures what one reset costs.
//   BM_Reset/<id>  one iteration is one Reset (without a seed, after the first).
// and one per case study (Elevator-v0, PendulumCart-v0), against CartPole-v1 in the same run:
//   BM_StepVsCartPole/<id>  one iteration is a block of kRatioBlock steps of <id> and one of
//                  CartPole-v1 (the first of the two alternates), each timed by the thread's CPU
//                  clock, resets included as in BM_Step. Counters: step_us and cartpole_step_us,
//                  CPU time per step, and ratio_to_cartpole, their quotient: what a busy machine
//                  slows, it slows alike on both sides of it. The time column is the two blocks'.
#include <benchmark/benchmark.h>
#include <time.h>

#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "common/status_macros.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"

namespace {

using gymrpc::Rng;
using gymrpc::Struct;
using gymrpc::Tensor;
using gymrpc::envs::Env;
using gymrpc::envs::Registry;

constexpr uint64_t kSeed = 42;
// Actions are drawn before the timed loop and used in turn, so the loop times Step, not
// Space::Sample. A power of two, for a cheap wrap-around.
constexpr size_t kNumActions = 4096;
// Steps a side per block of BM_StepVsCartPole: long enough that the two clock reads a block
// (a system call each) are under 1% of CartPole's block.
constexpr int kRatioBlock = 64;
constexpr char kBaselineId[] = "CartPole-v1";
const char* const kCaseStudies[] = {"Elevator-v0", "PendulumCart-v0"};

// An environment made through the Registry, reset with kSeed and stepped with seeded random
// actions, reset again whenever an episode ends.
class SteppedEnv {
 public:
  absl::Status Init(const Registry& registry, const std::string& id) {
    auto env = registry.Make(id);
    if (!env.ok()) return env.status();
    env_ = *std::move(env);
    Rng rng(kSeed);
    actions_.reserve(kNumActions);
    for (size_t i = 0; i < kNumActions; ++i) actions_.push_back(env_->action_space().Sample(rng));
    return env_->Reset(kSeed, Struct{}).status();
  }

  absl::Status Step() {
    auto step = env_->Step(actions_[next_action_]);
    next_action_ = (next_action_ + 1) % kNumActions;
    if (!step.ok()) return step.status();
    benchmark::DoNotOptimize(step);
    if (step->terminated || step->truncated) {
      auto reset = env_->Reset(std::nullopt, Struct{});
      if (!reset.ok()) return reset.status();
      benchmark::DoNotOptimize(reset);
      ++resets_;
    }
    return absl::OkStatus();
  }

  int64_t resets() const { return resets_; }

 private:
  std::unique_ptr<Env> env_;
  std::vector<Tensor> actions_;
  size_t next_action_ = 0;
  int64_t resets_ = 0;
};

void BM_Step(benchmark::State& state, const Registry* registry, const std::string& id) {
  SteppedEnv env;
  if (absl::Status status = env.Init(*registry, id); !status.ok()) {
    state.SkipWithError(status.ToString().c_str());
    return;
  }
  for (auto _ : state) {
    if (absl::Status status = env.Step(); !status.ok()) {
      state.SkipWithError(status.ToString().c_str());
      break;
    }
  }
  const double resets = static_cast<double>(env.resets());
  state.SetItemsProcessed(state.iterations());
  state.counters["resets"] = benchmark::Counter(resets);
  state.counters["steps_per_episode"] =
      benchmark::Counter(resets > 0 ? static_cast<double>(state.iterations()) / resets : 0.0);
}

double ThreadCpuSeconds() {
  timespec now;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// One side of BM_StepVsCartPole: an environment and the CPU time its blocks took.
struct TimedSide {
  SteppedEnv env;
  double seconds = 0.0;

  // kRatioBlock steps, timed.
  absl::Status Block() {
    const double start = ThreadCpuSeconds();
    for (int i = 0; i < kRatioBlock; ++i) RETURN_IF_ERROR(env.Step());
    seconds += ThreadCpuSeconds() - start;
    return absl::OkStatus();
  }
};

void BM_StepVsCartPole(benchmark::State& state, const Registry* registry, const std::string& id) {
  TimedSide subject, baseline;
  absl::Status status = subject.env.Init(*registry, id);
  if (status.ok()) status = baseline.env.Init(*registry, kBaselineId);
  if (!status.ok()) {
    state.SkipWithError(status.ToString().c_str());
    return;
  }
  bool subject_first = true;
  for (auto _ : state) {
    TimedSide& first = subject_first ? subject : baseline;
    TimedSide& second = subject_first ? baseline : subject;
    status = first.Block();
    if (status.ok()) status = second.Block();
    if (!status.ok()) break;
    subject_first = !subject_first;
  }
  if (!status.ok()) {
    state.SkipWithError(status.ToString().c_str());
    return;
  }
  const double steps = static_cast<double>(state.iterations()) * kRatioBlock;
  state.counters["step_us"] = benchmark::Counter(1e6 * subject.seconds / steps);
  state.counters["cartpole_step_us"] = benchmark::Counter(1e6 * baseline.seconds / steps);
  state.counters["ratio_to_cartpole"] = benchmark::Counter(subject.seconds / baseline.seconds);
}

void BM_Reset(benchmark::State& state, const Registry* registry, const std::string& id) {
  auto env = registry->Make(id);
  if (!env.ok()) {
    state.SkipWithError(env.status().ToString().c_str());
    return;
  }
  if (auto reset = (*env)->Reset(kSeed, Struct{}); !reset.ok()) {
    state.SkipWithError(reset.status().ToString().c_str());
    return;
  }
  for (auto _ : state) {
    auto reset = (*env)->Reset(std::nullopt, Struct{});
    if (!reset.ok()) {
      state.SkipWithError(reset.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(reset);
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  // Outlives every benchmark: they hold a pointer to it.
  static Registry registry;
  if (absl::Status status = gymrpc::envs::RegisterToyTextEnvs(registry); !status.ok()) {
    std::cerr << "cannot register the toy-text environments: " << status << "\n";
    return 1;
  }
  if (absl::Status status = gymrpc::envs::RegisterPhysicsEnvs(registry); !status.ok()) {
    std::cerr << "cannot register the physics environments: " << status << "\n";
    return 1;
  }
  for (const gymrpc::EnvSpec* spec : registry.List()) {
    benchmark::RegisterBenchmark(("BM_Step/" + spec->id).c_str(), BM_Step, &registry, spec->id);
  }
  for (const gymrpc::EnvSpec* spec : registry.List()) {
    benchmark::RegisterBenchmark(("BM_Reset/" + spec->id).c_str(), BM_Reset, &registry, spec->id);
  }
  for (const std::string id : kCaseStudies) {
    benchmark::RegisterBenchmark(("BM_StepVsCartPole/" + id).c_str(), BM_StepVsCartPole, &registry,
                                 id);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
