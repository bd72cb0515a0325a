// Tabular Q-learning (off-policy TD control), and TabularAgent, what it shares with SARSA
// (sarsa.h): a Q table over discretized states and actions, an exploration schedule, a
// learning-rate schedule, and saving and loading.
//
// Q-learning's update, after each step (s, a, r, s'):
//   Q(s, a) += learning_rate * (target - Q(s, a)),
//   target = r                              if the step terminated the MDP,
//            r + discount * max_b Q(s', b)  otherwise, also when a time limit truncated it
//                                           (s' still has a value; only termination ends it).
//
// The agent works on any Discrete / MultiDiscrete / Box spaces through a Discretizer (see
// discretizer.h): Box observations are binned and Box actions take evenly spaced levels, so it
// runs on PendulumCart-v0, as Q-learning ran on the pendulum on a cart of *Reinforcement Learning
// for Control of Mechatronic Systems* (master's thesis, Università Politecnica delle Marche, with
// Siemens Digital Industries Software), section 3.1.2.
//
// Schedules count episodes: Act, Observe and Metrics use the values of the current episode
// (0 for the first), and EndEpisode moves on to the next; only the learning rate may count
// visits instead (learning_rate_unit, below). Exploring actions (Act with explore = true) come
// from a generator of their own (rng_streams.h: never the environment's draws, even when both get
// the same seed); greedy actions (explore = false) break ties from a second
// generator, so evaluating between training episodes does not change what training does.
//
// Hyperparameters (the names are gymrpc-train flags; the same for Q-learning and SARSA):
//   learning_rate             0.1     step size alpha, in [0, 1]
//   learning_rate_min         0       its floor
//   learning_rate_schedule    exponential (constant, linear, exponential, polynomial)
//   learning_rate_decay       0       exponential: rate per unit (0: constant learning rate);
//                                     polynomial: the power (schedule.h)
//   learning_rate_decay_episodes 1000 linear: units to reach the floor (the flag is
//                                     learning_rate_decay_visits when counting visits)
//   learning_rate_unit        episodes  what the learning rate's time counts: episodes, or
//                                     visits, the earlier updates n(s, a) of the pair updated
//   discount                  0.99    gamma, in [0, 1]
//   exploration               epsilon_greedy (or softmax)
//   epsilon                   1.0     epsilon_greedy: initial probability of a random action
//   epsilon_min               0.05    its floor
//   epsilon_schedule          exponential (constant, linear, exponential, polynomial)
//   epsilon_decay             0.01    exponential rate per episode: epsilon * exp(-0.01 * t)
//   epsilon_decay_episodes    1000    linear: episodes from epsilon down to epsilon_min
//   temperature, temperature_min, temperature_schedule, temperature_decay,
//   temperature_decay_episodes        softmax: the same for the temperature (1.0, 0.05,
//                                     exponential, 0.01, 1000)
//   initial_q                 0       every table value before learning (optimism explores)
//   observation_bins, action_levels   Box spaces only (discretizer.h)
// Only the chosen exploration's flags are read, and the discretizer's only for Box spaces;
// any other name is an unknown-hyperparameter error.
//
// Metrics: "epsilon" (or "temperature") and "learning_rate" of the current episode (counting
// visits, see below).
//
// Step sizes per visit (learning_rate_unit=visits): the update of Q(s, a) takes the schedule's
// value at n(s, a), the number of earlier updates of that pair, so a pair the agent rarely
// reaches still learns with large steps while a frequent one settles (a rate per episode has
// decayed for every pair before a rare one has its samples). --learning_rate=1
// --learning_rate_schedule=polynomial --learning_rate_decay=1 makes Q(s, a) the plain average
// of its targets, the textbook 1 / n(s, a); a power in (0.5, 1) still converges and forgets
// the first, poorly bootstrapped targets sooner; GridWorld-v0's robot with slip needs both the
// counting and a power below 1 (0.9, with softmax exploration:
// tests/unit/grid_world_learning_test.cc). The "learning_rate" metric is then the mean step size of
// the updates of the episode that ended last (--learning_rate before any).
//
// Taxi-v3: --learning_rate=0.5 --discount=0.95 --epsilon_schedule=linear
// --epsilon_decay_episodes=5000 --epsilon_min=0.1 plays optimally from all 300 starting states
// after 580 to 740 episodes (seeds 0-4, tests/unit/tabular_agents_test.cc).
//
// Save writes the table (q_table.h) with the agent kind, both spaces, the discretizer
// settings and the episode count. Load reads it back into an agent made for the same spaces:
// it takes the file's discretizer settings, table and episode count (so the schedules resume;
// visit counts are not saved, and a loaded agent counts visits from 0 again), and fails,
// changing nothing, on a file of another agent kind or other spaces.
#ifndef GYMRPC_RL_AGENTS_Q_LEARNING_H_
#define GYMRPC_RL_AGENTS_Q_LEARNING_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/rng.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/agent.h"
#include "rl/agents/discretizer.h"
#include "rl/agents/exploration.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/q_table.h"
#include "rl/agents/schedule.h"

