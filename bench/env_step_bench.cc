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
#include <benchmark/benchmark.h>

#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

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

void BM_Step(benchmark::State& state, const Registry* registry, const std::string& id) {
  auto env = registry->Make(id);
  if (!env.ok()) {
    state.SkipWithError(env.status().ToString().c_str());
    return;
  }
  Rng rng(kSeed);
  std::vector<Tensor> actions;
  actions.reserve(kNumActions);
  for (size_t i = 0; i < kNumActions; ++i) actions.push_back((*env)->action_space().Sample(rng));
  if (auto reset = (*env)->Reset(kSeed, Struct{}); !reset.ok()) {
    state.SkipWithError(reset.status().ToString().c_str());
    return;
  }

  size_t next_action = 0;
  int64_t resets = 0;
  for (auto _ : state) {
    auto step = (*env)->Step(actions[next_action]);
    next_action = (next_action + 1) % kNumActions;
    if (!step.ok()) {
      state.SkipWithError(step.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(step);
    if (step->terminated || step->truncated) {
      auto reset = (*env)->Reset(std::nullopt, Struct{});
      if (!reset.ok()) {
        state.SkipWithError(reset.status().ToString().c_str());
        break;
      }
      benchmark::DoNotOptimize(reset);
      ++resets;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["resets"] = benchmark::Counter(static_cast<double>(resets));
  state.counters["steps_per_episode"] = benchmark::Counter(
      resets > 0 ? static_cast<double>(state.iterations()) / static_cast<double>(resets) : 0.0);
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
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
