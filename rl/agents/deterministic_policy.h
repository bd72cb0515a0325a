// The deterministic actor of DDPG and TD3: its action, u = clip(action_scale * mu(s), -1, 1) in
// the scaled action space (action_scaling.h), with exploration noise added while training, and
// its loss, -mean Q(s, u(s)), differentiated through the critic's input into the actor.
#ifndef GYMRPC_RL_AGENTS_DETERMINISTIC_POLICY_H_
#define GYMRPC_RL_AGENTS_DETERMINISTIC_POLICY_H_

#include <Eigen/Dense>
#include <cstdint>

#include "common/rng.h"
#include "rl/agents/action_noise.h"
#include "rl/agents/action_scaling.h"
#include "rl/nn/mlp.h"

namespace gymrpc::agents {

// The actor's loss -mean_j Q(s_j, u_j), u_j = clip(action_scale * mu(s_j), -1, 1), for
// observations (k x batch); adds its gradient with respect to the actor's parameters to
// actor.Gradients() (the critic's are left alone: only its input gradient is used), zero where
// the action scale clips. critic_input ((k + m) x batch) and grad_q (1 x batch) are work
// matrices, resized when needed.
template <typename T>
T DdpgActorLoss(nn::BasicMlp<T>& actor, nn::BasicMlp<T>& critic,
                const Eigen::Ref<const nn::MatrixX<T>>& observations, nn::MatrixX<T>* critic_input,
                nn::MatrixX<T>* grad_q, T action_scale = T(1)) {
  const Eigen::Index k = observations.rows();
  const Eigen::Index b = observations.cols();
  const auto mu = *actor.Forward(observations);
  const Eigen::Index m = mu.rows();
  if (critic_input->rows() != k + m || critic_input->cols() != b) critic_input->resize(k + m, b);
  critic_input->topRows(k) = observations;
  critic_input->bottomRows(m) = mu;
  ApplyActionScale<T>(action_scale, critic_input->bottomRows(m));
  const auto q = *critic.Forward(*critic_input);
  const T loss = -q.mean();
  if (grad_q->rows() != 1 || grad_q->cols() != b) grad_q->resize(1, b);
  grad_q->setConstant(T(-1) / static_cast<T>(b));
  const auto grad_input = *critic.InputGradient(*grad_q);
  if (action_scale == T(1)) {
    (void)actor.Backward(grad_input.bottomRows(m));
  } else {
    // The critic keeps its own copy of its input, so the action rows are free for the gradient.
    auto grad_mu = critic_input->bottomRows(m);
    grad_mu = grad_input.bottomRows(m);
    ActionScaleBackward<T>(action_scale, mu, grad_mu);
    (void)actor.Backward(grad_mu);
  }
  return loss;
}

// u <- clip(action_scale * mu(input), -1, 1) for one encoded observation; exploring, then
// u <- clip(u + noise, -1, 1) with `noise` at step t (drawn from `rng` into noise_buffer, of the
// action's size).
void DeterministicPolicyAction(nn::Mlp& actor, float action_scale, const Eigen::VectorXf& input,
                               bool explore, ActionNoise& noise, int64_t t, Rng& rng,
                               Eigen::VectorXf* noise_buffer, Eigen::VectorXf* u);

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_DETERMINISTIC_POLICY_H_
