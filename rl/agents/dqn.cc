#include "rl/agents/dqn.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/agents/exploration.h"
#include "rl/agents/rng_streams.h"
#include "rl/nn/loss.h"
#include "rl/nn/mlp_file.h"

namespace gymrpc::agents {
absl::StatusOr<DqnConfig> ReadDqnConfig(Hyperparameters& h) {
  DqnConfig c;
  c.observation_scaling = ReadObservationScaling(h);
  std::vector<int64_t> default_hidden(c.hidden.begin(), c.hidden.end());
  std::vector<int64_t> hidden = h.IntList("hidden", default_hidden);
  c.hidden.assign(hidden.begin(), hidden.end());
  c.activation = h.Choice("activation", "relu", {"relu", "tanh"}) == "tanh" ? nn::Activation::kTanh
                                                                            : nn::Activation::kRelu;
  c.dueling = h.Bool("dueling", c.dueling);
  c.double_dqn = h.Bool("double_dqn", c.double_dqn);
  c.huber = h.Choice("loss", "huber", {"huber", "mse"}) == "huber";
  const ScheduleConfig& lr = c.learning_rate;
  c.learning_rate = ReadScheduleConfig(h, "learning_rate",
                                       {.initial = lr.initial,
                                        .floor = lr.floor,
                                        .kind = lr.kind,
                                        .decay = lr.decay,
                                        .decay_duration = lr.decay_duration,
                                        .min_value = 0.0},
                                       "steps");
  c.max_grad_norm = h.Double("max_grad_norm", c.max_grad_norm, 1e-12);
  c.discount = h.Double("discount", c.discount, 0.0, 1.0);
  c.n_steps = static_cast<int>(h.Int("n_steps", c.n_steps, 1, 1000));
  c.buffer_size = h.Int("buffer_size", c.buffer_size, 1, int64_t{1} << 30);
  c.batch_size = static_cast<int>(h.Int("batch_size", c.batch_size, 1, 1 << 20));
  c.learning_starts = h.Int("learning_starts", c.learning_starts, 0);
  c.train_frequency = h.Int("train_frequency", c.train_frequency, 1);
  c.gradient_steps = h.Int("gradient_steps", c.gradient_steps, 0);
  c.target_update_interval = h.Int("target_update_interval", c.target_update_interval, 1);
  c.tau = h.Double("tau", c.tau, 0.0, 1.0);
  const ScheduleConfig& e = c.epsilon;
  c.epsilon = ReadScheduleConfig(h, "epsilon",
                                 {.initial = e.initial,
                                  .floor = e.floor,
                                  .kind = e.kind,
                                  .decay = e.decay,
                                  .decay_duration = e.decay_duration,
                                  .min_value = 0.0,
                                  .max_value = 1.0},
                                 "steps");
  c.prioritized_replay = h.Bool("prioritized_replay", c.prioritized_replay);
  if (c.prioritized_replay) c.prioritized = ReadPrioritizedReplayConfig(h);
  RETURN_IF_ERROR(h.Finish());
  return c;
}

absl::StatusOr<std::unique_ptr<DqnAgent>> DqnAgent::Make(const Space& observation_space,
                                                         const Space& action_space,
                                                         Hyperparameters& hyperparameters,
                                                         uint64_t seed) {
  ASSIGN_OR_RETURN(DqnConfig config, ReadDqnConfig(hyperparameters));
  return Make(observation_space, action_space, config, seed);
}

absl::StatusOr<std::unique_ptr<DqnAgent>> DqnAgent::Make(const Space& observation_space,
                                                         const Space& action_space,
                                                         const DqnConfig& config, uint64_t seed) {
  if (action_space.kind() != Space::Kind::kDiscrete) {
    return absl::InvalidArgumentError(
        absl::StrCat("dqn needs a Discrete action space, not ", action_space.ToString()));
  }
  ASSIGN_OR_RETURN(ObservationEncoder encoder,
                   ObservationEncoder::Make(observation_space, config.observation_scaling));
  const int input_size = encoder.size();
  if (!(config.discount >= 0.0 && config.discount <= 1.0) ||
      !(config.tau >= 0.0 && config.tau <= 1.0) || config.batch_size < 1 ||
      config.buffer_size < 1 || config.train_frequency < 1 || config.target_update_interval < 1 ||
      !(config.max_grad_norm > 0.0) || config.n_steps < 1) {
    return absl::InvalidArgumentError("dqn: a setting is out of range");
  }
  if (config.prioritized_replay)
    RETURN_IF_ERROR(ValidatePrioritizedReplayConfig(config.prioritized));
  const int num_actions = static_cast<int>(action_space.n());
  nn::MlpConfig mlp;
  mlp.input_size = input_size;
  mlp.hidden_sizes = config.hidden;
  mlp.output_size = config.dueling ? num_actions + 1 : num_actions;
  mlp.hidden_activation = config.activation;
  ASSIGN_OR_RETURN(nn::Mlp q, nn::Mlp::Create(mlp, StreamSeed(seed, RngStream::kNetworkInit)));
  ASSIGN_OR_RETURN(Schedule learning_rate, Schedule::Make(config.learning_rate));
  ASSIGN_OR_RETURN(nn::Adam adam, nn::Adam::Create(q, {.learning_rate = learning_rate.Value(0)}));
  ASSIGN_OR_RETURN(Schedule epsilon, Schedule::Make(config.epsilon));
  return std::unique_ptr<DqnAgent>(
      new DqnAgent(observation_space, action_space, config, std::move(encoder), std::move(q),
                   std::move(adam), std::move(epsilon), std::move(learning_rate), seed));
}

DqnAgent::DqnAgent(Space observation_space, Space action_space, const DqnConfig& config,
                   ObservationEncoder encoder, nn::Mlp q, nn::Adam adam, Schedule epsilon,
                   Schedule learning_rate, uint64_t seed)
    : observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)),
      config_(config),
      encoder_(std::move(encoder)),
      input_size_(encoder_.size()),
      num_actions_(static_cast<int>(action_space_.n())),
      q_(std::move(q)),
      target_(q_),
      adam_(std::move(adam)),
      epsilon_schedule_(std::move(epsilon)),
      learning_rate_schedule_(std::move(learning_rate)),
      buffer_(config.buffer_size, input_size_, 1),
      n_step_returns_(config.n_steps, config.discount, input_size_, 1),
      explore_rng_(StreamSeed(seed, RngStream::kExplore)),
      sample_rng_(StreamSeed(seed, RngStream::kReplaySample)),
      act_input_(input_size_),
      act_values_(num_actions_),
      obs_buf_(input_size_),
      next_obs_buf_(input_size_) {
  const int b = config_.batch_size;
  for (int k = 0; k <= config_.n_steps; ++k) {
    discount_powers_.push_back(static_cast<float>(std::pow(config_.discount, k)));
  }
  if (config_.prioritized_replay) priorities_.emplace(config_.buffer_size, config_.prioritized);
  added_slots_.reserve(config_.n_steps);
  sampled_slots_.reserve(b);
  weights_.resize(b);
  td_errors_.resize(b);
  q_.Reserve(b);
  target_.Reserve(b);
  q_work_.resize(num_actions_, b);
  q_next_.resize(num_actions_, b);
  next_argmax_.resize(b);
  targets_.resize(b);
  predictions_.resize(b);
  loss_grad_.resize(b);
  grad_q_.resize(num_actions_, b);
  grad_out_.resize(q_.output_size(), b);
}

