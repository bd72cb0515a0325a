#include "rl/agents/ddpg.h"

#include <cmath>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/agents/network_agent_file.h"
#include "rl/agents/rng_streams.h"
#include "rl/nn/loss.h"
#include "rl/nn/mlp_file.h"

namespace gymrpc::agents {

void ReadDdpgFields(Hyperparameters& h, DdpgConfig* c) {
  ReadActorCriticConfig(h, c);
  c->action_scale = h.Double("action_scale", c->action_scale, 0.0);
  c->noise = ReadActionNoiseConfig(h);
}

absl::StatusOr<DdpgConfig> ReadDdpgConfig(Hyperparameters& h) {
  DdpgConfig c;
  ReadDdpgFields(h, &c);
  RETURN_IF_ERROR(h.Finish());
  return c;
}

absl::Status ValidateActionScale(double action_scale) {
  if (!(action_scale > 0.0) || !std::isfinite(action_scale)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--action_scale=", action_scale, ": expected a finite number > 0"));
  }
  return absl::OkStatus();
}

std::string ActionScaleField(double action_scale) { return absl::StrCat(action_scale); }

absl::Status CheckActionScaleField(const std::map<std::string, std::string>& fields,
                                   double action_scale, const std::string& path) {
  const auto it = fields.find("action_scale");
  const std::string found = it == fields.end() ? ActionScaleField(1.0) : it->second;
  if (found != ActionScaleField(action_scale)) {
    return absl::InvalidArgumentError(
        absl::StrCat("agent file ", path, " was saved for action_scale ", found,
                     ", but this agent's is ", ActionScaleField(action_scale)));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<DdpgAgent>> DdpgAgent::Make(const Space& observation_space,
                                                           const Space& action_space,
                                                           Hyperparameters& hyperparameters,
                                                           uint64_t seed) {
  ASSIGN_OR_RETURN(DdpgConfig config, ReadDdpgConfig(hyperparameters));
  return Make(observation_space, action_space, config, seed);
}

absl::StatusOr<std::unique_ptr<DdpgAgent>> DdpgAgent::Make(const Space& observation_space,
                                                           const Space& action_space,
                                                           const DdpgConfig& config,
                                                           uint64_t seed) {
  ASSIGN_OR_RETURN(BoxActionScaling scaling, BoxActionScaling::Make(action_space, "ddpg"));
  ASSIGN_OR_RETURN(ObservationEncoder encoder,
                   ObservationEncoder::Make(observation_space, config.observation_scaling));
  RETURN_IF_ERROR(ValidateActorCriticConfig(config, "ddpg"));
  RETURN_IF_ERROR(ValidateActionScale(config.action_scale));
  const int input_size = encoder.size();
  const int action_size = scaling.size();
  ASSIGN_OR_RETURN(nn::Mlp actor, nn::Mlp::Create(ActorMlpConfig(config, input_size, action_size,
                                                                 nn::Activation::kTanh),
                                                  StreamSeed(seed, RngStream::kNetworkInit)));
  ASSIGN_OR_RETURN(nn::Mlp critic, nn::Mlp::Create(CriticMlpConfig(config, input_size, action_size),
                                                   StreamSeed(seed, RngStream::kCriticInit)));
  ASSIGN_OR_RETURN(nn::Adam actor_adam,
                   nn::Adam::Create(actor, {.learning_rate = config.actor_learning_rate}));
  ASSIGN_OR_RETURN(nn::Adam critic_adam,
                   nn::Adam::Create(critic, {.learning_rate = config.critic_learning_rate}));
  ASSIGN_OR_RETURN(ActionNoise noise, ActionNoise::Make(config.noise, action_size));
  return std::unique_ptr<DdpgAgent>(
      new DdpgAgent(observation_space, action_space, config, std::move(encoder), std::move(scaling),
                    std::move(actor), std::move(critic), std::move(actor_adam),
                    std::move(critic_adam), std::move(noise), seed));
}

DdpgAgent::DdpgAgent(const Space& observation_space, const Space& action_space,
                     const DdpgConfig& config, ObservationEncoder encoder, BoxActionScaling scaling,
                     nn::Mlp actor, nn::Mlp critic, nn::Adam actor_adam, nn::Adam critic_adam,
                     ActionNoise noise, uint64_t seed)
    : ActorCriticAgent(observation_space, action_space, config, std::move(encoder),
                       std::move(scaling), seed),
      config_(config),
      actor_(std::move(actor)),
      critic_(std::move(critic)),
      actor_target_(actor_),
      critic_target_(critic_),
      actor_adam_(std::move(actor_adam)),
      critic_adam_(std::move(critic_adam)),
      noise_(std::move(noise)),
      noise_buf_(action_size()) {
  const int b = config_.batch_size;
  for (nn::Mlp* net : {&actor_, &critic_, &actor_target_, &critic_target_}) net->Reserve(b);
  critic_input_.resize(input_size() + action_size(), b);
  targets_.resize(b);
  loss_grad_.resize(b);
  grad_q_.resize(1, b);
}

void DdpgAgent::PolicyAction(const Eigen::VectorXf& input, bool explore, Eigen::VectorXf* u) {
  DeterministicPolicyAction(actor_, static_cast<float>(config_.action_scale), input, explore,
                            noise_, steps(), explore_rng(), &noise_buf_, u);
}

void DdpgAgent::TrainOnBatch(const ReplayBuffer::Batch& batch) {
  const Eigen::Index b = batch.rewards.size();
  const int k = input_size();
  const int m = action_size();
  const float action_scale = static_cast<float>(config_.action_scale);
  if (critic_input_.cols() != b) critic_input_.resize(k + m, b);
  // Targets.
  critic_input_.topRows(k) = batch.next_observations;
  critic_input_.bottomRows(m) = *actor_target_.Forward(batch.next_observations);
  ApplyActionScale<float>(action_scale, critic_input_.bottomRows(m));
  const auto q_next = *critic_target_.Forward(critic_input_);
  const float gamma = static_cast<float>(config_.discount);
  targets_ =
      batch.rewards.array() + gamma * (1.0f - batch.terminated.array()) * q_next.row(0).array();
  // Critic.
  critic_input_.topRows(k) = batch.observations;
  critic_input_.bottomRows(m) = batch.actions;
  const auto q = *critic_.Forward(critic_input_);
  if (loss_grad_.size() != b) loss_grad_.resize(b);
  const float critic_loss = *nn::MseLoss(q, targets_, loss_grad_);
  critic_.ZeroGrad();
  (void)critic_.Backward(loss_grad_);
  (void)critic_adam_.Step(critic_);
  // Actor.
  actor_.ZeroGrad();
  const float actor_loss = DdpgActorLoss<float>(actor_, critic_, batch.observations, &critic_input_,
                                                &grad_q_, action_scale);
  (void)actor_adam_.Step(actor_);
  // Targets.
  const float tau = static_cast<float>(config_.tau);
  (void)actor_target_.SoftUpdateFrom(actor_, tau);
  (void)critic_target_.SoftUpdateFrom(critic_, tau);

  recent_critic_loss_.Add(critic_loss);
  recent_actor_loss_.Add(actor_loss);
}

void DdpgAgent::EndEpisode() { noise_.Reset(); }

std::map<std::string, double> DdpgAgent::Metrics() const {
  return {{"noise_scale", noise_.Scale(steps())},
          {"critic_loss", recent_critic_loss_.Mean()},
          {"actor_loss", recent_actor_loss_.Mean()},
          {"q", -recent_actor_loss_.Mean()},
          {"steps", static_cast<double>(steps())}};
}

absl::Status DdpgAgent::Save(const std::string& path) const {
  std::map<std::string, std::string> fields = FileFields();
  fields["action_scale"] = ActionScaleField(config_.action_scale);
  return SaveNetworkAgent(path, "ddpg", std::move(fields), steps(), {&actor_, &critic_});
}

absl::Status DdpgAgent::Load(const std::string& path) {
  ASSIGN_OR_RETURN(
      LoadedNetworkAgent loaded,
      LoadNetworkAgent(path, "ddpg", FileFields(), {{"actor", &actor_}, {"critic", &critic_}}));
  RETURN_IF_ERROR(CheckActionScaleField(loaded.file.fields, config_.action_scale, path));
  actor_ = std::move(loaded.networks[0]);
  critic_ = std::move(loaded.networks[1]);
  RETURN_IF_ERROR(actor_target_.CopyFrom(actor_));
  RETURN_IF_ERROR(critic_target_.CopyFrom(critic_));
  set_steps(loaded.steps);
  return absl::OkStatus();
}

}  // namespace gymrpc::agents
