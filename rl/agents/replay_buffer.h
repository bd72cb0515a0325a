// ReplayBuffer: the experience memory of DQN and DDPG. A ring of fixed capacity holding
// (observation, action, reward, next observation, terminated) as float columns, sampled
// uniformly into preallocated batch matrices (one sample per column, the layout of
// rl/nn), so training allocates nothing per step.
//
// Only `terminated` is stored: a transition cut by a time limit keeps its bootstrap (its
// next observation still has a value), as Stable-Baselines3 and CleanRL do.
#ifndef GYMRPC_RL_AGENTS_REPLAY_BUFFER_H_
#define GYMRPC_RL_AGENTS_REPLAY_BUFFER_H_

#include <Eigen/Dense>
#include <cstdint>

#include "common/rng.h"

namespace gymrpc::agents {

class ReplayBuffer {
 public:
  // A sampled batch: column i of each matrix is sample i.
  struct Batch {
    Eigen::MatrixXf observations;       // observation_size x batch
    Eigen::MatrixXf actions;            // action_size x batch
    Eigen::RowVectorXf rewards;         // 1 x batch
    Eigen::MatrixXf next_observations;  // observation_size x batch
    Eigen::RowVectorXf terminated;      // 1 x batch, 1 where the MDP ended
  };

  ReplayBuffer(int64_t capacity, int observation_size, int action_size);

  // Stores one transition, overwriting the oldest once full. The arrays hold observation_size
  // and action_size floats.
  void Add(const float* observation, const float* action, float reward,
           const float* next_observation, bool terminated);

  // Fills `batch` with `batch_size` transitions drawn uniformly with replacement (resizing its
  // matrices only when the size changes). Requires size() > 0.
  void Sample(int batch_size, Rng& rng, Batch* batch) const;

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int observation_size() const { return observation_size_; }
  int action_size() const { return action_size_; }

 private:
  int64_t capacity_;
  int observation_size_;
  int action_size_;
  int64_t size_ = 0;
  int64_t next_ = 0;
  Eigen::MatrixXf observations_;
  Eigen::MatrixXf actions_;
  Eigen::RowVectorXf rewards_;
  Eigen::MatrixXf next_observations_;
  Eigen::RowVectorXf terminated_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_REPLAY_BUFFER_H_
