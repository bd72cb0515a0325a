#include "rl/agents/ddpg.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/agents/dqn.h"
#include "rl/agents/rng_streams.h"
#include "rl/nn/loss.h"
#include "rl/nn/mlp_file.h"

namespace gymrpc::agents {
namespace {

double Mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

}  // namespace

absl::StatusOr<DdpgConfig> ReadDdpgConfig(Hyperparameters& h) {
  DdpgConfig c;
  c.observation_scaling = ReadObservationScaling(h);
  std::vector<int64_t> default_hidden(c.hidden.begin(), c.hidden.end());
  std::vector<int64_t> hidden = h.IntList("hidden", default_hidden);
  c.hidden.assign(hidden.begin(), hidden.end());
  c.activation = h.Choice("activation", "relu", {"relu", "tanh"}) == "tanh" ? nn::Activation::kTanh
                                                                            : nn::Activation::kRelu;
  c.actor_learning_rate = h.Double("actor_learning_rate", c.actor_learning_rate, 0.0);
  c.critic_learning_rate = h.Double("critic_learning_rate", c.critic_learning_rate, 0.0);
  c.discount = h.Double("discount", c.discount, 0.0, 1.0);
  c.tau = h.Double("tau", c.tau, 0.0, 1.0);
  c.buffer_size = h.Int("buffer_size", c.buffer_size, 1, int64_t{1} << 30);
  c.batch_size = static_cast<int>(h.Int("batch_size", c.batch_size, 1, 1 << 20));
  c.learning_starts = h.Int("learning_starts", c.learning_starts, 0);
  c.train_frequency = h.Int("train_frequency", c.train_frequency, 1);
  c.gradient_steps = h.Int("gradient_steps", c.gradient_steps, 0);
  c.noise = ReadActionNoiseConfig(h);
  RETURN_IF_ERROR(h.Finish());
  return c;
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
  if (action_space.kind() != Space::Kind::kBox) {
    return absl::InvalidArgumentError(
        absl::StrCat("ddpg needs a Box action space, not ", action_space.ToString()));
  }
  for (size_t i = 0; i < action_space.low().size(); ++i) {
    if (!std::isfinite(action_space.low()[i]) || !std::isfinite(action_space.high()[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat("ddpg needs finite action bounds, not those of ", action_space.ToString()));
    }
  }
  ASSIGN_OR_RETURN(ObservationEncoder encoder,
                   ObservationEncoder::Make(observation_space, config.observation_scaling));
  const int input_size = encoder.size();
  if (!(config.discount >= 0.0 && config.discount <= 1.0) ||
      !(config.tau >= 0.0 && config.tau <= 1.0) || config.batch_size < 1 ||
      config.buffer_size < 1 || config.train_frequency < 1) {
    return absl::InvalidArgumentError("ddpg: a setting is out of range");
  }
  const int action_size = static_cast<int>(NumElements(action_space.shape()));
  nn::MlpConfig actor_config;
  actor_config.input_size = input_size;
  actor_config.hidden_sizes = config.hidden;
  actor_config.output_size = action_size;
  actor_config.hidden_activation = config.activation;
  actor_config.output_activation = nn::Activation::kTanh;
  nn::MlpConfig critic_config = actor_config;
  critic_config.input_size = input_size + action_size;
  critic_config.output_size = 1;
  critic_config.output_activation = nn::Activation::kIdentity;
  ASSIGN_OR_RETURN(nn::Mlp actor,
                   nn::Mlp::Create(actor_config, StreamSeed(seed, RngStream::kNetworkInit)));
  ASSIGN_OR_RETURN(nn::Mlp critic,
                   nn::Mlp::Create(critic_config, StreamSeed(seed, RngStream::kCriticInit)));
  ASSIGN_OR_RETURN(nn::Adam actor_adam,
                   nn::Adam::Create(actor, {.learning_rate = config.actor_learning_rate}));
  ASSIGN_OR_RETURN(nn::Adam critic_adam,
                   nn::Adam::Create(critic, {.learning_rate = config.critic_learning_rate}));
  ASSIGN_OR_RETURN(ActionNoise noise, ActionNoise::Make(config.noise, action_size));
  return std::unique_ptr<DdpgAgent>(new DdpgAgent(
      observation_space, action_space, config, std::move(encoder), std::move(actor),
      std::move(critic), std::move(actor_adam), std::move(critic_adam), std::move(noise), seed));
}

DdpgAgent::DdpgAgent(Space observation_space, Space action_space, const DdpgConfig& config,
                     ObservationEncoder encoder, nn::Mlp actor, nn::Mlp critic, nn::Adam actor_adam,
                     nn::Adam critic_adam, ActionNoise noise, uint64_t seed)
    : observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)),
      config_(config),
      encoder_(std::move(encoder)),
      input_size_(encoder_.size()),
      action_size_(static_cast<int>(NumElements(action_space_.shape()))),
      actor_(std::move(actor)),
      critic_(std::move(critic)),
      actor_target_(actor_),
      critic_target_(critic_),
      actor_adam_(std::move(actor_adam)),
      critic_adam_(std::move(critic_adam)),
      noise_(std::move(noise)),
      buffer_(config.buffer_size, input_size_, action_size_),
      explore_rng_(StreamSeed(seed, RngStream::kExplore)),
      sample_rng_(StreamSeed(seed, RngStream::kReplaySample)),
      act_input_(input_size_),
      act_u_(action_size_),
      noise_buf_(action_size_),
      act_action_(action_size_),
      obs_buf_(input_size_),
      next_obs_buf_(input_size_),
      u_buf_(action_size_) {
  const int b = config_.batch_size;
  for (nn::Mlp* net : {&actor_, &critic_, &actor_target_, &critic_target_}) net->Reserve(b);
  critic_input_.resize(input_size_ + action_size_, b);
  targets_.resize(b);
  loss_grad_.resize(b);
  grad_q_.resize(1, b);
  recent_critic_loss_.reserve(kRecent);
  recent_actor_loss_.reserve(kRecent);
}

