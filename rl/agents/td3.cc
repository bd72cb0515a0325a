#include "rl/agents/td3.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/agents/deterministic_policy.h"
#include "rl/agents/network_agent_file.h"
#include "rl/agents/rng_streams.h"
#include "rl/nn/loss.h"

namespace gymrpc::agents {

absl::StatusOr<Td3Config> ReadTd3Config(Hyperparameters& h) {
  Td3Config c;
  ReadDdpgFields(h, &c);
  c.policy_delay = h.Int("policy_delay", c.policy_delay, 1);
  c.target_policy_noise = h.Double("target_policy_noise", c.target_policy_noise, 0.0);
  c.target_noise_clip = h.Double("target_noise_clip", c.target_noise_clip, 0.0);
  RETURN_IF_ERROR(h.Finish());
  return c;
}

absl::StatusOr<std::unique_ptr<Td3Agent>> Td3Agent::Make(const Space& observation_space,
                                                         const Space& action_space,
                                                         Hyperparameters& hyperparameters,
                                                         uint64_t seed) {
  ASSIGN_OR_RETURN(Td3Config config, ReadTd3Config(hyperparameters));
  return Make(observation_space, action_space, config, seed);
}

absl::StatusOr<std::unique_ptr<Td3Agent>> Td3Agent::Make(const Space& observation_space,
                                                         const Space& action_space,
                                                         const Td3Config& config, uint64_t seed) {
  ASSIGN_OR_RETURN(BoxActionScaling scaling, BoxActionScaling::Make(action_space, "td3"));
  ASSIGN_OR_RETURN(ObservationEncoder encoder,
                   ObservationEncoder::Make(observation_space, config.observation_scaling));
  RETURN_IF_ERROR(ValidateActorCriticConfig(config, "td3"));
  RETURN_IF_ERROR(ValidateActionScale(config.action_scale));
  if (config.policy_delay < 1 || !(config.target_policy_noise >= 0.0) ||
      !std::isfinite(config.target_policy_noise) || !(config.target_noise_clip >= 0.0) ||
      !std::isfinite(config.target_noise_clip)) {
    return absl::InvalidArgumentError(
        "td3: expected policy_delay >= 1 and finite target_policy_noise, target_noise_clip >= 0");
  }
  const int input_size = encoder.size();
  const int action_size = scaling.size();
  ASSIGN_OR_RETURN(nn::Mlp actor, nn::Mlp::Create(ActorMlpConfig(config, input_size, action_size,
                                                                 nn::Activation::kTanh),
                                                  StreamSeed(seed, RngStream::kNetworkInit)));
  const nn::MlpConfig critic_config = CriticMlpConfig(config, input_size, action_size);
  ASSIGN_OR_RETURN(nn::Mlp critic1,
                   nn::Mlp::Create(critic_config, StreamSeed(seed, RngStream::kCriticInit)));
  ASSIGN_OR_RETURN(nn::Mlp critic2,
                   nn::Mlp::Create(critic_config, StreamSeed(seed, RngStream::kSecondCriticInit)));
  ASSIGN_OR_RETURN(nn::Adam actor_adam,
                   nn::Adam::Create(actor, {.learning_rate = config.actor_learning_rate}));
  ASSIGN_OR_RETURN(nn::Adam critic1_adam,
                   nn::Adam::Create(critic1, {.learning_rate = config.critic_learning_rate}));
  ASSIGN_OR_RETURN(nn::Adam critic2_adam,
                   nn::Adam::Create(critic2, {.learning_rate = config.critic_learning_rate}));
  ASSIGN_OR_RETURN(ActionNoise noise, ActionNoise::Make(config.noise, action_size));
  return std::unique_ptr<Td3Agent>(
      new Td3Agent(observation_space, action_space, config, std::move(encoder), std::move(scaling),
                   std::move(actor), std::move(critic1), std::move(critic2), std::move(actor_adam),
                   std::move(critic1_adam), std::move(critic2_adam), std::move(noise), seed));
}

Td3Agent::Td3Agent(const Space& observation_space, const Space& action_space,
                   const Td3Config& config, ObservationEncoder encoder, BoxActionScaling scaling,
                   nn::Mlp actor, nn::Mlp critic1, nn::Mlp critic2, nn::Adam actor_adam,
                   nn::Adam critic1_adam, nn::Adam critic2_adam, ActionNoise noise, uint64_t seed)
    : ActorCriticAgent(observation_space, action_space, config, std::move(encoder),
                       std::move(scaling), seed),
      config_(config),
      actor_(std::move(actor)),
      critic1_(std::move(critic1)),
      critic2_(std::move(critic2)),
      actor_target_(actor_),
      critic1_target_(critic1_),
      critic2_target_(critic2_),
      actor_adam_(std::move(actor_adam)),
      critic1_adam_(std::move(critic1_adam)),
      critic2_adam_(std::move(critic2_adam)),
      noise_(std::move(noise)),
      target_noise_rng_(StreamSeed(seed, RngStream::kTargetPolicyNoise)),
      noise_buf_(action_size()) {
  const int b = config_.batch_size;
  for (nn::Mlp* net :
       {&actor_, &critic1_, &critic2_, &actor_target_, &critic1_target_, &critic2_target_}) {
    net->Reserve(b);
  }
  target_noise_.resize(action_size(), b);
  critic_input_.resize(input_size() + action_size(), b);
  targets_.resize(b);
  loss_grad_.resize(b);
  grad_q_.resize(1, b);
}

void Td3Agent::PolicyAction(const Eigen::VectorXf& input, bool explore, Eigen::VectorXf* u) {
  DeterministicPolicyAction(actor_, static_cast<float>(config_.action_scale), input, explore,
                            noise_, steps(), explore_rng(), &noise_buf_, u);
}

void Td3Agent::ComputeTargets(const ReplayBuffer::Batch& batch, const Eigen::MatrixXf& target_noise,
                              Eigen::RowVectorXf* targets) {
  const Eigen::Index b = batch.rewards.size();
  const int k = input_size();
  const int m = action_size();
  if (critic_input_.cols() != b) critic_input_.resize(k + m, b);
  const float clip = static_cast<float>(config_.target_noise_clip);
  critic_input_.topRows(k) = batch.next_observations;
  critic_input_.bottomRows(m) = *actor_target_.Forward(batch.next_observations);
  ApplyActionScale<float>(static_cast<float>(config_.action_scale), critic_input_.bottomRows(m));
  critic_input_.bottomRows(m) =
      (critic_input_.bottomRows(m).array() + target_noise.array().cwiseMax(-clip).cwiseMin(clip))
          .cwiseMax(-1.0f)
          .cwiseMin(1.0f)
          .matrix();
  const auto q1 = *critic1_target_.Forward(critic_input_);
  const auto q2 = *critic2_target_.Forward(critic_input_);
  const float gamma = static_cast<float>(config_.discount);
  if (targets->size() != b) targets->resize(b);
  *targets = batch.rewards.array() +
             gamma * (1.0f - batch.terminated.array()) * q1.row(0).array().min(q2.row(0).array());
}

float Td3Agent::UpdateCritic(nn::Mlp& critic, nn::Adam& adam) {
  const auto q = *critic.Forward(critic_input_);
  if (loss_grad_.size() != q.cols()) loss_grad_.resize(q.cols());
  const float loss = *nn::MseLoss(q, targets_, loss_grad_);
  critic.ZeroGrad();
  (void)critic.Backward(loss_grad_);
  (void)adam.Step(critic);
  return loss;
}

void Td3Agent::TrainOnBatch(const ReplayBuffer::Batch& batch) {
  const Eigen::Index b = batch.rewards.size();
  if (target_noise_.cols() != b) target_noise_.resize(action_size(), b);
  const double sigma = config_.target_policy_noise;
  for (Eigen::Index i = 0; i < target_noise_.size(); ++i) {
    target_noise_(i) = static_cast<float>(sigma * target_noise_rng_.Normal());
  }
  TrainOnBatch(batch, target_noise_);
}

void Td3Agent::TrainOnBatch(const ReplayBuffer::Batch& batch, const Eigen::MatrixXf& target_noise) {
  ComputeTargets(batch, target_noise, &targets_);
  const int k = input_size();
  critic_input_.topRows(k) = batch.observations;
  critic_input_.bottomRows(action_size()) = batch.actions;
  const float critic_loss =
      UpdateCritic(critic1_, critic1_adam_) + UpdateCritic(critic2_, critic2_adam_);
  recent_critic_loss_.Add(critic_loss);
  ++updates_;
  if (updates_ % config_.policy_delay != 0) return;
  actor_.ZeroGrad();
  const float actor_loss =
      DdpgActorLoss<float>(actor_, critic1_, batch.observations, &critic_input_, &grad_q_,
                           static_cast<float>(config_.action_scale));
  (void)actor_adam_.Step(actor_);
  const float tau = static_cast<float>(config_.tau);
  (void)actor_target_.SoftUpdateFrom(actor_, tau);
  (void)critic1_target_.SoftUpdateFrom(critic1_, tau);
  (void)critic2_target_.SoftUpdateFrom(critic2_, tau);
  recent_actor_loss_.Add(actor_loss);
}

void Td3Agent::EndEpisode() { noise_.Reset(); }

std::map<std::string, double> Td3Agent::Metrics() const {
  return {{"noise_scale", noise_.Scale(steps())},
          {"critic_loss", recent_critic_loss_.Mean()},
          {"actor_loss", recent_actor_loss_.Mean()},
          {"q", -recent_actor_loss_.Mean()},
          {"steps", static_cast<double>(steps())}};
}

absl::Status Td3Agent::Save(const std::string& path) const {
  std::map<std::string, std::string> fields = FileFields();
  fields["action_scale"] = ActionScaleField(config_.action_scale);
  return SaveNetworkAgent(path, "td3", std::move(fields), steps(), {&actor_, &critic1_, &critic2_});
}

absl::Status Td3Agent::Load(const std::string& path) {
  std::map<std::string, std::string> expected = FileFields();
  expected["action_scale"] = ActionScaleField(config_.action_scale);
  ASSIGN_OR_RETURN(
      LoadedNetworkAgent loaded,
      LoadNetworkAgent(path, "td3", expected,
                       {{"actor", &actor_}, {"critic 1", &critic1_}, {"critic 2", &critic2_}}));
  actor_ = std::move(loaded.networks[0]);
  critic1_ = std::move(loaded.networks[1]);
  critic2_ = std::move(loaded.networks[2]);
  RETURN_IF_ERROR(actor_target_.CopyFrom(actor_));
  RETURN_IF_ERROR(critic1_target_.CopyFrom(critic1_));
  RETURN_IF_ERROR(critic2_target_.CopyFrom(critic2_));
  set_steps(loaded.steps);
  return absl::OkStatus();
}

}  // namespace gymrpc::agents
