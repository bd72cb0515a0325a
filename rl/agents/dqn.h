// DQN: deep Q-learning with experience replay and a target network (Mnih et al. 2015), with
// the Double DQN target (van Hasselt et al. 2016), the dueling head (Wang et al. 2016), n-step
// returns, prioritized replay (Schaul et al. 2016) and a learning-rate schedule as options.
// Discrete actions only; Box observations are fed as their float values (optionally rescaled by
// their bounds), Discrete observations as one-hot vectors (observation_encoder.h).
//
// Each training step (s, a, r, s', terminated) goes to a replay buffer (replay_buffer.h), with
// n_steps > 1 as an n-step transition (n_step_returns.h): the discounted sum R of up to n
// rewards, the observation k <= n steps later, k (< n where an episode end cut the window).
// Every `train_frequency` steps, once more than `learning_starts` steps were taken, the agent
// runs `gradient_steps` updates, each on a sampled batch:
//   y      = R + discount^k * (1 - terminated) * Q_target(s_k, a*)     (k = 1, R = r: 1-step)
//   a*     = argmax_a Q_target(s_k, a)                 (vanilla)
//            argmax_a Q_online(s_k, a)                 (double_dqn)
//   loss   = Huber (or MSE) of Q_online(s, a) - y, mean over the batch (weighted by the
//            importance weights with prioritized replay)
// then clips the global gradient norm to max_grad_norm and takes an Adam step at the learning
// rate of the schedule at the current step (schedule.h). Only termination stops the bootstrap:
// a step cut by a time limit (truncated) still bootstraps from s'.
// The target network follows Stable-Baselines3: every `target_update_interval` environment
// steps, target <- tau * online + (1 - tau) * target (tau = 1, the default, is a hard copy).
//
// Batches are drawn uniformly, or with prioritized_replay in proportion to the last TD errors
// (prioritized_replay.h), beta annealed from prioritized_replay_beta to 1 over
// prioritized_replay_beta_steps steps; after each update the batch's priorities become its
// |y - Q(s, a)| + epsilon.
//
// Dueling: the network outputs 1 + n rows, V(s) then A(s, .), combined as
//   Q(s, a) = V(s) + A(s, a) - mean_b A(s, b)
// (DuelingCombine); the gradient goes back through the combination (DuelingBackward).
//
// Exploration: uniformly random actions for the first learning_starts steps (as SB3), then
// epsilon-greedy with epsilon from a schedule over environment steps (schedule.h).
//
// With n_steps > 1 the agent needs each episode's steps in order, so it does not learn from
// the interleaved steps of several copies (the vector loop refuses it).
//
// Hyperparameters (gymrpc-train flags):
//   observation_scaling      none     none or bounds (observation_encoder.h)
//   hidden                   64,64    hidden layer sizes ("" for a linear Q function)
//   activation               relu     relu or tanh
//   dueling                  false
//   double_dqn               false
//   loss                     huber    huber or mse
//   learning_rate            1e-3     Adam, the schedule's initial value; schedule.h names:
//   learning_rate_min        0        its floor
//   learning_rate_schedule   constant (constant, linear, exponential, polynomial), over steps
//   learning_rate_decay      0        exponential rate per step, or polynomial power
//   learning_rate_decay_steps 100000  linear: steps to reach the floor
//   max_grad_norm            10       global gradient-norm clip
//   discount                 0.99
//   n_steps                  1        rewards summed before bootstrapping
//   buffer_size              100000
//   batch_size               64
//   learning_starts          1000     random actions and no training before this many steps
//   train_frequency          4        train every this many steps
//   gradient_steps           1        updates per training
//   target_update_interval   500      steps between target updates
//   tau                      1.0      1: hard copy; < 1: Polyak step at each target update
//   epsilon                  1.0      initial exploration probability
//   epsilon_min              0.05     its floor
//   epsilon_schedule         linear   (constant, linear, exponential, polynomial)
//   epsilon_decay            0.001    exponential rate per step
//   epsilon_decay_steps      10000    linear: steps from epsilon to epsilon_min
//   prioritized_replay       false    the prioritized_replay_* flags of prioritized_replay.h
//
// Metrics: "epsilon" and "learning_rate" (current), "loss" and "q" (means over the last 100
// updates of the batch loss and of the batch mean of max_a Q(s, a)), "steps".
//
// Save writes an agent file (agent_file.h) of kind "dqn" holding the spaces, the observation
// scaling, the dueling flag, the step count and the Q network; Load checks kind and spaces, loads
// the network (and copies it into the target) and resumes the step count; a failed Load changes
// nothing.
#ifndef GYMRPC_RL_AGENTS_DQN_H_
#define GYMRPC_RL_AGENTS_DQN_H_

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/rng.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/agent.h"
#include "rl/agents/agent_file.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/n_step_returns.h"
#include "rl/agents/observation_encoder.h"
#include "rl/agents/prioritized_replay.h"
#include "rl/agents/recent_mean.h"
#include "rl/agents/replay_buffer.h"
#include "rl/agents/schedule.h"
#include "rl/nn/adam.h"
#include "rl/nn/mlp.h"

