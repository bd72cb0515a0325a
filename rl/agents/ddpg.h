// DDPG: deep deterministic policy gradient (Lillicrap et al. 2016), as Stable-Baselines3's DDPG
// (TD3 without the twin critics, target smoothing and delay). Box actions only, with finite
// bounds; Box or Discrete (one-hot) observations (observation_encoder.h).
//
// The actor mu(s) is an MLP with a tanh output u in [-1, 1]^m; the environment gets
//   a = low + (u + 1) / 2 * (high - low).
// Replay, critic input and exploration noise all live in the scaled space u, as in SB3. The
// critic Q(s, u) is an MLP on [observation; u]. Each update, on a uniformly sampled batch:
//   y           = r + discount * (1 - terminated) * Q_target(s', mu_target(s'))
//   critic loss = mean (Q(s, u) - y)^2                        (Adam, critic_learning_rate)
//   actor loss  = -mean Q(s, mu(s)), its gradient dQ/du taken through the critic's input
//                 gradient (the action rows) into the actor   (Adam, actor_learning_rate)
//   targets     <- tau * online + (1 - tau) * targets (both networks)
// Only termination stops the bootstrap (a time-limit truncation still bootstraps).
//
// Exploration: uniform u for the first learning_starts steps, then
// u = clip(mu(s) + noise, -1, 1) with the noise of action_noise.h (reset at each episode end).
//
// Hyperparameters (gymrpc-train flags):
//   observation_scaling    none     none or bounds (observation_encoder.h)
//   hidden                 64,64    hidden sizes of actor and critic (SB3: 400,300)
//   activation             relu     relu or tanh (hidden layers)
//   actor_learning_rate    1e-3
//   critic_learning_rate   1e-3
//   discount               0.99
//   tau                    0.005    Polyak step of the target networks per update
//   buffer_size            100000
//   batch_size             256
//   learning_starts        1000     uniform random actions and no training before
//   train_frequency        1        train every this many steps
//   gradient_steps         1        updates per training
//   noise, noise_sigma, noise_theta, noise_dt, noise_scale*   see action_noise.h
//
// Metrics: "noise_scale", "critic_loss", "actor_loss" and "q" (means over the last 100 updates;
// q is the batch mean of Q(s, mu(s))), "steps".
//
// Save writes an agent file (agent_file.h) of kind "ddpg" with the spaces, the observation scaling,
// the step count, the actor and the critic; Load checks them and copies both into the targets.
#ifndef GYMRPC_RL_AGENTS_DDPG_H_
#define GYMRPC_RL_AGENTS_DDPG_H_

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/rng.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/action_noise.h"
#include "rl/agents/agent.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/observation_encoder.h"
#include "rl/agents/replay_buffer.h"
#include "rl/nn/adam.h"
#include "rl/nn/mlp.h"