void DqnAgent::ToQ(const nn::Mlp::ConstMatrixMap& out, Eigen::MatrixXf* q) {
  if (q->rows() != num_actions_ || q->cols() != out.cols()) q->resize(num_actions_, out.cols());
  if (config_.dueling) {
    DuelingCombine<float>(out, *q);
  } else {
    *q = out;
  }
}

const Eigen::MatrixXf& DqnAgent::QValues(const Eigen::Ref<const Eigen::MatrixXf>& observations) {
  ToQ(*q_.Forward(observations), &q_eval_);
  return q_eval_;
}

Tensor DqnAgent::Act(const Tensor& observation, bool explore) {
  int64_t action = 0;
  if (explore && steps_ < config_.learning_starts) {
    action = explore_rng_.Integers(0, num_actions_);
  } else {
    encoder_.Encode(observation, act_input_.data());
    const Eigen::MatrixXf& q = QValues(act_input_);
    for (int a = 0; a < num_actions_; ++a) act_values_[a] = q(a, 0);
    action = explore ? EpsilonGreedyAction(act_values_, epsilon(), explore_rng_)
                     : FirstGreedyAction(act_values_);
  }
  return Tensor::Scalar(action_space_.start() + action);
}

void DqnAgent::ComputeTargets(const ReplayBuffer::Batch& batch, Eigen::RowVectorXf* targets) {
  const Eigen::Index b = batch.rewards.size();
  if (static_cast<Eigen::Index>(next_argmax_.size()) < b) next_argmax_.resize(b);
  if (config_.double_dqn) {
    ToQ(*q_.Forward(batch.next_observations), &q_next_);
    for (Eigen::Index j = 0; j < b; ++j) {
      Eigen::Index best = 0;
      q_next_.col(j).maxCoeff(&best);
      next_argmax_[j] = static_cast<int>(best);
    }
  }
  ToQ(*target_.Forward(batch.next_observations), &q_next_);
  if (targets->size() != b) targets->resize(b);
  const bool one_step = batch.return_steps.size() == 0;
  for (Eigen::Index j = 0; j < b; ++j) {
    const float next = config_.double_dqn ? q_next_(next_argmax_[j], j) : q_next_.col(j).maxCoeff();
    const int k = one_step ? 1 : static_cast<int>(batch.return_steps(j));
    (*targets)(j) = batch.rewards(j) + discount_powers_[k] * (1.0f - batch.terminated(j)) * next;
  }
}

