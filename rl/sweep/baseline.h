// The baseline a sweep's runs are divided by (--baseline): "pid", the environment in mode=pid
// with the sweep's other kwargs (its built-in controller, which ignores the actions: the "PID
// only" case of *Reinforcement Learning for Control of Mechatronic Systems* (master's thesis,
// Università Politecnica delle Marche, with Siemens Digital Industries Software), section 3.1.3),
// or the path of a saved policy, played greedily on the sweep's environment. Either is evaluated on
// the runs' final evaluation episodes: the same number, reset with the same seeds
// (LoopOptions::final_eval_seed + k), so a run and the baseline meet the same starts and pushes.
#ifndef GYMRPC_RL_SWEEP_BASELINE_H_
#define GYMRPC_RL_SWEEP_BASELINE_H_

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "rl/train/evaluation.h"
#include "rl/train/training_settings.h"

namespace gymrpc::sweep {

struct Baseline {
  // "pid" or the policy's path, as given.
  std::string name;
  train::Evaluation evaluation;
  double max_return = 0.0;
};

// Evaluates the baseline `name` on the server behind `channel`; `settings` is a run's (its agent
// plays a policy, or the actions the PID ignores). Make's and the evaluation's errors, and the
// agent's Load's for a policy it cannot read.
absl::StatusOr<Baseline> EvaluateBaseline(const std::string& name,
                                          const std::shared_ptr<grpc::Channel>& channel,
                                          const train::TrainingSettings& settings);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_BASELINE_H_
