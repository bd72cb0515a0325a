#include "rl/agents/replay_buffer.h"

#include <cassert>

namespace gymrpc::agents {

ReplayBuffer::ReplayBuffer(int64_t capacity, int observation_size, int action_size)
    : capacity_(capacity),
      observation_size_(observation_size),
      action_size_(action_size),
      observations_(observation_size, capacity),
      actions_(action_size, capacity),
      rewards_(capacity),
      next_observations_(observation_size, capacity),
      terminated_(capacity) {}

void ReplayBuffer::Add(const float* observation, const float* action, float reward,
                       const float* next_observation, bool terminated) {
  observations_.col(next_) = Eigen::Map<const Eigen::VectorXf>(observation, observation_size_);
  actions_.col(next_) = Eigen::Map<const Eigen::VectorXf>(action, action_size_);
  rewards_(next_) = reward;
  next_observations_.col(next_) =
      Eigen::Map<const Eigen::VectorXf>(next_observation, observation_size_);
  terminated_(next_) = terminated ? 1.0f : 0.0f;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayBuffer::Sample(int batch_size, Rng& rng, Batch* batch) const {
  assert(size_ > 0);
  batch->observations.resize(observation_size_, batch_size);
  batch->actions.resize(action_size_, batch_size);
  batch->rewards.resize(batch_size);
  batch->next_observations.resize(observation_size_, batch_size);
  batch->terminated.resize(batch_size);
  for (int i = 0; i < batch_size; ++i) {
    const int64_t j = rng.Integers(0, size_);
    batch->observations.col(i) = observations_.col(j);
    batch->actions.col(i) = actions_.col(j);
    batch->rewards(i) = rewards_(j);
    batch->next_observations.col(i) = next_observations_.col(j);
    batch->terminated(i) = terminated_(j);
  }
}

}  // namespace gymrpc::agents