void DdpgAgent::ScaleAction(const float* u, double* action) const {
  for (int i = 0; i < action_size_; ++i) {
    const double low = action_space_.low()[i];
    const double high = action_space_.high()[i];
    action[i] = std::clamp(low + (static_cast<double>(u[i]) + 1.0) * 0.5 * (high - low), low, high);
  }
}

void DdpgAgent::UnscaleAction(const Tensor& action, float* u) const {
  for (int i = 0; i < action_size_; ++i) {
    const double low = action_space_.low()[i];
    const double high = action_space_.high()[i];
    const double range = high - low;
    u[i] = range > 0.0 ? static_cast<float>(2.0 * (action.AsDouble(i) - low) / range - 1.0) : 0.0f;
  }
}

Tensor DdpgAgent::Act(const Tensor& observation, bool explore) {
  if (explore && steps_ < config_.learning_starts) {
    for (int i = 0; i < action_size_; ++i) {
      act_u_(i) = static_cast<float>(explore_rng_.Uniform(-1.0, 1.0));
    }
  } else {
    encoder_.Encode(observation, act_input_.data());
    act_u_ = *actor_.Forward(act_input_);
    if (explore) {
      noise_.Sample(steps_, explore_rng_, noise_buf_.data());
      act_u_ = (act_u_ + noise_buf_).cwiseMax(-1.0f).cwiseMin(1.0f);
    }
  }
  ScaleAction(act_u_.data(), act_action_.data());
  std::vector<int64_t> shape = action_space_.shape();
  if (action_space_.dtype() == DType::kFloat64) {
    return Tensor(DType::kFloat64, std::move(shape), act_action_);
  }
  return Tensor(DType::kFloat32, std::move(shape),
                std::vector<float>(act_action_.begin(), act_action_.end()));
}

