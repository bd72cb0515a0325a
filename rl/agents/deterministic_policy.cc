#include "rl/agents/deterministic_policy.h"

namespace gymrpc::agents {

void DeterministicPolicyAction(nn::Mlp& actor, float action_scale, const Eigen::VectorXf& input,
                               bool explore, ActionNoise& noise, int64_t t, Rng& rng,
                               Eigen::VectorXf* noise_buffer, Eigen::VectorXf* u) {
  *u = *actor.Forward(input);
  ApplyActionScale<float>(action_scale, *u);
  if (explore) {
    noise.Sample(t, rng, noise_buffer->data());
    *u = (*u + *noise_buffer).cwiseMax(-1.0f).cwiseMin(1.0f);
  }
}

}  // namespace gymrpc::agents