namespace gymrpc::agents {

// Dueling head: va holds V in row 0 and A(., a) in rows 1..n; q (n x batch) <- V + A - mean A.
template <typename T>
void DuelingCombine(const Eigen::Ref<const nn::MatrixX<T>>& va, Eigen::Ref<nn::MatrixX<T>> q) {
  const Eigen::Index n = va.rows() - 1;
  for (Eigen::Index j = 0; j < va.cols(); ++j) {
    const T mean = va.col(j).tail(n).mean();
    q.col(j) = va.col(j).tail(n).array() + (va(0, j) - mean);
  }
}

// The gradient through DuelingCombine: grad_va (1 + n x batch) from grad_q (n x batch):
// dL/dV = sum_a dL/dQ_a, dL/dA_b = dL/dQ_b - mean_a dL/dQ_a.
template <typename T>
void DuelingBackward(const Eigen::Ref<const nn::MatrixX<T>>& grad_q,
                     Eigen::Ref<nn::MatrixX<T>> grad_va) {
  const Eigen::Index n = grad_q.rows();
  for (Eigen::Index j = 0; j < grad_q.cols(); ++j) {
    const T sum = grad_q.col(j).sum();
    grad_va(0, j) = sum;
    grad_va.col(j).tail(n) = grad_q.col(j).array() - sum / static_cast<T>(n);
  }
}

struct DqnConfig {
  ObservationScaling observation_scaling = ObservationScaling::kNone;
  std::vector<int> hidden = {64, 64};
  nn::Activation activation = nn::Activation::kRelu;
  bool dueling = false;
  bool double_dqn = false;
  bool huber = true;
  ScheduleConfig learning_rate = {.name = "learning_rate",
                                  .kind = ScheduleKind::kConstant,
                                  .initial = 1e-3,
                                  .floor = 0.0,
                                  .decay = 0.0,
                                  .decay_duration = 100000,
                                  .unit = "steps"};
  double max_grad_norm = 10.0;
  double discount = 0.99;
  int n_steps = 1;
  int64_t buffer_size = 100000;
  int batch_size = 64;
  int64_t learning_starts = 1000;
  int64_t train_frequency = 4;
  int64_t gradient_steps = 1;
  int64_t target_update_interval = 500;
  double tau = 1.0;
  ScheduleConfig epsilon = {.name = "epsilon",
                            .kind = ScheduleKind::kLinear,
                            .initial = 1.0,
                            .floor = 0.05,
                            .decay = 0.001,
                            .decay_duration = 10000,
                            .unit = "steps"};
  bool prioritized_replay = false;
  PrioritizedReplayConfig prioritized;
};

// Reads every field (the names above), then hyperparameters.Finish().
absl::StatusOr<DqnConfig> ReadDqnConfig(Hyperparameters& hyperparameters);

class DqnAgent final : public Agent {
 public:
  // InvalidArgument for a non-Discrete action space, an observation space that is neither Box
  // nor Discrete, or bad settings.
  static absl::StatusOr<std::unique_ptr<DqnAgent>> Make(const Space& observation_space,
                                                        const Space& action_space,
                                                        Hyperparameters& hyperparameters,
                                                        uint64_t seed);
  static absl::StatusOr<std::unique_ptr<DqnAgent>> Make(const Space& observation_space,
                                                        const Space& action_space,
                                                        const DqnConfig& config, uint64_t seed);

