// ReplayPriorities: proportional prioritized experience replay (Schaul et al. 2016, "Prioritized
// Experience Replay", the proportional variant) over the slots of a ReplayBuffer. Slot i has
// priority p_i = (|delta_i| + epsilon)^alpha after its last TD error delta_i, and a new slot the
// largest priority seen so far (1 at first), so that every transition is replayed soon after it
// arrives. A batch is drawn with P(i) = p_i / sum_k p_k, stratified as in the paper: the total
// is cut into batch_size equal segments and one slot is drawn uniformly within each. Each
// sample is weighted against the bias this brings by
//   w_i = (N P(i))^-beta / max_j w_j     (N stored transitions, max over the batch, as the
//                                         paper's Algorithm 1 writes it)
// with beta annealed towards 1 by the learner. The sums live in a SumTree (sum_tree.h).
//
// Hyperparameters (gymrpc-train flags of DQN, read with --prioritized_replay=true):
//   prioritized_replay_alpha        0.6      how much the TD error matters (0: uniform)
//   prioritized_replay_beta         0.4      the importance weights' initial exponent ...
//   prioritized_replay_beta_steps   100000   ... reaching 1 linearly after this many steps;
//                                            set it to the run's --steps (the agent does not
//                                            see the budget)
//   prioritized_replay_epsilon      1e-6     keeps a priority above 0
#ifndef GYMRPC_RL_AGENTS_PRIORITIZED_REPLAY_H_
#define GYMRPC_RL_AGENTS_PRIORITIZED_REPLAY_H_

#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "common/rng.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/sum_tree.h"

namespace gymrpc::agents {

struct PrioritizedReplayConfig {
  double alpha = 0.6;
  double beta = 0.4;
  int64_t beta_steps = 100000;
  double epsilon = 1e-6;
};

// Reads the names above (parse errors go to `hyperparameters`' Finish()).
PrioritizedReplayConfig ReadPrioritizedReplayConfig(Hyperparameters& hyperparameters);
// InvalidArgument unless alpha >= 0, 0 <= beta <= 1, beta_steps >= 1 and epsilon > 0.
absl::Status ValidatePrioritizedReplayConfig(const PrioritizedReplayConfig& config);

// beta after `steps` steps: from config.beta linearly to 1 at config.beta_steps.
double PrioritizedReplayBeta(const PrioritizedReplayConfig& config, int64_t steps);

class ReplayPriorities {
 public:
  ReplayPriorities(int64_t capacity, const PrioritizedReplayConfig& config);

  // Slot `slot` was just written: it gets the largest priority so far.
  void Added(int64_t slot);
  // Draws batch_size slots of the first `size` (> 0, all written) into `slots` and their
  // importance weights for exponent beta into `weights` (resized only when the size changes).
  void Sample(int batch_size, int64_t size, double beta, Rng& rng, std::vector<int64_t>* slots,
              Eigen::RowVectorXf* weights) const;
  // p_i <- (|td_errors(j)| + epsilon)^alpha for i = slots[j] (a slot drawn twice keeps its
  // last).
  void Update(std::span<const int64_t> slots, const Eigen::RowVectorXf& td_errors);

  // P(i), p_i / sum_k p_k.
  double Probability(int64_t slot) const { return tree_.Get(slot) / tree_.Total(); }
  // The largest |delta| + epsilon seen (1 before any update), before the exponent alpha.
  double max_priority() const { return max_priority_; }

 private:
  PrioritizedReplayConfig config_;
  SumTree tree_;
  double max_priority_ = 1.0;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_PRIORITIZED_REPLAY_H_
