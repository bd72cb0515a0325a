// The values the Gym API hands back: what reset(), step() and render() return, and the
// transition model of a discrete environment (Gymnasium's env.unwrapped.P). Shared by the
// environments, the server and the client, so each side speaks the same vocabulary.
#ifndef GYMRPC_COMMON_GYM_TYPES_H_
#define GYMRPC_COMMON_GYM_TYPES_H_

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "common/tensor.h"
#include "common/value.h"

namespace gymrpc {

// reset() -> (observation, info).
struct ResetResult {
  Tensor observation;
  Struct info;
};

// step(action) -> (observation, reward, terminated, truncated, info). `terminated` is the end
// of the MDP (a goal or a failure); `truncated` is a cut from outside it (the time limit).
struct StepResult {
  Tensor observation;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  Struct info;
};

// How a vector environment restarts a copy whose episode ended (gymnasium.vector.AutoresetMode;
// the semantics are in envs/vector_env.h).
enum class AutoresetMode { kNextStep, kSameStep, kDisabled };

// A vector environment's reset(): the N copies' observations stacked into one tensor of shape
// (N, *single shape), and one info per copy (empty for a copy a reset mask left out).
struct VectorResetResult {
  Tensor observations;
  std::vector<Struct> infos;
};

// A vector environment's step(): per copy, what StepResult holds for one environment.
struct VectorStepResult {
  Tensor observations;  // (N, *single shape)
  std::vector<double> rewards;
  std::vector<bool> terminated;
  std::vector<bool> truncated;
  std::vector<Struct> infos;
};

// render(): text for "ansi", an (H, W, 3) uint8 image for "rgb_array".
using RenderFrame = std::variant<std::string, Tensor>;

// One possible outcome of taking an action in a state.
struct Transition {
  double probability = 0.0;
  int64_t next_state = 0;
  double reward = 0.0;
  bool terminated = false;

  friend bool operator==(const Transition&, const Transition&) = default;
};

// For every state s and action a, the outcomes of taking a in s: outcomes(s, a). States and
// actions are counted from 0 (the Discrete spaces' `start` is not added).
class TransitionModel {
 public:
  TransitionModel(int64_t num_states, int64_t num_actions)
      : num_states_(num_states),
        num_actions_(num_actions),
        outcomes_(static_cast<size_t>(num_states * num_actions)) {}

  int64_t num_states() const { return num_states_; }
  int64_t num_actions() const { return num_actions_; }
  const std::vector<Transition>& outcomes(int64_t state, int64_t action) const {
    return outcomes_[Index(state, action)];
  }
  std::vector<Transition>& mutable_outcomes(int64_t state, int64_t action) {
    return outcomes_[Index(state, action)];
  }

 private:
  size_t Index(int64_t state, int64_t action) const {
    return static_cast<size_t>(state * num_actions_ + action);
  }

  int64_t num_states_;
  int64_t num_actions_;
  std::vector<std::vector<Transition>> outcomes_;
};

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_GYM_TYPES_H_
