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
      terminated_(capacity),
      return_steps_(capacity) {}

int64_t ReplayBuffer::Add(const float* observation, const float* action, float reward,
                          const float* next_observation, bool terminated, int return_steps) {
  const int64_t slot = next_;
  observations_.col(slot) = Eigen::Map<const Eigen::VectorXf>(observation, observation_size_);
  actions_.col(slot) = Eigen::Map<const Eigen::VectorXf>(action, action_size_);
  rewards_(slot) = reward;
  next_observations_.col(slot) =
      Eigen::Map<const Eigen::VectorXf>(next_observation, observation_size_);
  terminated_(slot) = terminated ? 1.0f : 0.0f;
  return_steps_(slot) = static_cast<float>(return_steps);
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
  return slot;
}

void ReplayBuffer::Resize(int batch_size, Batch* batch) const {
  batch->observations.resize(observation_size_, batch_size);
  batch->actions.resize(action_size_, batch_size);
  batch->rewards.resize(batch_size);
  batch->next_observations.resize(observation_size_, batch_size);
  batch->terminated.resize(batch_size);
  batch->return_steps.resize(batch_size);
}

void ReplayBuffer::Copy(int64_t slot, int column, Batch* batch) const {
  batch->observations.col(column) = observations_.col(slot);
  batch->actions.col(column) = actions_.col(slot);
  batch->rewards(column) = rewards_(slot);
  batch->next_observations.col(column) = next_observations_.col(slot);
  batch->terminated(column) = terminated_(slot);
  batch->return_steps(column) = return_steps_(slot);
}

void ReplayBuffer::Sample(int batch_size, Rng& rng, Batch* batch) const {
  assert(size_ > 0);
  Resize(batch_size, batch);
  for (int i = 0; i < batch_size; ++i) Copy(rng.Integers(0, size_), i, batch);
}

void ReplayBuffer::Gather(std::span<const int64_t> slots, Batch* batch) const {
  Resize(static_cast<int>(slots.size()), batch);
  for (size_t i = 0; i < slots.size(); ++i) {
    assert(slots[i] >= 0 && slots[i] < size_);
    Copy(slots[i], static_cast<int>(i), batch);
  }
}

}  // namespace gymrpc::agents
