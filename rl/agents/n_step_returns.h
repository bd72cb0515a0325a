// NStepReturns: turns the steps of an episode, shown in order, into n-step transitions for the
// replay buffer (Sutton and Barto, section 7.1; Rainbow's multi-step DQN):
//   (s_t, a_t, R_t = r_t + g r_{t+1} + ... + g^{k-1} r_{t+k-1}, s_{t+k}, terminated, k)
// with k = n while the episode goes on. An episode end inside the window cuts it: every pending
// step is stored with the rewards up to the end and the end's next observation, and k the steps
// that remain; a termination stops the bootstrap (terminated is stored), a truncation does not
// (the value of the last next observation is still there to bootstrap from, discounted by g^k).
// The learner then bootstraps with y = R + g^k (1 - terminated) Q(s_{t+k}).
//
// With n = 1 every step is stored at once, as it came.
#ifndef GYMRPC_RL_AGENTS_N_STEP_RETURNS_H_
#define GYMRPC_RL_AGENTS_N_STEP_RETURNS_H_

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "rl/agents/replay_buffer.h"

namespace gymrpc::agents {

class NStepReturns {
 public:
  // n >= 1; the arrays given to Add hold observation_size and action_size floats.
  NStepReturns(int n, double discount, int observation_size, int action_size);

  // Takes the next step of the episode and stores in `buffer` the transitions it completes:
  // the oldest pending one once n are pending, or all of them when the episode ends here
  // (terminated or truncated). The slots they went to are appended to `slots`.
  void Add(const float* observation, const float* action, float reward,
           const float* next_observation, bool terminated, bool truncated, ReplayBuffer& buffer,
           std::vector<int64_t>* slots);
  // Stores the pending steps as if the episode were truncated after the last one (an episode
  // dropped before its end still has the value of its last next observation).
  void Flush(ReplayBuffer& buffer, std::vector<int64_t>* slots);

  // Steps taken but not yet stored (< n).
  int pending() const { return count_; }
  int n() const { return n_; }

 private:
  // Stores the oldest pending step with the rewards of every pending step and pops it.
  void StoreOldest(bool terminated, ReplayBuffer& buffer, std::vector<int64_t>* slots);

  int n_;
  double discount_;
  // A ring of the pending steps: column (first_ + i) % n is pending step i.
  Eigen::MatrixXf observations_;
  Eigen::MatrixXf actions_;
  std::vector<float> rewards_;
  Eigen::VectorXf next_observation_;  // that of the latest step
  int first_ = 0;
  int count_ = 0;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_N_STEP_RETURNS_H_