  Tensor Act(const Tensor& observation, bool explore) override;
  void Observe(const Experience& experience) override;
  // Stores the steps an n-step window still holds (an episode dropped before its end).
  void EndEpisode() override;
  bool LearnsFromInterleavedSteps() const override { return config_.n_steps == 1; }
  std::map<std::string, double> Metrics() const override;
  absl::Status Save(const std::string& path) const override;
  absl::Status Load(const std::string& path) override;

  // The pieces, for tests and tools.
  // The TD targets y (1 x batch) of a batch (actions hold action indices as floats).
  void ComputeTargets(const ReplayBuffer::Batch& batch, Eigen::RowVectorXf* targets);
  // One gradient update on `batch`; returns the loss. With `weights` (1 x batch), each
  // sample's loss is weighted by it; with `td_errors`, receives y - Q(s, a) before the update.
  float TrainOnBatch(const ReplayBuffer::Batch& batch, const Eigen::RowVectorXf* weights = nullptr,
                     Eigen::RowVectorXf* td_errors = nullptr);
  // Q(s, .) of the online network for encoded observations (input_size x batch), combined when
  // dueling: num_actions x batch.
  const Eigen::MatrixXf& QValues(const Eigen::Ref<const Eigen::MatrixXf>& observations);

  nn::Mlp& q_network() { return q_; }
  nn::Mlp& target_network() { return target_; }
  const ReplayBuffer& replay_buffer() const { return buffer_; }
  const DqnConfig& config() const { return config_; }
  int64_t steps() const { return steps_; }
  double epsilon() const { return epsilon_schedule_.Value(steps_); }
  double learning_rate() const { return learning_rate_schedule_.Value(steps_); }
  // The priorities with prioritized_replay (else nullptr).
  const ReplayPriorities* priorities() const { return priorities_ ? &*priorities_ : nullptr; }
  const nn::Adam& optimizer() const { return adam_; }
  int num_actions() const { return num_actions_; }

 private:
  DqnAgent(Space observation_space, Space action_space, const DqnConfig& config,
           ObservationEncoder encoder, nn::Mlp q, nn::Adam adam, Schedule epsilon,
           Schedule learning_rate, uint64_t seed);

  // Gives the slots the n-step window just stored their first priority.
  void PrioritizeAdded();

  // Network output (raw) to Q values in `q` (num_actions x batch).
  void ToQ(const nn::Mlp::ConstMatrixMap& out, Eigen::MatrixXf* q);
  std::map<std::string, std::string> FileFields() const;

  Space observation_space_;
  Space action_space_;
  DqnConfig config_;
  ObservationEncoder encoder_;
  int input_size_;
  int num_actions_;
  nn::Mlp q_;
  nn::Mlp target_;
  nn::Adam adam_;
  Schedule epsilon_schedule_;
  Schedule learning_rate_schedule_;
  // discount^k for k = 0 .. n_steps.
  std::vector<float> discount_powers_;
  ReplayBuffer buffer_;
  NStepReturns n_step_returns_;
  std::optional<ReplayPriorities> priorities_;
  Rng explore_rng_;
  Rng sample_rng_;
  int64_t steps_ = 0;

  // Preallocated work matrices.
  ReplayBuffer::Batch batch_;
  Eigen::VectorXf act_input_;
  std::vector<double> act_values_;
  Eigen::VectorXf obs_buf_;
  Eigen::VectorXf next_obs_buf_;
  Eigen::MatrixXf q_work_;  // num_actions x batch
  Eigen::MatrixXf q_next_;  // num_actions x batch
  Eigen::MatrixXf q_eval_;  // QValues result
  std::vector<int> next_argmax_;
  Eigen::RowVectorXf targets_;
  Eigen::RowVectorXf predictions_;
  Eigen::RowVectorXf loss_grad_;
  Eigen::MatrixXf grad_q_;    // num_actions x batch
  Eigen::MatrixXf grad_out_;  // network outputs x batch
  std::vector<int64_t> added_slots_;
  std::vector<int64_t> sampled_slots_;
  Eigen::RowVectorXf weights_;
  Eigen::RowVectorXf td_errors_;

  RecentMean recent_loss_;
  RecentMean recent_q_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_DQN_H_
