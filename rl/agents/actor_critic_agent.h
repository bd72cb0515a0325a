// ActorCriticAgent: what the off-policy actor-critic agents for continuous actions (DDPG, TD3,
// SAC) share, as Stable-Baselines3's OffPolicyAlgorithm does: Box actions with finite bounds,
// acted, replayed and fed to the critics in the scaled space [-1, 1]^m (action_scaling.h); Box
// or Discrete (one-hot) observations (observation_encoder.h); a replay buffer sampled uniformly
// (replay_buffer.h); uniformly random actions for the first learning_starts steps, then the
// agent's policy; and every train_frequency steps after learning_starts, gradient_steps updates
// on sampled batches (TrainOnBatch, the agent's own). Only termination stops a bootstrap: a
// transition cut by a time limit keeps its next observation's value.
//
// Hyperparameters (gymrpc-train flags) every one of them reads, defaults per agent:
//   observation_scaling    none or bounds (observation_encoder.h)
//   hidden                 hidden sizes of actor and critics, any number of layers ("400,300")
//   activation             relu or tanh (hidden layers)
//   actor_learning_rate    Adam
//   critic_learning_rate   Adam
//   discount
//   tau                    Polyak step of the target networks per target update
//   buffer_size
//   batch_size
//   learning_starts        uniform random actions and no training before
//   train_frequency        train every this many steps
//   gradient_steps         updates per training
#ifndef GYMRPC_RL_AGENTS_ACTOR_CRITIC_AGENT_H_
#define GYMRPC_RL_AGENTS_ACTOR_CRITIC_AGENT_H_

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "common/rng.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/action_scaling.h"
#include "rl/agents/agent.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/observation_encoder.h"
#include "rl/agents/replay_buffer.h"
#include "rl/nn/activation.h"
#include "rl/nn/mlp.h"

namespace gymrpc::agents {

struct ActorCriticConfig {
  ObservationScaling observation_scaling = ObservationScaling::kNone;
  std::vector<int> hidden = {64, 64};
  nn::Activation activation = nn::Activation::kRelu;
  double actor_learning_rate = 1e-3;
  double critic_learning_rate = 1e-3;
  double discount = 0.99;
  double tau = 0.005;
  int64_t buffer_size = 100000;
  int batch_size = 256;
  int64_t learning_starts = 1000;
  int64_t train_frequency = 1;
  int64_t gradient_steps = 1;
};

// Reads the fields above into `config`, whose values are the defaults (parse errors go to
// `hyperparameters`' Finish()).
void ReadActorCriticConfig(Hyperparameters& hyperparameters, ActorCriticConfig* config);

// InvalidArgument, naming `agent`, for a setting out of range.
absl::Status ValidateActorCriticConfig(const ActorCriticConfig& config, const std::string& agent);

// An actor of config's hidden layers from input_size inputs to output_size outputs.
nn::MlpConfig ActorMlpConfig(const ActorCriticConfig& config, int input_size, int output_size,
                             nn::Activation output_activation);
// A critic Q(s, u) of config's hidden layers on [observation; u], with one linear output.
nn::MlpConfig CriticMlpConfig(const ActorCriticConfig& config, int input_size, int action_size);

class ActorCriticAgent : public Agent {
 public:
  Tensor Act(const Tensor& observation, bool explore) final;
  void Observe(const Experience& experience) final;

  // One update on `batch` (actions in the scaled space).
  virtual void TrainOnBatch(const ReplayBuffer::Batch& batch) = 0;

  // low + (u + 1) / 2 * (high - low), elementwise, and its inverse (action_scaling.h).
  void ScaleAction(const float* u, double* action) const { scaling_.ToEnv(u, action); }
  void UnscaleAction(const Tensor& action, float* u) const { scaling_.FromEnv(action, u); }

  const ReplayBuffer& replay_buffer() const { return buffer_; }
  int64_t steps() const { return steps_; }

 protected:
  ActorCriticAgent(Space observation_space, Space action_space, const ActorCriticConfig& config,
                   ObservationEncoder encoder, BoxActionScaling scaling, uint64_t seed);

  // u (action_size) <- the policy's action in the scaled space for the encoded observation
  // `input` (input_size), exploring or greedy; exploration draws from explore_rng().
  virtual void PolicyAction(const Eigen::VectorXf& input, bool explore, Eigen::VectorXf* u) = 0;

  // The fields an agent file must match to be loaded: the spaces and the observation scaling.
  std::map<std::string, std::string> FileFields() const;

  int input_size() const { return input_size_; }
  int action_size() const { return action_size_; }
  Rng& explore_rng() { return explore_rng_; }
  // For Load.
  void set_steps(int64_t steps) { steps_ = steps; }

 private:
  Space observation_space_;
  Space action_space_;
  ActorCriticConfig config_;
  ObservationEncoder encoder_;
  BoxActionScaling scaling_;
  int input_size_;
  int action_size_;
  ReplayBuffer buffer_;
  Rng explore_rng_;
  Rng sample_rng_;
  int64_t steps_ = 0;

  // Preallocated work.
  ReplayBuffer::Batch batch_;
  Eigen::VectorXf act_input_;
  Eigen::VectorXf act_u_;
  Eigen::VectorXf obs_buf_;
  Eigen::VectorXf next_obs_buf_;
  Eigen::VectorXf u_buf_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_ACTOR_CRITIC_AGENT_H_
