#include "rl/train/vector_loop.h"

#include <algorithm>
#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "common/tensor_value.h"
#include "rl/train/training_bookkeeping.h"

namespace gymrpc::train {
namespace {

// The observation that ended copy i's episode, which SAME_STEP mode keeps in its info.
absl::StatusOr<Tensor> FinalObservation(const Struct& info, const Tensor& like, int copy) {
  auto it = info.find("final_obs");
  if (it == info.end()) {
    return absl::DataLossError(
        absl::StrCat("copy ", copy, " ended its episode without info[\"final_obs\"]"));
  }
  return TensorFromValue(it->second, like.dtype(), like.shape());
}

}  // namespace

absl::StatusOr<TrainingResult> TrainVector(client::VectorEnv& envs, client::Env& eval_env,
                                           agents::Agent& agent, const LoopOptions& options) {
  if (envs.autoreset_mode() != AutoresetMode::kSameStep) {
    return absl::InvalidArgumentError(
        "the vector training loop needs copies that autoreset in SAME_STEP mode (the final "
        "observation of an episode comes in its info)");
  }
  if (!agent.LearnsFromInterleavedSteps()) {
    return absl::InvalidArgumentError(
        "this agent learns from consecutive steps of one episode (SARSA from the action it "
        "chooses next, DQN with n_steps > 1 from n-step returns), so the steps of several "
        "copies cannot be interleaved; train it on one environment (without --num_envs)");
  }
  ASSIGN_OR_RETURN(std::unique_ptr<TrainingBookkeeping> training,
                   TrainingBookkeeping::Start(eval_env, agent, options));
  const int n = envs.num_envs();
  const auto reconnect = [&envs] { return envs.Reconnect(); };
  std::vector<Tensor> observations(n);
  std::vector<double> returns(n, 0.0);
  std::vector<int64_t> lengths(n, 0);
  std::vector<Tensor> actions(n);
  // The copies are new (at the start, and after they were made again): a seeded reset.
  bool fresh = true;
  while (training->BudgetLeft()) {
    if (fresh) {
      absl::StatusOr<VectorResetResult> reset =
          envs.Reset(options.seed + training->steps(), {}, {});
      if (!reset.ok()) {
        RETURN_IF_ERROR(training->ReconnectAfter(reset.status(), reconnect));
        continue;
      }
      for (int i = 0; i < n; ++i) observations[i] = TensorRow(reset->observations, i);
      std::fill(returns.begin(), returns.end(), 0.0);
      std::fill(lengths.begin(), lengths.end(), 0);
      fresh = false;
    }
    for (int i = 0; i < n; ++i) actions[i] = agent.Act(observations[i], /*explore=*/true);
    ASSIGN_OR_RETURN(Tensor batch, StackTensors(actions));
    absl::StatusOr<VectorStepResult> step = envs.Step(batch);
    if (!step.ok()) {
      // Every copy's episode in flight is lost with them.
      for (int i = 0; i < n; ++i) {
        if (lengths[i] > 0) training->DropEpisode();
      }
      RETURN_IF_ERROR(training->ReconnectAfter(step.status(), reconnect));
      fresh = true;
      continue;
    }
    for (int i = 0; i < n && training->BudgetLeft(); ++i) {
      Tensor next = TensorRow(step->observations, i);
      const bool ended = step->terminated[i] || step->truncated[i];
      Tensor transition_next = next;
      if (ended) {
        ASSIGN_OR_RETURN(transition_next, FinalObservation(step->infos[i], next, i));
      }
      returns[i] += step->rewards[i];
      ++lengths[i];
      agent.Observe({std::move(observations[i]), std::move(actions[i]), step->rewards[i],
                     std::move(transition_next), step->terminated[i], step->truncated[i]});
      observations[i] = std::move(next);
      RETURN_IF_ERROR(training->CountStep());
      if (ended) {
        RETURN_IF_ERROR(training->EndEpisode(returns[i], lengths[i], step->terminated[i]));
        returns[i] = 0.0;
        lengths[i] = 0;
      }
    }
  }
  return training->Finish();
}

}  // namespace gymrpc::train