float DqnAgent::TrainOnBatch(const ReplayBuffer::Batch& batch, const Eigen::RowVectorXf* weights,
                             Eigen::RowVectorXf* td_errors) {
  const Eigen::Index b = batch.rewards.size();
  ComputeTargets(batch, &targets_);
  ToQ(*q_.Forward(batch.observations), &q_work_);
  if (predictions_.size() != b) {
    predictions_.resize(b);
    loss_grad_.resize(b);
  }
  double max_q = 0.0;
  for (Eigen::Index j = 0; j < b; ++j) {
    predictions_(j) = q_work_(static_cast<Eigen::Index>(batch.actions(0, j)), j);
    max_q += q_work_.col(j).maxCoeff();
  }
  float loss = config_.huber ? *nn::HuberLoss(predictions_, targets_, loss_grad_)
                             : *nn::MseLoss(predictions_, targets_, loss_grad_);
  if (td_errors != nullptr) *td_errors = targets_ - predictions_;
  if (weights != nullptr) {
    // The mean of w_j l(d_j): the gradient is w_j l'(d_j) / b.
    loss_grad_.array() *= weights->array();
    double weighted = 0.0;
    for (Eigen::Index j = 0; j < b; ++j) {
      const double d = predictions_(j) - targets_(j);
      const double l = !config_.huber       ? d * d
                       : std::abs(d) <= 1.0 ? 0.5 * d * d
                                            : std::abs(d) - 0.5;
      weighted += (*weights)(j)*l;
    }
    loss = static_cast<float>(weighted / static_cast<double>(b));
  }
  if (grad_q_.cols() != b) grad_q_.resize(num_actions_, b);
  grad_q_.setZero();
  for (Eigen::Index j = 0; j < b; ++j) {
    grad_q_(static_cast<Eigen::Index>(batch.actions(0, j)), j) = loss_grad_(j);
  }
  q_.ZeroGrad();
  if (config_.dueling) {
    if (grad_out_.cols() != b) grad_out_.resize(q_.output_size(), b);
    DuelingBackward<float>(grad_q_, grad_out_);
    (void)q_.Backward(grad_out_);
  } else {
    (void)q_.Backward(grad_q_);
  }
  (void)nn::ClipGradNorm(q_, static_cast<float>(config_.max_grad_norm));
  (void)adam_.SetLearningRate(learning_rate());
  (void)adam_.Step(q_);

  recent_loss_.Add(loss);
  recent_q_.Add(max_q / static_cast<double>(b));
  return loss;
}

