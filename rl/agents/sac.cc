#include "rl/agents/sac.h"

#include <charconv>
#include <cmath>
#include <span>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/agents/network_agent_file.h"
#include "rl/agents/rng_streams.h"
#include "rl/nn/loss.h"

namespace gymrpc::agents {
namespace {

// The shortest text that reads back as the same float.
std::string FloatText(float value) {
  char text[32];
  const std::to_chars_result result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

}  // namespace

absl::StatusOr<SacConfig> ReadSacConfig(Hyperparameters& h) {
  SacConfig c;
  ReadActorCriticConfig(h, &c);
  const std::string ent_coef = h.NumberOrKeyword("ent_coef", "auto", {"auto"}, 0.0);
  c.learn_ent_coef = ent_coef == "auto";
  if (c.learn_ent_coef) {
    c.ent_coef = h.Double("ent_coef_initial", c.ent_coef, 0.0);
    c.ent_coef_learning_rate = h.Double("ent_coef_learning_rate", c.actor_learning_rate, 0.0);
    const std::string target_entropy = h.NumberOrKeyword("target_entropy", "auto", {"auto"});
    double value = 0.0;
    if (target_entropy != "auto" && absl::SimpleAtod(target_entropy, &value)) {
      c.target_entropy = value;
    }
  } else {
    (void)absl::SimpleAtod(ent_coef, &c.ent_coef);
  }
  c.target_update_interval = h.Int("target_update_interval", c.target_update_interval, 1);
  RETURN_IF_ERROR(h.Finish());
  return c;
}

absl::StatusOr<std::unique_ptr<SacAgent>> SacAgent::Make(const Space& observation_space,
                                                         const Space& action_space,
                                                         Hyperparameters& hyperparameters,
                                                         uint64_t seed) {
  ASSIGN_OR_RETURN(SacConfig config, ReadSacConfig(hyperparameters));
  return Make(observation_space, action_space, config, seed);
}

absl::StatusOr<std::unique_ptr<SacAgent>> SacAgent::Make(const Space& observation_space,
                                                         const Space& action_space,
                                                         const SacConfig& config, uint64_t seed) {
  ASSIGN_OR_RETURN(BoxActionScaling scaling, BoxActionScaling::Make(action_space, "sac"));
  ASSIGN_OR_RETURN(ObservationEncoder encoder,
                   ObservationEncoder::Make(observation_space, config.observation_scaling));
  RETURN_IF_ERROR(ValidateActorCriticConfig(config, "sac"));
  const bool ent_coef_ok = config.learn_ent_coef ? config.ent_coef > 0.0 : config.ent_coef >= 0.0;
  if (!ent_coef_ok || !std::isfinite(config.ent_coef) ||
      (config.target_entropy.has_value() && !std::isfinite(*config.target_entropy)) ||
      config.target_update_interval < 1) {
    return absl::InvalidArgumentError(
        "sac: expected a finite ent_coef (> 0 to learn from), a finite target_entropy and "
        "target_update_interval >= 1");
  }
  const int input_size = encoder.size();
  const int action_size = scaling.size();
  ASSIGN_OR_RETURN(nn::Mlp actor,
                   nn::Mlp::Create(ActorMlpConfig(config, input_size, 2 * action_size,
                                                  nn::Activation::kIdentity),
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
  ASSIGN_OR_RETURN(nn::Adam ent_coef_adam,
                   nn::Adam::Create(1, {.learning_rate = config.ent_coef_learning_rate}));
  return std::unique_ptr<SacAgent>(new SacAgent(
      observation_space, action_space, config, std::move(encoder), std::move(scaling),
      std::move(actor), std::move(critic1), std::move(critic2), std::move(actor_adam),
      std::move(critic1_adam), std::move(critic2_adam), std::move(ent_coef_adam), seed));
}

SacAgent::SacAgent(const Space& observation_space, const Space& action_space,
                   const SacConfig& config, ObservationEncoder encoder, BoxActionScaling scaling,
                   nn::Mlp actor, nn::Mlp critic1, nn::Mlp critic2, nn::Adam actor_adam,
                   nn::Adam critic1_adam, nn::Adam critic2_adam, nn::Adam ent_coef_adam,
                   uint64_t seed)
    : ActorCriticAgent(observation_space, action_space, config, std::move(encoder),
                       std::move(scaling), seed),
      config_(config),
      target_entropy_(config.target_entropy.value_or(-static_cast<double>(action_size()))),
      actor_(std::move(actor)),
      critic1_(std::move(critic1)),
      critic2_(std::move(critic2)),
      critic1_target_(critic1_),
      critic2_target_(critic2_),
      actor_adam_(std::move(actor_adam)),
      critic1_adam_(std::move(critic1_adam)),
      critic2_adam_(std::move(critic2_adam)),
      ent_coef_adam_(std::move(ent_coef_adam)),
      log_ent_coef_(config.learn_ent_coef ? std::log(static_cast<float>(config.ent_coef)) : 0.0f),
      policy_noise_rng_(StreamSeed(seed, RngStream::kPolicyNoise)) {
  const int b = config_.batch_size;
  const int k = input_size();
  const int m = action_size();
  for (nn::Mlp* net : {&actor_, &critic1_, &critic2_, &critic1_target_, &critic2_target_}) {
    net->Reserve(b);
  }
  noise_.resize(m, b);
  next_noise_.resize(m, b);
  next_actions_.resize(m, b);
  next_log_prob_.resize(b);
  critic_input_.resize(k + m, b);
  targets_.resize(b);
  loss_grad_.resize(b);
  SacActorWork<float>& w = actor_work_;
  w.actions.resize(m, b);
  w.log_prob.resize(b);
  w.critic_input.resize(k + m, b);
  w.q1.resize(b);
  w.grad_q1.resize(b);
  w.grad_q2.resize(b);
  w.grad_actions.resize(m, b);
  w.grad_log_prob.resize(b);
  w.grad_out.resize(2 * m, b);
}

double SacAgent::ent_coef() const {
  return config_.learn_ent_coef ? std::exp(static_cast<double>(log_ent_coef_)) : config_.ent_coef;
}

void SacAgent::PolicyAction(const Eigen::VectorXf& input, bool explore, Eigen::VectorXf* u) {
  const auto out = *actor_.Forward(input);
  const int m = action_size();
  for (int i = 0; i < m; ++i) {
    float x = out(i, 0);
    if (explore) {
      const float std = std::exp(ClippedLogStd(out(m + i, 0)));
      x += std * static_cast<float>(explore_rng().Normal());
    }
    (*u)(i) = std::tanh(x);
  }
}

void SacAgent::ComputeTargets(const ReplayBuffer::Batch& batch, const Eigen::MatrixXf& next_noise,
                              Eigen::RowVectorXf* targets) {
  const Eigen::Index b = batch.rewards.size();
  const int k = input_size();
  const int m = action_size();
  SquashedGaussianSample<float>(*actor_.Forward(batch.next_observations), next_noise,
                                &next_actions_, &next_log_prob_);
  if (critic_input_.cols() != b) critic_input_.resize(k + m, b);
  critic_input_.topRows(k) = batch.next_observations;
  critic_input_.bottomRows(m) = next_actions_;
  const auto q1 = *critic1_target_.Forward(critic_input_);
  const auto q2 = *critic2_target_.Forward(critic_input_);
  const float gamma = static_cast<float>(config_.discount);
  const float alpha = static_cast<float>(ent_coef());
  if (targets->size() != b) targets->resize(b);
  *targets = batch.rewards.array() +
             gamma * (1.0f - batch.terminated.array()) *
                 (q1.row(0).array().min(q2.row(0).array()) - alpha * next_log_prob_.array());
}

float SacAgent::UpdateCritic(nn::Mlp& critic, nn::Adam& adam) {
  const auto q = *critic.Forward(critic_input_);
  if (loss_grad_.size() != q.cols()) loss_grad_.resize(q.cols());
  const float loss = *nn::MseLoss(q, targets_, loss_grad_);
  loss_grad_ *= 0.5f;  // The critic loss is half the sum of both critics' errors.
  critic.ZeroGrad();
  (void)critic.Backward(loss_grad_);
  (void)adam.Step(critic);
  return loss;
}

void SacAgent::TrainOnBatch(const ReplayBuffer::Batch& batch) {
  const Eigen::Index b = batch.rewards.size();
  if (noise_.cols() != b) {
    noise_.resize(action_size(), b);
    next_noise_.resize(action_size(), b);
  }
  for (Eigen::Index i = 0; i < noise_.size(); ++i) {
    noise_(i) = static_cast<float>(policy_noise_rng_.Normal());
  }
  for (Eigen::Index i = 0; i < next_noise_.size(); ++i) {
    next_noise_(i) = static_cast<float>(policy_noise_rng_.Normal());
  }
  TrainOnBatch(batch, noise_, next_noise_);
}

void SacAgent::TrainOnBatch(const ReplayBuffer::Batch& batch, const Eigen::MatrixXf& noise,
                            const Eigen::MatrixXf& next_noise) {
  const float alpha = static_cast<float>(ent_coef());
  ComputeTargets(batch, next_noise, &targets_);
  critic_input_.topRows(input_size()) = batch.observations;
  critic_input_.bottomRows(action_size()) = batch.actions;
  const float critic_loss =
      0.5f * (UpdateCritic(critic1_, critic1_adam_) + UpdateCritic(critic2_, critic2_adam_));
  actor_.ZeroGrad();
  const float actor_loss = SacActorLoss<float>(actor_, critic1_, critic2_, batch.observations,
                                               noise, alpha, &actor_work_);
  (void)actor_adam_.Step(actor_);
  const float mean_log_prob = actor_work_.log_prob.mean();
  if (config_.learn_ent_coef) {
    const float gradient = -(mean_log_prob + static_cast<float>(target_entropy_));
    (void)ent_coef_adam_.Step(std::span<float>(&log_ent_coef_, 1),
                              std::span<const float>(&gradient, 1));
  }
  ++updates_;
  if (updates_ % config_.target_update_interval == 0) {
    const float tau = static_cast<float>(config_.tau);
    (void)critic1_target_.SoftUpdateFrom(critic1_, tau);
    (void)critic2_target_.SoftUpdateFrom(critic2_, tau);
  }
  recent_critic_loss_.Add(critic_loss);
  recent_actor_loss_.Add(actor_loss);
  recent_entropy_.Add(-mean_log_prob);
}

std::map<std::string, double> SacAgent::Metrics() const {
  return {{"ent_coef", ent_coef()},
          {"critic_loss", recent_critic_loss_.Mean()},
          {"actor_loss", recent_actor_loss_.Mean()},
          {"entropy", recent_entropy_.Mean()},
          {"steps", static_cast<double>(steps())}};
}

absl::Status SacAgent::Save(const std::string& path) const {
  std::map<std::string, std::string> fields = FileFields();
  fields["log_ent_coef"] = FloatText(log_ent_coef_);
  return SaveNetworkAgent(path, "sac", std::move(fields), steps(), {&actor_, &critic1_, &critic2_});
}

absl::Status SacAgent::Load(const std::string& path) {
  ASSIGN_OR_RETURN(
      LoadedNetworkAgent loaded,
      LoadNetworkAgent(path, "sac", FileFields(),
                       {{"actor", &actor_}, {"critic 1", &critic1_}, {"critic 2", &critic2_}}));
  float log_ent_coef = 0.0f;
  if (!absl::SimpleAtof(loaded.file.fields["log_ent_coef"], &log_ent_coef) ||
      !std::isfinite(log_ent_coef)) {
    return absl::DataLossError(absl::StrCat("agent file ", path, ": bad log_ent_coef"));
  }
  actor_ = std::move(loaded.networks[0]);
  critic1_ = std::move(loaded.networks[1]);
  critic2_ = std::move(loaded.networks[2]);
  RETURN_IF_ERROR(critic1_target_.CopyFrom(critic1_));
  RETURN_IF_ERROR(critic2_target_.CopyFrom(critic2_));
  if (config_.learn_ent_coef) log_ent_coef_ = log_ent_coef;
  set_steps(loaded.steps);
  return absl::OkStatus();
}

}  // namespace gymrpc::agents
