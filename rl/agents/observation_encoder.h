// ObservationEncoder: how the neural agents (DQN, DDPG, TD3, SAC) turn an observation into their
// networks' input vector. Discrete observations become one-hot vectors; Box observations their
// values, optionally rescaled by the space's bounds.
//
// Rescaling ("bounds") matters when a Box mixes magnitudes: Elevator-v0 observes metres of
// shaft (0 to 12), constant torque limits of -50 and 50 and a gear ratio of 20 next to
// velocities near 1, and the large constant inputs saturate a freshly initialised network. Each
// element with finite bounds low < high is mapped affinely onto [-1, 1] (values outside the
// bounds stay outside); one with low == high is a constant and becomes 0; one with an infinite
// bound is left as it is. It needs no statistics, so a saved policy needs nothing beyond its
// spaces and this setting (unlike a running normalisation such as Stable-Baselines3's
// VecNormalize).
//
// Hyperparameter (gymrpc-train flag, every neural agent):
//   observation_scaling   none   none or bounds
#ifndef GYMRPC_RL_AGENTS_OBSERVATION_ENCODER_H_
#define GYMRPC_RL_AGENTS_OBSERVATION_ENCODER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/hyperparameters.h"

namespace gymrpc::agents {

enum class ObservationScaling { kNone, kBounds };

// Reads the observation_scaling hyperparameter.
ObservationScaling ReadObservationScaling(Hyperparameters& hyperparameters);
// "none" or "bounds", as the hyperparameter spells it.
std::string ObservationScalingName(ObservationScaling scaling);

class ObservationEncoder {
 public:
  // InvalidArgument unless `space` is a Box or a Discrete space.
  static absl::StatusOr<ObservationEncoder> Make(const Space& space, ObservationScaling scaling);

  // The length of the input vector (Box: its elements; Discrete: n).
  int size() const { return size_; }
  ObservationScaling scaling() const { return scaling_; }
  // Writes the encoding of `observation` (an element of the space) to out[0 .. size()).
  void Encode(const Tensor& observation, float* out) const;

 private:
  ObservationEncoder() = default;

  ObservationScaling scaling_ = ObservationScaling::kNone;
  bool one_hot_ = false;
  int64_t start_ = 0;  // Discrete: the first value
  int size_ = 0;
  // Box: out[i] = (x[i] - offset_[i]) * scale_[i].
  std::vector<double> offset_;
  std::vector<double> scale_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_OBSERVATION_ENCODER_H_