namespace gymrpc::agents {

// The actor's loss -mean_j Q(s_j, mu(s_j)) for observations (k x batch); adds its gradient with
// respect to the actor's parameters to actor.Gradients() (the critic's are left alone: only its
// input gradient is used). critic_input ((k + m) x batch) and grad_q (1 x batch) are work
// matrices, resized when needed.
template <typename T>
T DdpgActorLoss(nn::BasicMlp<T>& actor, nn::BasicMlp<T>& critic,
                const Eigen::Ref<const nn::MatrixX<T>>& observations, nn::MatrixX<T>* critic_input,
                nn::MatrixX<T>* grad_q) {
  const Eigen::Index k = observations.rows();
  const Eigen::Index b = observations.cols();
  const auto u = *actor.Forward(observations);
  const Eigen::Index m = u.rows();
  if (critic_input->rows() != k + m || critic_input->cols() != b) critic_input->resize(k + m, b);
  critic_input->topRows(k) = observations;
  critic_input->bottomRows(m) = u;
  const auto q = *critic.Forward(*critic_input);
  const T loss = -q.mean();
  if (grad_q->rows() != 1 || grad_q->cols() != b) grad_q->resize(1, b);
  grad_q->setConstant(T(-1) / static_cast<T>(b));
  const auto grad_input = *critic.InputGradient(*grad_q);
  (void)actor.Backward(grad_input.bottomRows(m));
  return loss;
}

struct DdpgConfig {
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
  ActionNoiseConfig noise;
};

// Reads every field (the names above), then hyperparameters.Finish().
absl::StatusOr<DdpgConfig> ReadDdpgConfig(Hyperparameters& hyperparameters);

class DdpgAgent final : public Agent {
 public:
  // InvalidArgument for an action space that is not a Box with finite bounds, an observation
  // space that is neither Box nor Discrete, or bad settings.
  static absl::StatusOr<std::unique_ptr<DdpgAgent>> Make(const Space& observation_space,
                                                         const Space& action_space,
                                                         Hyperparameters& hyperparameters,
                                                         uint64_t seed);
  static absl::StatusOr<std::unique_ptr<DdpgAgent>> Make(const Space& observation_space,
                                                         const Space& action_space,
                                                         const DdpgConfig& config, uint64_t seed);

  Tensor Act(const Tensor& observation, bool explore) override;
  void Observe(const Experience& experience) override;
  void EndEpisode() override;
  std::map<std::string, double> Metrics() const override;
  absl::Status Save(const std::string& path) const override;
  absl::Status Load(const std::string& path) override;

  // One critic, actor and target update on `batch` (actions in the scaled space).
  void TrainOnBatch(const ReplayBuffer::Batch& batch);
  // low + (u + 1) / 2 * (high - low), elementwise, and its inverse.
  void ScaleAction(const float* u, double* action) const;
  void UnscaleAction(const Tensor& action, float* u) const;

  nn::Mlp& actor() { return actor_; }
  nn::Mlp& critic() { return critic_; }
  nn::Mlp& actor_target() { return actor_target_; }
  nn::Mlp& critic_target() { return critic_target_; }
  const ActionNoise& noise() const { return noise_; }
  const ReplayBuffer& replay_buffer() const { return buffer_; }
  int64_t steps() const { return steps_; }

 private:
  DdpgAgent(Space observation_space, Space action_space, const DdpgConfig& config,
            ObservationEncoder encoder, nn::Mlp actor, nn::Mlp critic, nn::Adam actor_adam,
            nn::Adam critic_adam, ActionNoise noise, uint64_t seed);
  std::map<std::string, std::string> FileFields() const;

  Space observation_space_;
  Space action_space_;
  DdpgConfig config_;
  ObservationEncoder encoder_;
  int input_size_;
  int action_size_;
  nn::Mlp actor_;
  nn::Mlp critic_;
  nn::Mlp actor_target_;
  nn::Mlp critic_target_;
  nn::Adam actor_adam_;
  nn::Adam critic_adam_;
  ActionNoise noise_;
  ReplayBuffer buffer_;
  Rng explore_rng_;
  Rng sample_rng_;
  int64_t steps_ = 0;

  // Preallocated work.
  ReplayBuffer::Batch batch_;
  Eigen::VectorXf act_input_;
  Eigen::VectorXf act_u_;
  Eigen::VectorXf noise_buf_;
  std::vector<double> act_action_;
  Eigen::VectorXf obs_buf_;
  Eigen::VectorXf next_obs_buf_;
  Eigen::VectorXf u_buf_;
  Eigen::MatrixXf critic_input_;
  Eigen::RowVectorXf targets_;
  Eigen::RowVectorXf loss_grad_;
  Eigen::MatrixXf grad_q_;

  static constexpr int kRecent = 100;
  std::vector<double> recent_critic_loss_;
  std::vector<double> recent_actor_loss_;
  int recent_next_ = 0;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_DDPG_H_