void DqnAgent::PrioritizeAdded() {
  if (priorities_) {
    for (int64_t slot : added_slots_) priorities_->Added(slot);
  }
  added_slots_.clear();
}

void DqnAgent::Observe(const Experience& experience) {
  encoder_.Encode(experience.observation, obs_buf_.data());
  encoder_.Encode(experience.next_observation, next_obs_buf_.data());
  const float action = static_cast<float>(experience.action.AsInt64(0) - action_space_.start());
  n_step_returns_.Add(obs_buf_.data(), &action, static_cast<float>(experience.reward),
                      next_obs_buf_.data(), experience.terminated, experience.truncated, buffer_,
                      &added_slots_);
  PrioritizeAdded();
  ++steps_;
  if (steps_ > config_.learning_starts && steps_ % config_.train_frequency == 0 &&
      buffer_.size() > 0) {
    for (int64_t i = 0; i < config_.gradient_steps; ++i) {
      if (priorities_) {
        const double beta = PrioritizedReplayBeta(config_.prioritized, steps_);
        priorities_->Sample(config_.batch_size, buffer_.size(), beta, sample_rng_, &sampled_slots_,
                            &weights_);
        buffer_.Gather(sampled_slots_, &batch_);
        TrainOnBatch(batch_, &weights_, &td_errors_);
        priorities_->Update(sampled_slots_, td_errors_);
      } else {
        buffer_.Sample(config_.batch_size, sample_rng_, &batch_);
        TrainOnBatch(batch_);
      }
    }
  }
  if (steps_ % config_.target_update_interval == 0) {
    if (config_.tau >= 1.0) {
      (void)target_.CopyFrom(q_);
    } else {
      (void)target_.SoftUpdateFrom(q_, static_cast<float>(config_.tau));
    }
  }
}

void DqnAgent::EndEpisode() {
  n_step_returns_.Flush(buffer_, &added_slots_);
  PrioritizeAdded();
}

std::map<std::string, double> DqnAgent::Metrics() const {
  return {{"epsilon", epsilon()},
          {"learning_rate", learning_rate()},
          {"loss", recent_loss_.Mean()},
          {"q", recent_q_.Mean()},
          {"steps", static_cast<double>(steps_)}};
}

std::map<std::string, std::string> DqnAgent::FileFields() const {
  return {{"observation_space", observation_space_.ToString()},
          {"observation_scaling", ObservationScalingName(encoder_.scaling())},
          {"action_space", action_space_.ToString()},
          {"dueling", config_.dueling ? "true" : "false"}};
}

absl::Status DqnAgent::Save(const std::string& path) const {
  AgentFile file;
  file.fields = FileFields();
  file.fields["kind"] = "dqn";
  file.fields["steps"] = absl::StrCat(steps_);
  file.networks.push_back(nn::SerializeMlp(q_));
  return file.Save(path);
}

absl::Status DqnAgent::Load(const std::string& path) {
  ASSIGN_OR_RETURN(AgentFile file, AgentFile::Load(path, "dqn", FileFields(), 1));
  int64_t steps = 0;
  if (!absl::SimpleAtoi(file.fields["steps"], &steps) || steps < 0) {
    return absl::DataLossError(absl::StrCat("agent file ", path, ": bad steps"));
  }
  nn::Mlp q = q_;
  if (absl::Status status = nn::DeserializeMlp(file.networks[0], &q); !status.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("agent file ", path, ": Q network: ", status.message()));
  }
  q_ = std::move(q);
  RETURN_IF_ERROR(target_.CopyFrom(q_));
  steps_ = steps;
  return absl::OkStatus();
}

}  // namespace gymrpc::agents
