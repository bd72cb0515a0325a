// Planning on a known model (Gymnasium's env.unwrapped.P, RemoteEnv::GetTransitionModel()):
// value iteration and policy iteration, as in the lecture slides *Embedded AI – DRL for intelligent
// robotics*.
//
// Both back up Q(s, a) = sum over outcomes of p * (r + (terminated ? 0 : discount * V(s'))):
// an outcome with terminated = true is worth its reward alone, with no bootstrap from the next
// state, which is how Gymnasium's P marks the end of an episode. An (s, a) with no outcomes is
// worth 0. States and actions are counted from 0, as in TransitionModel.
//
//   value iteration    V <- max_a Q(s, a) for every state at once (a synchronous sweep), until
//                      a sweep changes no value by more than `tolerance`.
//   policy iteration   start from the policy "action 0 everywhere"; evaluate it (in-place
//                      sweeps of V(s) <- Q(s, pi(s)) until a sweep changes no value by more
//                      than `tolerance`), then improve it (switch a state's action only when
//                      another one is better by more than `tolerance`, which rules out
//                      cycling between tied actions); stop when no state switches.
//
// Both return the values, the Q table from them and the greedy policy: in each state the
// lowest action index whose Q is within `tolerance` of the state's best (so ties, such as the
// all-zero rows of terminal and wall states, go to action 0).
#ifndef GYMRPC_RL_AGENTS_PLANNING_H_
#define GYMRPC_RL_AGENTS_PLANNING_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "common/gym_types.h"
#include "rl/agents/q_table.h"

namespace gymrpc::agents {

struct PlanningOptions {
  // In [0, 1]. 1 (undiscounted) converges in value iteration when every state can reach a
  // terminal outcome or has no negative-reward cycle; policy iteration needs < 1, since its
  // first policy may never end an episode.
  double discount = 0.99;
  // > 0: the convergence threshold and the tie threshold (see above).
  double tolerance = 1e-10;
  // The most sweeps: value-iteration sweeps, or policy-evaluation sweeps in total.
  int64_t max_sweeps = 1000000;
};

struct PlanningResult {
  // V(s): the optimal values (policy iteration: the values of its final policy).
  std::vector<double> values;
  // Q(s, a), backed up from `values`.
  QTable q;
  // The greedy action of each state, ties to the lowest index.
  std::vector<int64_t> policy;
  // Value iteration: the sweeps. Policy iteration: the policies evaluated (improvement steps,
  // the last of which changed nothing).
  int64_t iterations = 0;
  // Value iteration: as `iterations`. Policy iteration: policy-evaluation sweeps in total.
  int64_t sweeps = 0;
};

// Errors: InvalidArgument for a discount or tolerance out of range or a model that is empty,
// too large for a QTable, or has an outcome with a next state out of range or a probability
// that is negative or not finite; FailedPrecondition when max_sweeps pass without converging
// (with the last change).
absl::StatusOr<PlanningResult> ValueIteration(const TransitionModel& model,
                                              const PlanningOptions& options = {});
absl::StatusOr<PlanningResult> PolicyIteration(const TransitionModel& model,
                                               const PlanningOptions& options = {});

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_PLANNING_H_
