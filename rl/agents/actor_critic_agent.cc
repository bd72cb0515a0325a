#include "rl/agents/actor_critic_agent.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "rl/agents/rng_streams.h"

namespace gymrpc::agents {

void ReadActorCriticConfig(Hyperparameters& h, ActorCriticConfig* c) {
  c->observation_scaling = ReadObservationScaling(h);
  std::vector<int64_t> default_hidden(c->hidden.begin(), c->hidden.end());
  std::vector<int64_t> hidden = h.IntList("hidden", default_hidden);
  c->hidden.assign(hidden.begin(), hidden.end());
  const std::string default_activation(nn::ActivationName(c->activation));
  c->activation = h.Choice("activation", default_activation, {"relu", "tanh"}) == "tanh"
                      ? nn::Activation::kTanh
                      : nn::Activation::kRelu;
  c->actor_learning_rate = h.Double("actor_learning_rate", c->actor_learning_rate, 0.0);
  c->critic_learning_rate = h.Double("critic_learning_rate", c->critic_learning_rate, 0.0);
  c->discount = h.Double("discount", c->discount, 0.0, 1.0);
  c->tau = h.Double("tau", c->tau, 0.0, 1.0);
  c->buffer_size = h.Int("buffer_size", c->buffer_size, 1, int64_t{1} << 30);
  c->batch_size = static_cast<int>(h.Int("batch_size", c->batch_size, 1, 1 << 20));
  c->learning_starts = h.Int("learning_starts", c->learning_starts, 0);
  c->train_frequency = h.Int("train_frequency", c->train_frequency, 1);
  c->gradient_steps = h.Int("gradient_steps", c->gradient_steps, 0);
}

absl::Status ValidateActorCriticConfig(const ActorCriticConfig& config, const std::string& agent) {
  if (!(config.discount >= 0.0 && config.discount <= 1.0) ||
      !(config.tau >= 0.0 && config.tau <= 1.0) || config.batch_size < 1 ||
      config.buffer_size < 1 || config.train_frequency < 1) {
    return absl::InvalidArgumentError(absl::StrCat(agent, ": a setting is out of range"));
  }
  return absl::OkStatus();
}

nn::MlpConfig ActorMlpConfig(const ActorCriticConfig& config, int input_size, int output_size,
                             nn::Activation output_activation) {
  nn::MlpConfig mlp;
  mlp.input_size = input_size;
  mlp.hidden_sizes = config.hidden;
  mlp.output_size = output_size;
  mlp.hidden_activation = config.activation;
  mlp.output_activation = output_activation;
  return mlp;
}

nn::MlpConfig CriticMlpConfig(const ActorCriticConfig& config, int input_size, int action_size) {
  return ActorMlpConfig(config, input_size + action_size, 1, nn::Activation::kIdentity);
}

ActorCriticAgent::ActorCriticAgent(Space observation_space, Space action_space,
                                   const ActorCriticConfig& config, ObservationEncoder encoder,
                                   BoxActionScaling scaling, uint64_t seed)
    : observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)),
      config_(config),
      encoder_(std::move(encoder)),
      scaling_(std::move(scaling)),
      input_size_(encoder_.size()),
      action_size_(scaling_.size()),
      buffer_(config.buffer_size, input_size_, action_size_),
      explore_rng_(StreamSeed(seed, RngStream::kExplore)),
      sample_rng_(StreamSeed(seed, RngStream::kReplaySample)),
      act_input_(input_size_),
      act_u_(action_size_),
      obs_buf_(input_size_),
      next_obs_buf_(input_size_),
      u_buf_(action_size_) {}

Tensor ActorCriticAgent::Act(const Tensor& observation, bool explore) {
  if (explore && steps_ < config_.learning_starts) {
    for (int i = 0; i < action_size_; ++i) {
      act_u_(i) = static_cast<float>(explore_rng_.Uniform(-1.0, 1.0));
    }
  } else {
    encoder_.Encode(observation, act_input_.data());
    PolicyAction(act_input_, explore, &act_u_);
  }
  return scaling_.ToTensor(act_u_.data());
}

void ActorCriticAgent::Observe(const Experience& experience) {
  encoder_.Encode(experience.observation, obs_buf_.data());
  encoder_.Encode(experience.next_observation, next_obs_buf_.data());
  scaling_.FromEnv(experience.action, u_buf_.data());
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

std::map<std::string, std::string> ActorCriticAgent::FileFields() const {
  return {{"observation_space", observation_space_.ToString()},
          {"observation_scaling", ObservationScalingName(encoder_.scaling())},
          {"action_space", action_space_.ToString()}};
}

}  // namespace gymrpc::agents
