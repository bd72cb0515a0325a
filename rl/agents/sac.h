// SAC: soft actor-critic (Haarnoja et al. 2018, "Soft Actor-Critic Algorithms and
// Applications"), as Stable-Baselines3's SAC. Box actions with finite bounds; Box or Discrete
// (one-hot) observations; spaces, replay, warm-up and the training schedule of every
// actor-critic agent (actor_critic_agent.h).
//
// The actor is an MLP with 2m linear outputs, the mean and log standard deviation of a Gaussian
// squashed by tanh into the scaled action space (squashed_gaussian.h): u ~ pi(. | s). Twin
// critics Q1, Q2 on [observation; u] have Polyak targets; there is no actor target. With
// alpha = exp(log_alpha), each update on a uniformly sampled batch, as SB3 orders it:
//   u' ~ pi(. | s')   (reparameterised)
//   y           = r + discount * (1 - terminated) *
//                 (min(Q1_target(s', u'), Q2_target(s', u')) - alpha log pi(u' | s'))
//   critic loss = (mean (Q1(s, u) - y)^2 + mean (Q2(s, u) - y)^2) / 2   (critic_learning_rate)
//   u~ = tanh(mean(s) + std(s) eps), eps ~ N(0, I)   (the gradient flows through eps and tanh)
//   actor loss  = mean (alpha log pi(u~ | s) - min(Q1(s, u~), Q2(s, u~)))   (the critics just
//                 updated; SacActorLoss; actor_learning_rate)
//   alpha loss  = -mean log_alpha * (log pi(u~ | s) + target_entropy)       (ent_coef=auto:
//                 Adam on log_alpha, ent_coef_learning_rate; alpha above is the value before)
//   targets     <- tau * critics + (1 - tau) * targets, every target_update_interval updates
// Only termination stops the bootstrap. Exploring, the agent samples u ~ pi(. | s); greedy, it
// takes tanh(mean(s)).
//
// Hyperparameters (gymrpc-train flags; actor_critic_agent.h describes the shared ones):
//   observation_scaling      none
//   hidden                   64,64     (SB3: 256,256)
//   activation               relu
//   actor_learning_rate      3e-4
//   critic_learning_rate     3e-4
//   discount                 0.99
//   tau                      0.005
//   buffer_size              100000
//   batch_size               256
//   learning_starts          1000      (SB3: 100)
//   train_frequency          1
//   gradient_steps           1
//   ent_coef                 auto      auto (learned) or a fixed alpha >= 0
//   ent_coef_initial         1         with auto: the initial alpha (SB3's auto_X)
//   ent_coef_learning_rate   actor's   with auto: Adam on log_alpha (SB3: one rate for all)
//   target_entropy           auto      with auto: auto (-dim(A), SB3's) or a number
//   target_update_interval   1         updates between target updates
// (the three "with auto" flags are read only with ent_coef=auto: given with a fixed alpha they
// are unknown flags, an error).
//
// Metrics: "ent_coef" (alpha now), "critic_loss", "actor_loss" and "entropy" (means over the
// last 100 updates; entropy is the batch mean of -log pi(u~ | s)), "steps".
//
// Save writes an agent file of kind "sac" with the spaces, the observation scaling, the step
// count, log_alpha, the actor and both critics; Load checks them, copies the critics into the
// targets and, with ent_coef=auto, resumes log_alpha; a failed Load changes nothing.
#ifndef GYMRPC_RL_AGENTS_SAC_H_
#define GYMRPC_RL_AGENTS_SAC_H_

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/rng.h"
#include "common/space.h"
#include "rl/agents/actor_critic_agent.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/recent_mean.h"
#include "rl/agents/replay_buffer.h"
#include "rl/agents/squashed_gaussian.h"
#include "rl/nn/adam.h"
#include "rl/nn/mlp.h"