void DdpgAgent::TrainOnBatch(const ReplayBuffer::Batch& batch) {
  const Eigen::Index b = batch.rewards.size();
  const int k = input_size_;
  if (critic_input_.cols() != b) critic_input_.resize(k + action_size_, b);
  // Targets.
  critic_input_.topRows(k) = batch.next_observations;
  critic_input_.bottomRows(action_size_) = *actor_target_.Forward(batch.next_observations);
  const auto q_next = *critic_target_.Forward(critic_input_);
  const float gamma = static_cast<float>(config_.discount);
  targets_ =
      batch.rewards.array() + gamma * (1.0f - batch.terminated.array()) * q_next.row(0).array();
  // Critic.
  critic_input_.topRows(k) = batch.observations;
  critic_input_.bottomRows(action_size_) = batch.actions;
  const auto q = *critic_.Forward(critic_input_);
  if (loss_grad_.size() != b) loss_grad_.resize(b);
  const float critic_loss = *nn::MseLoss(q, targets_, loss_grad_);
  critic_.ZeroGrad();
  (void)critic_.Backward(loss_grad_);
  (void)critic_adam_.Step(critic_);
  // Actor.
  actor_.ZeroGrad();
  const float actor_loss =
      DdpgActorLoss<float>(actor_, critic_, batch.observations, &critic_input_, &grad_q_);
  (void)actor_adam_.Step(actor_);
  // Targets.
  const float tau = static_cast<float>(config_.tau);
  (void)actor_target_.SoftUpdateFrom(actor_, tau);
  (void)critic_target_.SoftUpdateFrom(critic_, tau);

  if (static_cast<int>(recent_critic_loss_.size()) < kRecent) {
    recent_critic_loss_.push_back(critic_loss);
    recent_actor_loss_.push_back(actor_loss);
  } else {
    recent_critic_loss_[recent_next_] = critic_loss;
    recent_actor_loss_[recent_next_] = actor_loss;
  }
  recent_next_ = (recent_next_ + 1) % kRecent;
}

void DdpgAgent::Observe(const Experience& experience) {
  encoder_.Encode(experience.observation, obs_buf_.data());
  encoder_.Encode(experience.next_observation, next_obs_buf_.data());
  UnscaleAction(experience.action, u_buf_.data());
  buffer_.Add(obs_buf_.data(), u_buf_.data(), static_cast<float>(experience.reward),
              next_obs_buf_.data(), experience.terminated);
  ++steps_;
  if (steps_ > config_.learning_starts && steps_ % config_.train_frequency == 0) {
    for (int64_t i = 0; i < config_.gradient_steps; ++i) {
      buffer_.Sample(config_.batch_size, sample_rng_, &batch_);
      TrainOnBatch(batch_);
    }
  }
}

void DdpgAgent::EndEpisode() { noise_.Reset(); }

std::map<std::string, double> DdpgAgent::Metrics() const {
  return {{"noise_scale", noise_.Scale(steps_)},
          {"critic_loss", Mean(recent_critic_loss_)},
          {"actor_loss", Mean(recent_actor_loss_)},
          {"q", -Mean(recent_actor_loss_)},
          {"steps", static_cast<double>(steps_)}};
}

std::map<std::string, std::string> DdpgAgent::FileFields() const {
  return {{"observation_space", observation_space_.ToString()},
          {"observation_scaling", ObservationScalingName(encoder_.scaling())},
          {"action_space", action_space_.ToString()}};
}

absl::Status DdpgAgent::Save(const std::string& path) const {
  AgentFile file;
  file.fields = FileFields();
  file.fields["kind"] = "ddpg";
  file.fields["steps"] = absl::StrCat(steps_);
  file.networks = {nn::SerializeMlp(actor_), nn::SerializeMlp(critic_)};
  return file.Save(path);
}

absl::Status DdpgAgent::Load(const std::string& path) {
  ASSIGN_OR_RETURN(AgentFile file, AgentFile::Load(path, "ddpg", FileFields(), 2));
  int64_t steps = 0;
  if (!absl::SimpleAtoi(file.fields["steps"], &steps) || steps < 0) {
    return absl::DataLossError(absl::StrCat("agent file ", path, ": bad steps"));
  }
  nn::Mlp actor = actor_;
  nn::Mlp critic = critic_;
  if (absl::Status s = nn::DeserializeMlp(file.networks[0], &actor); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("agent file ", path, ": actor: ", s.message()));
  }
  if (absl::Status s = nn::DeserializeMlp(file.networks[1], &critic); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("agent file ", path, ": critic: ", s.message()));
  }
  actor_ = std::move(actor);
  critic_ = std::move(critic);
  RETURN_IF_ERROR(actor_target_.CopyFrom(actor_));
  RETURN_IF_ERROR(critic_target_.CopyFrom(critic_));
  steps_ = steps;
  return absl::OkStatus();
}

}  // namespace gymrpc::agents