namespace gymrpc::agents {

// The settings of a tabular agent (see the table above for names and defaults).
struct TabularConfig {
  ScheduleConfig learning_rate = {.name = "learning_rate",
                                  .kind = ScheduleKind::kExponential,
                                  .initial = 0.1,
                                  .floor = 0.0,
                                  .decay = 0.0,
                                  .decay_duration = 1000};
  double discount = 0.99;
  double initial_q = 0.0;
  ExplorationConfig exploration;
  DiscretizerConfig discretizer;
};

// Reads every field from `hyperparameters`, then calls its Finish(), so the error is the first
// unparsable value or unknown name.
absl::StatusOr<TabularConfig> ReadTabularConfig(Hyperparameters& hyperparameters,
                                                const Space& observation_space,
                                                const Space& action_space);

class TabularAgent : public Agent {
 public:
  // explore = true: the exploration's action for the current episode; false: the greedy one.
  Tensor Act(const Tensor& observation, bool explore) override;
  void EndEpisode() override;
  std::map<std::string, double> Metrics() const override;
  absl::Status Save(const std::string& path) const override;
  absl::Status Load(const std::string& path) override;

  // "q_learning" or "sarsa": the kind written to and expected in saved files.
  const std::string& kind() const { return kind_; }
  const QTable& table() const { return table_; }
  QTable& mutable_table() { return table_; }
  const Discretizer& discretizer() const { return discretizer_; }
  // Episodes ended so far: the schedules' time.
  int64_t episodes() const { return episodes_; }
  // The "learning_rate" metric: the current episode's rate, or, counting visits, the mean step
  // size of the last ended episode's updates.
  double learning_rate() const;
  // Earlier updates of (state, action): the learning rate's time when it counts visits (0
  // otherwise, nothing is counted).
  int64_t visits(int64_t state, int64_t action) const;
  double discount() const { return discount_; }

 protected:
  // The validated parts every tabular agent is built from.
  struct Parts {
    Discretizer discretizer;
    Schedule learning_rate;
    Exploration exploration;
  };
  // InvalidArgument for a learning rate outside [0, 1], a learning-rate unit other than
  // "episodes" or "visits", a discount outside [0, 1], a non-finite initial_q, or an invalid
  // schedule, exploration or discretizer.
  static absl::StatusOr<Parts> MakeParts(const Space& observation_space, const Space& action_space,
                                         const TabularConfig& config);

  TabularAgent(std::string kind, Space observation_space, Space action_space, Parts parts,
               const TabularConfig& config, uint64_t seed);

  // The exploring action index for `state` (draws from the exploration generator).
  int64_t ExploreAction(int64_t state);
  // Q(state, action) += step size * (target - Q(state, action)), the step size being the
  // learning rate of the current episode or of the pair's visit count.
  void Update(int64_t state, int64_t action, double target);

 private:
  std::string kind_;
  Space observation_space_;
  Space action_space_;
  Discretizer discretizer_;
  Schedule learning_rate_;
  Exploration exploration_;
  double discount_;
  QTable table_;
  int64_t episodes_ = 0;
  Rng explore_rng_;
  Rng greedy_rng_;
  // learning_rate_unit=visits: n(s, a) by table index, and the step sizes of this episode.
  bool count_visits_;
  std::vector<int64_t> visits_;
  double step_size_sum_ = 0.0;
  int64_t step_size_count_ = 0;
  double last_episode_step_size_;
};

class QLearningAgent final : public TabularAgent {
 public:
  static absl::StatusOr<std::unique_ptr<QLearningAgent>> Make(const Space& observation_space,
                                                              const Space& action_space,
                                                              Hyperparameters& hyperparameters,
                                                              uint64_t seed);
  static absl::StatusOr<std::unique_ptr<QLearningAgent>> Make(const Space& observation_space,
                                                              const Space& action_space,
                                                              const TabularConfig& config,
                                                              uint64_t seed);

  void Observe(const Experience& experience) override;

 private:
  using TabularAgent::TabularAgent;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_Q_LEARNING_H_
