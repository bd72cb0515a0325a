// ReplayBuffer: the experience memory of DQN, DDPG, TD3 and SAC. A ring of fixed capacity
// holding (observation, action, reward, next observation, terminated, return steps) as float
// columns, sampled uniformly (or at given slots, prioritized_replay.h) into preallocated batch
// matrices (one sample per column, the layout of rl/nn), so training allocates nothing per
// step.
//
// Only `terminated` is stored: a transition cut by a time limit keeps its bootstrap (its
// next observation still has a value), as Stable-Baselines3 and CleanRL do. A transition may
// carry an n-step return (n_step_returns.h): its reward is then the discounted sum of
// `return_steps` rewards, and its next observation the one after the last of them.
#ifndef GYMRPC_RL_AGENTS_REPLAY_BUFFER_H_
#define GYMRPC_RL_AGENTS_REPLAY_BUFFER_H_

#include <Eigen/Dense>
#include <cstdint>
#include <span>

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
    // 1 x batch, the number of rewards summed in `rewards` (1 but for n-step returns); a batch
    // built by hand may leave it empty, meaning 1 each.
    Eigen::RowVectorXf return_steps;
  };

  ReplayBuffer(int64_t capacity, int observation_size, int action_size);

  // Stores one transition, overwriting the oldest once full, and returns the slot it went to.
  // The arrays hold observation_size and action_size floats.
  int64_t Add(const float* observation, const float* action, float reward,
              const float* next_observation, bool terminated, int return_steps = 1);

  // Fills `batch` with `batch_size` transitions drawn uniformly with replacement (resizing its
  // matrices only when the size changes). Requires size() > 0.
  void Sample(int batch_size, Rng& rng, Batch* batch) const;
  // Fills `batch` with the transitions in `slots` (each < size()), in order.
  void Gather(std::span<const int64_t> slots, Batch* batch) const;

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int observation_size() const { return observation_size_; }
  int action_size() const { return action_size_; }

 private:
  void Resize(int batch_size, Batch* batch) const;
  void Copy(int64_t slot, int column, Batch* batch) const;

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
  Eigen::RowVectorXf return_steps_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_REPLAY_BUFFER_H_
