#include "rl/agents/prioritized_replay.h"

#include <algorithm>
#include <cmath>

namespace gymrpc::agents {

PrioritizedReplayConfig ReadPrioritizedReplayConfig(Hyperparameters& h) {
  PrioritizedReplayConfig c;
  c.alpha = h.Double("prioritized_replay_alpha", c.alpha, 0.0);
  c.beta = h.Double("prioritized_replay_beta", c.beta, 0.0, 1.0);
  c.beta_steps = h.Int("prioritized_replay_beta_steps", c.beta_steps, 1);
  c.epsilon = h.Double("prioritized_replay_epsilon", c.epsilon, 1e-12);
  return c;
}

absl::Status ValidatePrioritizedReplayConfig(const PrioritizedReplayConfig& c) {
  if (!(c.alpha >= 0.0) || !std::isfinite(c.alpha) || !(c.beta >= 0.0 && c.beta <= 1.0) ||
      c.beta_steps < 1 || !(c.epsilon > 0.0) || !std::isfinite(c.epsilon)) {
    return absl::InvalidArgumentError(
        "prioritized replay: expected alpha >= 0, 0 <= beta <= 1, beta_steps >= 1 and "
        "epsilon > 0");
  }
  return absl::OkStatus();
}

double PrioritizedReplayBeta(const PrioritizedReplayConfig& config, int64_t steps) {
  const double fraction = std::min(1.0, static_cast<double>(std::max<int64_t>(steps, 0)) /
                                            static_cast<double>(config.beta_steps));
  return config.beta + (1.0 - config.beta) * fraction;
}

ReplayPriorities::ReplayPriorities(int64_t capacity, const PrioritizedReplayConfig& config)
    : config_(config), tree_(capacity) {}

void ReplayPriorities::Added(int64_t slot) {
  tree_.Set(slot, std::pow(max_priority_, config_.alpha));
}

void ReplayPriorities::Sample(int batch_size, int64_t size, double beta, Rng& rng,
                              std::vector<int64_t>* slots, Eigen::RowVectorXf* weights) const {
  slots->resize(batch_size);
  if (weights->size() != batch_size) weights->resize(batch_size);
  const double total = tree_.Total();
  const double segment = total / batch_size;
  double max_weight = 0.0;
  for (int j = 0; j < batch_size; ++j) {
    const double mass = std::min((j + rng.Uniform()) * segment, std::nextafter(total, 0.0));
    const int64_t slot = tree_.Find(mass);
    (*slots)[j] = slot;
    const double weight = std::pow(static_cast<double>(size) * tree_.Get(slot) / total, -beta);
    (*weights)(j) = static_cast<float>(weight);
    max_weight = std::max(max_weight, weight);
  }
  *weights /= static_cast<float>(max_weight);
}

void ReplayPriorities::Update(std::span<const int64_t> slots, const Eigen::RowVectorXf& td_errors) {
  for (size_t j = 0; j < slots.size(); ++j) {
    const double priority = std::abs(static_cast<double>(td_errors(j))) + config_.epsilon;
    max_priority_ = std::max(max_priority_, priority);
    tree_.Set(slots[j], std::pow(priority, config_.alpha));
  }
}

}  // namespace gymrpc::agents
