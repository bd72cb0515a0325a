// Environments for the agents' tests, behind the client's Env interface: a tiny chain MDP,
// and any registered environment run in-process (tests may adapt envs::Env; the client library
// itself never includes envs/).
#ifndef GYMRPC_TESTS_UNIT_TEST_ENVS_H_
#define GYMRPC_TESTS_UNIT_TEST_ENVS_H_

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "client_cpp/env.h"
#include "client_cpp/vector_env.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "envs/vector_env.h"
#include "rl/agents/agent.h"

namespace gymrpc::testing {

// A chain of n states; action 1 moves right, action 0 left (staying at 0). Entering the last
// state pays 1 and terminates; each other step pays 0. Truncated after max_steps.
class ChainEnv final : public client::Env {
 public:
  ChainEnv(int64_t n, int max_steps)
      : n_(n),
        max_steps_(max_steps),
        observation_space_(Space::Discrete(n)),
        action_space_(Space::Discrete(2)) {}

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t>, const Struct&) override {
    state_ = 0;
    steps_ = 0;
    return ResetResult{Tensor::Scalar(state_), {}};
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    state_ = action.AsInt64(0) == 1 ? state_ + 1 : std::max<int64_t>(state_ - 1, 0);
    ++steps_;
    const bool goal = state_ == n_ - 1;
    return StepResult{Tensor::Scalar(state_), goal ? 1.0 : 0.0, goal, steps_ >= max_steps_, {}};
  }
  absl::StatusOr<RenderFrame> Render() override { return absl::UnimplementedError("no render"); }
  absl::Status Close() override { return absl::OkStatus(); }

 private:
  int64_t n_;
  int max_steps_;
  Space observation_space_;
  Space action_space_;
  int64_t state_ = 0;
  int steps_ = 0;
};

// A registered environment run in-process, seen through the client's interface.
class InProcessEnv final : public client::Env {
 public:
  explicit InProcessEnv(std::unique_ptr<envs::Env> env) : env_(std::move(env)) {}
  const Space& observation_space() const override { return env_->observation_space(); }
  const Space& action_space() const override { return env_->action_space(); }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override {
    return env_->Reset(seed, options);
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override { return env_->Step(action); }
  absl::StatusOr<RenderFrame> Render() override { return env_->Render(); }
  absl::Status Close() override { return absl::OkStatus(); }
  // The published transition model (the environment must have one).
  const TransitionModel& model() const { return *env_->transition_model(); }

 private:
  std::unique_ptr<envs::Env> env_;
};

// A registered environment's vector form run in-process, seen through the client's interface.
class InProcessVectorEnv final : public client::VectorEnv {
 public:
  explicit InProcessVectorEnv(std::unique_ptr<envs::VectorEnv> env) : env_(std::move(env)) {}
  int num_envs() const override { return env_->num_envs(); }
  AutoresetMode autoreset_mode() const override { return env_->autoreset_mode(); }
  const Space& single_observation_space() const override {
    return env_->single_observation_space();
  }
  const Space& single_action_space() const override { return env_->single_action_space(); }
  absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed, const Struct& options,
                                          const std::vector<bool>& mask) override {
    return env_->Reset(seed, options, mask.empty() ? nullptr : &mask);
  }
  absl::StatusOr<VectorStepResult> Step(const Tensor& actions) override {
    return env_->Step(actions);
  }

 private:
  std::unique_ptr<envs::VectorEnv> env_;
};

// Makes `id` with its default kwargs, from every registered environment; aborts the test
// binary if it cannot (a broken fixture, not a test result).
inline std::unique_ptr<InProcessEnv> MakeInProcessEnv(const std::string& id) {
  envs::Registry registry;
  if (!envs::RegisterToyTextEnvs(registry).ok() || !envs::RegisterPhysicsEnvs(registry).ok()) {
    std::abort();
  }
  absl::StatusOr<std::unique_ptr<envs::Env>> env = registry.Make(id);
  if (!env.ok()) {
    std::fprintf(stderr, "Make(%s) failed: %s\n", id.c_str(), env.status().ToString().c_str());
    std::abort();
  }
  return std::make_unique<InProcessEnv>(*std::move(env));
}

// The mean greedy return over `episodes` episodes reset with seed, seed + 1, ...; -1e9 if a
// step fails.
inline double GreedyMean(client::Env& env, agents::Agent& agent, int episodes, uint64_t seed) {
  double total = 0.0;
  for (int k = 0; k < episodes; ++k) {
    Tensor observation = env.Reset(seed + k, {})->observation;
    while (true) {
      absl::StatusOr<StepResult> step = env.Step(agent.Act(observation, false));
      if (!step.ok()) return -1e9;
      total += step->reward;
      observation = step->observation;
      if (step->terminated || step->truncated) break;
    }
  }
  return total / episodes;
}

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_UNIT_TEST_ENVS_H_
