// TD3: twin delayed deep deterministic policy gradient (Fujimoto et al. 2018, "Addressing
// Function Approximation Error in Actor-Critic Methods"), as Stable-Baselines3's TD3. DDPG
// (ddpg.h) with three changes against the critic's overestimation: twin critics whose minimum
// is the target, target policy smoothing, and delayed actor and target updates. Box actions
// with finite bounds; Box or Discrete (one-hot) observations; spaces, replay, warm-up and the
// training schedule of every actor-critic agent (actor_critic_agent.h); the actor, its action
// scale and its exploration noise are DDPG's (deterministic_policy.h, action_noise.h).
//
// In the scaled action space, with u(s) = clip(action_scale * mu(s), -1, 1), each update on a
// uniformly sampled batch:
//   eps         = clip(N(0, target_policy_noise^2), -target_noise_clip, target_noise_clip)
//   u'          = clip(u_target(s') + eps, -1, 1)                 (target policy smoothing)
//   y           = r + discount * (1 - terminated) * min(Q1_target(s', u'), Q2_target(s', u'))
//   critic loss = mean (Q1(s, u) - y)^2 + mean (Q2(s, u) - y)^2   (Adam, critic_learning_rate)
// and on every policy_delay-th update (the 2nd, 4th, ... with the default 2), after the critics:
//   actor loss  = -mean Q1(s, u(s))      (DdpgActorLoss; Adam, actor_learning_rate)
//   targets     <- tau * online + (1 - tau) * targets   (actor and both critics)
// Only termination stops the bootstrap.
//
// Hyperparameters (gymrpc-train flags; actor_critic_agent.h and ddpg.h describe the shared ones):
//   observation_scaling    none
//   hidden                 64,64    (SB3: 400,300)
//   activation             relu
//   actor_learning_rate    1e-3
//   critic_learning_rate   1e-3
//   discount               0.99
//   tau                    0.005
//   buffer_size            100000
//   batch_size             256
//   learning_starts        1000     (SB3: 100)
//   train_frequency        1
//   gradient_steps         1
//   action_scale           1        as DDPG's
//   noise, noise_sigma, noise_theta, noise_dt, noise_scale*   exploration, action_noise.h
//   policy_delay           2        critic updates per actor and target update
//   target_policy_noise    0.2      standard deviation of the smoothing noise (scaled space)
//   target_noise_clip      0.5      its bound
//
// Metrics: "noise_scale", "critic_loss" (the sum of both critics' losses) and "actor_loss" and
// "q" (means over the last 100 critic or actor updates; q is the batch mean of Q1(s, u(s))),
// "steps".
//
// Save writes an agent file of kind "td3" with the spaces, the observation scaling, the action
// scale, the step count, the actor and both critics; Load checks them and copies the networks
// into the targets; a failed Load changes nothing.
#ifndef GYMRPC_RL_AGENTS_TD3_H_
#define GYMRPC_RL_AGENTS_TD3_H_

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/rng.h"
#include "common/space.h"
#include "rl/agents/action_noise.h"
#include "rl/agents/actor_critic_agent.h"
#include "rl/agents/ddpg.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/recent_mean.h"
#include "rl/agents/replay_buffer.h"
#include "rl/nn/adam.h"
#include "rl/nn/mlp.h"

namespace gymrpc::agents {

struct Td3Config : DdpgConfig {
  int64_t policy_delay = 2;
  double target_policy_noise = 0.2;
  double target_noise_clip = 0.5;
};

// Reads every field (the names above), then hyperparameters.Finish().
absl::StatusOr<Td3Config> ReadTd3Config(Hyperparameters& hyperparameters);

class Td3Agent final : public ActorCriticAgent {
 public:
  // InvalidArgument for an action space that is not a Box with finite bounds, an observation
  // space that is neither Box nor Discrete, or bad settings.
  static absl::StatusOr<std::unique_ptr<Td3Agent>> Make(const Space& observation_space,
                                                        const Space& action_space,
                                                        Hyperparameters& hyperparameters,
                                                        uint64_t seed);
  static absl::StatusOr<std::unique_ptr<Td3Agent>> Make(const Space& observation_space,
                                                        const Space& action_space,
                                                        const Td3Config& config, uint64_t seed);

  void EndEpisode() override;
  std::map<std::string, double> Metrics() const override;
  absl::Status Save(const std::string& path) const override;
  absl::Status Load(const std::string& path) override;

  // One update on `batch` with smoothing noise drawn from the agent's own stream.
  void TrainOnBatch(const ReplayBuffer::Batch& batch) override;
  // The same with the smoothing noise before its clip given (action_size x batch): for tests.
  void TrainOnBatch(const ReplayBuffer::Batch& batch, const Eigen::MatrixXf& target_noise);
  // The targets y (1 x batch) of a batch for the unclipped smoothing noise `target_noise`.
  void ComputeTargets(const ReplayBuffer::Batch& batch, const Eigen::MatrixXf& target_noise,
                      Eigen::RowVectorXf* targets);

  nn::Mlp& actor() { return actor_; }
  nn::Mlp& critic1() { return critic1_; }
  nn::Mlp& critic2() { return critic2_; }
  nn::Mlp& actor_target() { return actor_target_; }
  nn::Mlp& critic1_target() { return critic1_target_; }
  nn::Mlp& critic2_target() { return critic2_target_; }
  const Td3Config& config() const { return config_; }
  // Critic updates so far (the delay counts them).
  int64_t updates() const { return updates_; }

 private:
  Td3Agent(const Space& observation_space, const Space& action_space, const Td3Config& config,
           ObservationEncoder encoder, BoxActionScaling scaling, nn::Mlp actor, nn::Mlp critic1,
           nn::Mlp critic2, nn::Adam actor_adam, nn::Adam critic1_adam, nn::Adam critic2_adam,
           ActionNoise noise, uint64_t seed);

  void PolicyAction(const Eigen::VectorXf& input, bool explore, Eigen::VectorXf* u) override;
  // Critic i's regression onto targets_ on critic_input_ (the batch's observations and actions);
  // returns its loss.
  float UpdateCritic(nn::Mlp& critic, nn::Adam& adam);

  Td3Config config_;
  nn::Mlp actor_;
  nn::Mlp critic1_;
  nn::Mlp critic2_;
  nn::Mlp actor_target_;
  nn::Mlp critic1_target_;
  nn::Mlp critic2_target_;
  nn::Adam actor_adam_;
  nn::Adam critic1_adam_;
  nn::Adam critic2_adam_;
  ActionNoise noise_;
  Rng target_noise_rng_;
  int64_t updates_ = 0;

  // Preallocated work.
  Eigen::VectorXf noise_buf_;
  Eigen::MatrixXf target_noise_;
  Eigen::MatrixXf critic_input_;
  Eigen::RowVectorXf targets_;
  Eigen::RowVectorXf loss_grad_;
  Eigen::MatrixXf grad_q_;

  RecentMean recent_critic_loss_;
  RecentMean recent_actor_loss_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_TD3_H_
