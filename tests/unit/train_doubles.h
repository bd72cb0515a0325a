// Doubles for the training loop's tests: a corridor environment whose start cell shows the
// seed, and an agent whose skill fades after some episodes (so keeping the best policy shows).
#ifndef GYMRPC_TESTS_UNIT_TRAIN_DOUBLES_H_
#define GYMRPC_TESTS_UNIT_TRAIN_DOUBLES_H_

#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "client_cpp/env.h"
#include "rl/agents/agent.h"

namespace gymrpc::testing {

// A corridor of `length` cells: action 1 moves right (+1 reward at the end, terminated),
// action 0 stays (0 reward). Truncated after `limit` steps. The start cell is the seed modulo 2,
// so evaluation seeds are visible in the returns.
class Corridor : public client::Env {
 public:
  Corridor(int length, int limit) : length_(length), limit_(limit) {}
  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct&) override {
    seeds.push_back(seed);
    position_ = seed ? static_cast<int64_t>(*seed % 2) : 0;
    steps_ = 0;
    return ResetResult{Tensor::Scalar(position_), {}};
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    ++steps_;
    position_ += action.AsInt64(0);
    const bool at_end = position_ >= length_ - 1;
    return StepResult{Tensor::Scalar(position_), at_end ? 1.0 : 0.0, at_end, steps_ >= limit_, {}};
  }
  absl::StatusOr<RenderFrame> Render() override { return RenderFrame(std::string()); }
  absl::Status Close() override { return absl::OkStatus(); }

  std::vector<std::optional<uint64_t>> seeds;

 private:
  int length_;
  int limit_;
  int64_t position_ = 0;
  int steps_ = 0;
  Space observation_space_ = Space::Discrete(100);
  Space action_space_ = Space::Discrete(2);
};

// Moves right while its "skill" lasts: good for the first `good_episodes` training episodes,
// then it only stays. Save/Load keep the skill, so the loop's best-policy keeping shows.
class FadingAgent : public agents::Agent {
 public:
  explicit FadingAgent(int good_episodes) : good_episodes_(good_episodes) {}
  Tensor Act(const Tensor&, bool) override { return Tensor::Scalar(int64_t{skilled_ ? 1 : 0}); }
  void Observe(const agents::Experience& experience) override { experiences.push_back(experience); }
  void EndEpisode() override {
    if (++episodes_ >= good_episodes_) skilled_ = false;
  }
  std::map<std::string, double> Metrics() const override { return {{"skill", skilled_ ? 1 : 0}}; }
  absl::Status Save(const std::string& path) const override {
    std::ofstream(path) << skilled_;
    return absl::OkStatus();
  }
  absl::Status Load(const std::string& path) override {
    std::ifstream(path) >> skilled_;
    return absl::OkStatus();
  }

  std::vector<agents::Experience> experiences;

 private:
  int good_episodes_;
  int episodes_ = 0;
  bool skilled_ = true;
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_UNIT_TRAIN_DOUBLES_H_
