// DDPG: deep deterministic policy gradient (Lillicrap et al. 2016), as Stable-Baselines3's DDPG
// (TD3 without the twin critics, target smoothing and delay; td3.h). Box actions with finite
// bounds; Box or Discrete (one-hot) observations. Spaces, replay, warm-up and the training
// schedule are those of every actor-critic agent (actor_critic_agent.h).
//
// The actor mu(s) is an MLP with a tanh output in [-1, 1]^m, and the policy's action in the
// scaled space is u(s) = clip(action_scale * mu(s), -1, 1); the environment gets
//   a = low + (u + 1) / 2 * (high - low).
// Replay, critic input and exploration noise all live in the scaled space u, as in SB3. The
// critic Q(s, u) is an MLP on [observation; u]. Each update, on a uniformly sampled batch:
//   y           = r + discount * (1 - terminated) * Q_target(s', u_target(s'))
//   critic loss = mean (Q(s, u) - y)^2                        (Adam, critic_learning_rate)
//   actor loss  = -mean Q(s, u(s)), its gradient dQ/du taken through the critic's input
//                 gradient (the action rows) into the actor, zero where the action scale clips
//                 (DdpgActorLoss, deterministic_policy.h)       (Adam, actor_learning_rate)
//   targets     <- tau * online + (1 - tau) * targets (both networks)
//
// Scaling action. action_scale (1 by default, which changes nothing) multiplies the actor's tanh
// output before the clip to [-1, 1], so a scale above 1 makes the policy saturate at the action
// bounds sooner, as a bang-bang controller would. This is how we read the hyperparameter
// "Scaling Action" that *Reinforcement Learning for Control of Mechatronic Systems* (master's
// thesis, Università Politecnica delle Marche, with Siemens Digital Industries Software) sweeps
// over 1.00, 1.78, 3.16, 5.62 and 9.77 in section 3.2.4.
//
// Exploration: uniform u for the first learning_starts steps, then u = clip(u(s) + noise, -1, 1)
// with the noise of action_noise.h (reset at each episode end), whose scale may decay per step.
// The same section's "initial noise level" is noise_sigma (the noise's standard deviation at
// step 0, in units of half the action range; noise_scale stays 1) and its "decay noise level"
// is noise_scale_decay with noise_scale_schedule=exponential: the noise is multiplied by
// exp(-noise_scale_decay * t) at step t, down to noise_scale_min. A decay given as a factor
// (1 - d) per step is noise_scale_decay = -ln(1 - d), about d for small d.
//
// Hyperparameters (gymrpc-train flags; actor_critic_agent.h describes the shared ones):
//   observation_scaling    none
//   hidden                 64,64    (SB3: 400,300)
//   activation             relu
//   actor_learning_rate    1e-3
//   critic_learning_rate   1e-3
//   discount               0.99
//   tau                    0.005    Polyak step of the target networks per update
//   buffer_size            100000
//   batch_size             256
//   learning_starts        1000
//   train_frequency        1
//   gradient_steps         1
//   action_scale           1        > 0: u = clip(action_scale * tanh(.), -1, 1)
//   noise, noise_sigma, noise_theta, noise_dt, noise_scale*   see action_noise.h
//
// Metrics: "noise_scale", "critic_loss", "actor_loss" and "q" (means over the last 100 updates;
// q is the batch mean of Q(s, u(s))), "steps".
//
// Save writes an agent file (agent_file.h) of kind "ddpg" with the spaces, the observation
// scaling, the action scale, the step count, the actor and the critic; Load checks them (a file
// without an action scale has 1) and copies both into the targets; a failed Load changes
// nothing.
#ifndef GYMRPC_RL_AGENTS_DDPG_H_
#define GYMRPC_RL_AGENTS_DDPG_H_

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/space.h"
#include "rl/agents/action_noise.h"
#include "rl/agents/actor_critic_agent.h"
#include "rl/agents/deterministic_policy.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/recent_mean.h"
#include "rl/agents/replay_buffer.h"
#include "rl/nn/adam.h"
#include "rl/nn/mlp.h"

namespace gymrpc::agents {

struct DdpgConfig : ActorCriticConfig {
  double action_scale = 1.0;
  ActionNoiseConfig noise;
};

// Reads every field (the names above) into `config`, whose values are the defaults, without
// Finish() (TD3 reads these and its own).
void ReadDdpgFields(Hyperparameters& hyperparameters, DdpgConfig* config);
// Reads every field, then hyperparameters.Finish().
absl::StatusOr<DdpgConfig> ReadDdpgConfig(Hyperparameters& hyperparameters);

// InvalidArgument unless action_scale is > 0 and finite.
absl::Status ValidateActionScale(double action_scale);
// The agent file field of the action scale, and the check of a loaded file's (absent: 1).
std::string ActionScaleField(double action_scale);
absl::Status CheckActionScaleField(const std::map<std::string, std::string>& fields,
                                   double action_scale, const std::string& path);

class DdpgAgent final : public ActorCriticAgent {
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

  void EndEpisode() override;
  std::map<std::string, double> Metrics() const override;
  absl::Status Save(const std::string& path) const override;
  absl::Status Load(const std::string& path) override;

  // One critic, actor and target update on `batch` (actions in the scaled space).
  void TrainOnBatch(const ReplayBuffer::Batch& batch) override;

  nn::Mlp& actor() { return actor_; }
  nn::Mlp& critic() { return critic_; }
  nn::Mlp& actor_target() { return actor_target_; }
  nn::Mlp& critic_target() { return critic_target_; }
  const ActionNoise& noise() const { return noise_; }
  const DdpgConfig& config() const { return config_; }

 private:
  DdpgAgent(const Space& observation_space, const Space& action_space, const DdpgConfig& config,
            ObservationEncoder encoder, BoxActionScaling scaling, nn::Mlp actor, nn::Mlp critic,
            nn::Adam actor_adam, nn::Adam critic_adam, ActionNoise noise, uint64_t seed);

  void PolicyAction(const Eigen::VectorXf& input, bool explore, Eigen::VectorXf* u) override;

  DdpgConfig config_;
  nn::Mlp actor_;
  nn::Mlp critic_;
  nn::Mlp actor_target_;
  nn::Mlp critic_target_;
  nn::Adam actor_adam_;
  nn::Adam critic_adam_;
  ActionNoise noise_;

  // Preallocated work.
  Eigen::VectorXf noise_buf_;
  Eigen::MatrixXf critic_input_;
  Eigen::RowVectorXf targets_;
  Eigen::RowVectorXf loss_grad_;
  Eigen::MatrixXf grad_q_;

  RecentMean recent_critic_loss_;
  RecentMean recent_actor_loss_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_DDPG_H_