namespace gymrpc::agents {

// Work matrices of SacActorLoss, resized when needed.
template <typename T>
struct SacActorWork {
  nn::MatrixX<T> actions;       // m x batch
  RowVectorX<T> log_prob;       // 1 x batch: log pi(actions | s), for the entropy coefficient
  nn::MatrixX<T> critic_input;  // (k + m) x batch
  RowVectorX<T> q1;
  RowVectorX<T> grad_q1;
  RowVectorX<T> grad_q2;
  nn::MatrixX<T> grad_actions;  // m x batch
  RowVectorX<T> grad_log_prob;  // 1 x batch
  nn::MatrixX<T> grad_out;      // 2m x batch
};

// SAC's actor loss mean_j (alpha log pi(u_j | s_j) - min(Q1, Q2)(s_j, u_j)) with the
// reparameterised u_j = tanh(mean(s_j) + std(s_j) noise_j) for observations (k x batch) and
// standard normal `noise` (m x batch); adds its gradient with respect to the actor's parameters
// to actor.Gradients() (the critics' are left alone: only their input gradients are used; the
// minimum's gradient goes to the lower critic, the first on a tie).
template <typename T>
T SacActorLoss(nn::BasicMlp<T>& actor, nn::BasicMlp<T>& critic1, nn::BasicMlp<T>& critic2,
               const Eigen::Ref<const nn::MatrixX<T>>& observations,
               const Eigen::Ref<const nn::MatrixX<T>>& noise, T alpha, SacActorWork<T>* work) {
  const Eigen::Index k = observations.rows();
  const Eigen::Index b = observations.cols();
  const Eigen::Index m = noise.rows();
  const auto out = *actor.Forward(observations);
  SquashedGaussianSample<T>(out, noise, &work->actions, &work->log_prob);
  nn::MatrixX<T>& input = work->critic_input;
  if (input.rows() != k + m || input.cols() != b) input.resize(k + m, b);
  input.topRows(k) = observations;
  input.bottomRows(m) = work->actions;
  work->q1 = critic1.Forward(input)->row(0);
  const auto q2 = *critic2.Forward(input);
  const T inverse_batch = T(1) / static_cast<T>(b);
  work->grad_q1.resize(b);
  work->grad_q2.resize(b);
  T loss = T(0);
  for (Eigen::Index j = 0; j < b; ++j) {
    const bool first = work->q1(j) <= q2(0, j);
    loss += alpha * work->log_prob(j) - (first ? work->q1(j) : q2(0, j));
    work->grad_q1(j) = first ? -inverse_batch : T(0);
    work->grad_q2(j) = first ? T(0) : -inverse_batch;
  }
  work->grad_actions = critic1.InputGradient(work->grad_q1)->bottomRows(m);
  work->grad_actions += critic2.InputGradient(work->grad_q2)->bottomRows(m);
  work->grad_log_prob.setConstant(b, alpha * inverse_batch);
  SquashedGaussianBackward<T>(out, noise, work->actions, work->grad_actions, work->grad_log_prob,
                              &work->grad_out);
  (void)actor.Backward(work->grad_out);
  return loss * inverse_batch;
}

struct SacConfig : ActorCriticConfig {
  SacConfig() {
    actor_learning_rate = 3e-4;
    critic_learning_rate = 3e-4;
  }
  // ent_coef=auto: alpha is learned from ent_coef (its initial value); otherwise fixed at it.
  bool learn_ent_coef = true;
  double ent_coef = 1.0;
  double ent_coef_learning_rate = 3e-4;
  // Unset: -dim(A).
  std::optional<double> target_entropy;
  int64_t target_update_interval = 1;
};

// Reads every field (the names above), then hyperparameters.Finish().
absl::StatusOr<SacConfig> ReadSacConfig(Hyperparameters& hyperparameters);

class SacAgent final : public ActorCriticAgent {
 public:
  // InvalidArgument for an action space that is not a Box with finite bounds, an observation
  // space that is neither Box nor Discrete, or bad settings.
  static absl::StatusOr<std::unique_ptr<SacAgent>> Make(const Space& observation_space,
                                                        const Space& action_space,
                                                        Hyperparameters& hyperparameters,
                                                        uint64_t seed);
  static absl::StatusOr<std::unique_ptr<SacAgent>> Make(const Space& observation_space,
                                                        const Space& action_space,
                                                        const SacConfig& config, uint64_t seed);

  std::map<std::string, double> Metrics() const override;
  absl::Status Save(const std::string& path) const override;
  absl::Status Load(const std::string& path) override;

  // One update on `batch` with normal draws from the agent's own stream (first those of the
  // observations, then those of the next observations).
  void TrainOnBatch(const ReplayBuffer::Batch& batch) override;
  // The same with the standard normal draws given (action_size x batch each): for tests.
  void TrainOnBatch(const ReplayBuffer::Batch& batch, const Eigen::MatrixXf& noise,
                    const Eigen::MatrixXf& next_noise);
  // The targets y (1 x batch) of a batch for the draws `next_noise` of the next actions.
  void ComputeTargets(const ReplayBuffer::Batch& batch, const Eigen::MatrixXf& next_noise,
                      Eigen::RowVectorXf* targets);

  // alpha, now.
  double ent_coef() const;
  double target_entropy() const { return target_entropy_; }
  nn::Mlp& actor() { return actor_; }
  nn::Mlp& critic1() { return critic1_; }
  nn::Mlp& critic2() { return critic2_; }
  nn::Mlp& critic1_target() { return critic1_target_; }
  nn::Mlp& critic2_target() { return critic2_target_; }
  const SacConfig& config() const { return config_; }
  int64_t updates() const { return updates_; }

 private:
  SacAgent(const Space& observation_space, const Space& action_space, const SacConfig& config,
           ObservationEncoder encoder, BoxActionScaling scaling, nn::Mlp actor, nn::Mlp critic1,
           nn::Mlp critic2, nn::Adam actor_adam, nn::Adam critic1_adam, nn::Adam critic2_adam,
           nn::Adam ent_coef_adam, uint64_t seed);

  void PolicyAction(const Eigen::VectorXf& input, bool explore, Eigen::VectorXf* u) override;
  // Critic i's regression onto targets_ on critic_input_ (the batch's observations and actions);
  // returns its mean squared error.
  float UpdateCritic(nn::Mlp& critic, nn::Adam& adam);

  SacConfig config_;
  double target_entropy_;
  nn::Mlp actor_;
  nn::Mlp critic1_;
  nn::Mlp critic2_;
  nn::Mlp critic1_target_;
  nn::Mlp critic2_target_;
  nn::Adam actor_adam_;
  nn::Adam critic1_adam_;
  nn::Adam critic2_adam_;
  nn::Adam ent_coef_adam_;
  float log_ent_coef_;
  Rng policy_noise_rng_;
  int64_t updates_ = 0;

  // Preallocated work.
  Eigen::MatrixXf noise_;
  Eigen::MatrixXf next_noise_;
  Eigen::MatrixXf next_actions_;
  Eigen::RowVectorXf next_log_prob_;
  Eigen::MatrixXf critic_input_;
  Eigen::RowVectorXf targets_;
  Eigen::RowVectorXf loss_grad_;
  SacActorWork<float> actor_work_;

  RecentMean recent_critic_loss_;
  RecentMean recent_actor_loss_;
  RecentMean recent_entropy_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_SAC_H_
