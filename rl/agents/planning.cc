#include "rl/agents/planning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace gymrpc::agents {
namespace {

absl::Status CheckInputs(const TransitionModel& model, const PlanningOptions& options,
                         bool discount_one_allowed) {
  const double discount = options.discount;
  if (!(discount >= 0.0 && (discount_one_allowed ? discount <= 1.0 : discount < 1.0))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "discount ", discount, ": expected a number in ",
        discount_one_allowed ? "[0, 1]" : "[0, 1) (policy iteration needs discounting)"));
  }
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    return absl::InvalidArgumentError(
        absl::StrCat("tolerance ", options.tolerance, ": expected a finite number > 0"));
  }
  RETURN_IF_ERROR(QTable::CheckSize(model.num_states(), model.num_actions()));
  for (int64_t s = 0; s < model.num_states(); ++s) {
    for (int64_t a = 0; a < model.num_actions(); ++a) {
      for (const Transition& t : model.outcomes(s, a)) {
        if (t.next_state < 0 || t.next_state >= model.num_states()) {
          return absl::InvalidArgumentError(
              absl::StrCat("state ", s, " action ", a, " has an outcome with next state ",
                           t.next_state, ", outside [0, ", model.num_states(), ")"));
        }
        if (!(t.probability >= 0.0) || !std::isfinite(t.probability) || !std::isfinite(t.reward)) {
          return absl::InvalidArgumentError(
              absl::StrCat("state ", s, " action ", a, " has an outcome with probability ",
                           t.probability, " and reward ", t.reward,
                           ": expected a finite probability >= 0 and a finite reward"));
        }
      }
    }
  }
  return absl::OkStatus();
}

double Backup(const TransitionModel& model, const std::vector<double>& values, double discount,
              int64_t state, int64_t action) {
  double q = 0.0;
  for (const Transition& t : model.outcomes(state, action)) {
    const double future = t.terminated ? 0.0 : discount * values[static_cast<size_t>(t.next_state)];
    q += t.probability * (t.reward + future);
  }
  return q;
}

// The lowest action within `tolerance` of the best Q of the row.
int64_t FirstNearBest(std::span<const double> row, double tolerance) {
  const double best = *std::max_element(row.begin(), row.end());
  for (size_t a = 0; a < row.size(); ++a) {
    if (row[a] >= best - tolerance) return static_cast<int64_t>(a);
  }
  return 0;
}

// Fills q and policy from values.
void FinishResult(const TransitionModel& model, const PlanningOptions& options,
                  PlanningResult& result) {
  result.q = QTable(model.num_states(), model.num_actions());
  result.policy.assign(static_cast<size_t>(model.num_states()), 0);
  for (int64_t s = 0; s < model.num_states(); ++s) {
    for (int64_t a = 0; a < model.num_actions(); ++a) {
      result.q(s, a) = Backup(model, result.values, options.discount, s, a);
    }
    result.policy[static_cast<size_t>(s)] = FirstNearBest(result.q.Row(s), options.tolerance);
  }
}

absl::Status NotConverged(const char* what, const PlanningOptions& options, double change) {
  return absl::FailedPreconditionError(absl::StrCat(
      what, " did not converge in ", options.max_sweeps, " sweeps: the last changed a value by ",
      change, " (tolerance ", options.tolerance, ", discount ", options.discount, ")"));
}

}  // namespace

absl::StatusOr<PlanningResult> ValueIteration(const TransitionModel& model,
                                              const PlanningOptions& options) {
  RETURN_IF_ERROR(CheckInputs(model, options, /*discount_one_allowed=*/true));
  const auto num_states = static_cast<size_t>(model.num_states());
  PlanningResult result;
  result.values.assign(num_states, 0.0);
  std::vector<double> next(num_states);
  double change = std::numeric_limits<double>::infinity();
  while (change > options.tolerance) {
    if (result.sweeps >= options.max_sweeps) {
      return NotConverged("value iteration", options, change);
    }
    change = 0.0;
    for (int64_t s = 0; s < model.num_states(); ++s) {
      double best = -std::numeric_limits<double>::infinity();
      for (int64_t a = 0; a < model.num_actions(); ++a) {
        best = std::max(best, Backup(model, result.values, options.discount, s, a));
      }
      next[static_cast<size_t>(s)] = best;
      change = std::max(change, std::abs(best - result.values[static_cast<size_t>(s)]));
    }
    std::swap(result.values, next);
    ++result.sweeps;
  }
  result.iterations = result.sweeps;
  FinishResult(model, options, result);
  return result;
}

absl::StatusOr<PlanningResult> PolicyIteration(const TransitionModel& model,
                                               const PlanningOptions& options) {
  RETURN_IF_ERROR(CheckInputs(model, options, /*discount_one_allowed=*/false));
  const auto num_states = static_cast<size_t>(model.num_states());
  PlanningResult result;
  result.values.assign(num_states, 0.0);
  std::vector<int64_t> policy(num_states, 0);
  std::vector<double> row(static_cast<size_t>(model.num_actions()));
  bool stable = false;
  while (!stable) {
    ++result.iterations;
    // Evaluation, warm-started from the previous policy's values.
    double change = std::numeric_limits<double>::infinity();
    while (change > options.tolerance) {
      if (result.sweeps >= options.max_sweeps) {
        return NotConverged("policy evaluation", options, change);
      }
      change = 0.0;
      for (int64_t s = 0; s < model.num_states(); ++s) {
        double& value = result.values[static_cast<size_t>(s)];
        const double updated =
            Backup(model, result.values, options.discount, s, policy[static_cast<size_t>(s)]);
        change = std::max(change, std::abs(updated - value));
        value = updated;
      }
      ++result.sweeps;
    }
    // Improvement.
    stable = true;
    for (int64_t s = 0; s < model.num_states(); ++s) {
      for (int64_t a = 0; a < model.num_actions(); ++a) {
        row[static_cast<size_t>(a)] = Backup(model, result.values, options.discount, s, a);
      }
      int64_t& action = policy[static_cast<size_t>(s)];
      const double best = *std::max_element(row.begin(), row.end());
      if (row[static_cast<size_t>(action)] < best - options.tolerance) {
        action = FirstNearBest(row, options.tolerance);
        stable = false;
      }
    }
  }
  FinishResult(model, options, result);
  return result;
}

}  // namespace gymrpc::agents
