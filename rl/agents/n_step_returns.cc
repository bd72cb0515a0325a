#include "rl/agents/n_step_returns.h"

namespace gymrpc::agents {

NStepReturns::NStepReturns(int n, double discount, int observation_size, int action_size)
    : n_(n),
      discount_(discount),
      observations_(observation_size, n),
      actions_(action_size, n),
      rewards_(n),
      next_observation_(observation_size) {}

void NStepReturns::Add(const float* observation, const float* action, float reward,
                       const float* next_observation, bool terminated, bool truncated,
                       ReplayBuffer& buffer, std::vector<int64_t>* slots) {
  const int column = (first_ + count_) % n_;
  observations_.col(column) = Eigen::Map<const Eigen::VectorXf>(observation, observations_.rows());
  actions_.col(column) = Eigen::Map<const Eigen::VectorXf>(action, actions_.rows());
  rewards_[column] = reward;
  next_observation_ = Eigen::Map<const Eigen::VectorXf>(next_observation, observations_.rows());
  ++count_;
  if (terminated || truncated) {
    while (count_ > 0) StoreOldest(terminated, buffer, slots);
  } else if (count_ == n_) {
    StoreOldest(false, buffer, slots);
  }
}

void NStepReturns::Flush(ReplayBuffer& buffer, std::vector<int64_t>* slots) {
  while (count_ > 0) StoreOldest(false, buffer, slots);
}

void NStepReturns::StoreOldest(bool terminated, ReplayBuffer& buffer, std::vector<int64_t>* slots) {
  double total = 0.0;
  double weight = 1.0;
  for (int i = 0; i < count_; ++i) {
    total += weight * static_cast<double>(rewards_[(first_ + i) % n_]);
    weight *= discount_;
  }
  slots->push_back(buffer.Add(observations_.col(first_).data(), actions_.col(first_).data(),
                              static_cast<float>(total), next_observation_.data(), terminated,
                              count_));
  first_ = (first_ + 1) % n_;
  --count_;
}

}  // namespace gymrpc::agents
