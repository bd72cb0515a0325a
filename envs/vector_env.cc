#include "envs/vector_env.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "common/tensor_value.h"

namespace gymrpc::envs {
namespace {

absl::Status CopyError(int64_t i, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat("copy ", i, ": ", status.message()));
}

// The lowest copy's error, or OK.
absl::Status FirstError(const std::vector<absl::Status>& statuses) {
  for (size_t i = 0; i < statuses.size(); ++i) {
    if (!statuses[i].ok()) return CopyError(static_cast<int64_t>(i), statuses[i]);
  }
  return absl::OkStatus();
}

}  // namespace

// What a worker reports for its copy; gathered into the result afterwards, since the elements of
// a vector<bool> share bytes and so cannot be written from several threads.
struct VectorEnv::CopyStep {
  absl::Status status;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
};

absl::StatusOr<std::unique_ptr<VectorEnv>> VectorEnv::Create(std::vector<std::unique_ptr<Env>> envs,
                                                             AutoresetMode autoreset_mode,
                                                             ThreadPool* pool) {
  if (envs.empty()) {
    return absl::InvalidArgumentError("a vector environment needs at least one copy");
  }
  for (size_t i = 0; i < envs.size(); ++i) {
    if (envs[i] == nullptr) return absl::InvalidArgumentError(absl::StrCat("copy ", i, " is null"));
  }
  const Env& first = *envs.front();
  for (size_t i = 1; i < envs.size(); ++i) {
    if (envs[i]->observation_space() != first.observation_space() ||
        envs[i]->action_space() != first.action_space()) {
      return absl::InvalidArgumentError(
          absl::StrCat("copy ", i, " has spaces ", envs[i]->observation_space().ToString(), " / ",
                       envs[i]->action_space().ToString(), ", but copy 0 has ",
                       first.observation_space().ToString(), " / ", first.action_space().ToString(),
                       ": the copies must be one environment"));
    }
  }
  const auto n = static_cast<int64_t>(envs.size());
  ASSIGN_OR_RETURN(Space observation_space, BatchSpace(first.observation_space(), n));
  ASSIGN_OR_RETURN(Space action_space, BatchSpace(first.action_space(), n));
  return std::unique_ptr<VectorEnv>(new VectorEnv(std::move(envs), autoreset_mode, pool,
                                                  std::move(observation_space),
                                                  std::move(action_space)));
}

VectorEnv::VectorEnv(std::vector<std::unique_ptr<Env>> envs, AutoresetMode autoreset_mode,
                     ThreadPool* pool, Space observation_space, Space action_space)
    : envs_(std::move(envs)),
      autoreset_mode_(autoreset_mode),
      pool_(pool),
      observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)),
      phases_(envs_.size(), Phase::kNeedsReset),
      observations_shape_(observation_space_.shape()),
      observations_(
          ZeroTensor(single_observation_space().dtype(), observation_space_.shape()).storage()) {}

absl::StatusOr<VectorResetResult> VectorEnv::Reset(std::optional<uint64_t> seed,
                                                   const Struct& options,
                                                   const std::vector<bool>* mask) {
  const auto n = static_cast<size_t>(num_envs());
  // Copy i's seed is seed + i, which must not wrap: seed 2^64 - 1 would give copy 1 the seed 0,
  // the same episodes as another run's seed 0, where Gymnasium refuses a seed it cannot take.
  if (seed.has_value() && *seed > std::numeric_limits<uint64_t>::max() - (n - 1)) {
    return absl::InvalidArgumentError(absl::StrCat("seed ", *seed, " is too large for ", n,
                                                   " copies: copy i is reset with seed + i, so the "
                                                   "seed may be at most 2^64 - ",
                                                   n, " = ",
                                                   std::numeric_limits<uint64_t>::max() - (n - 1)));
  }
  std::vector<std::optional<uint64_t>> copy_seeds(n);
  for (size_t i = 0; seed.has_value() && i < n; ++i) copy_seeds[i] = *seed + i;
  return ResetCopies(copy_seeds, options, mask);
}

absl::StatusOr<VectorResetResult> VectorEnv::ResetEach(const std::vector<uint64_t>& seeds,
                                                       const Struct& options,
                                                       const std::vector<bool>* mask) {
  if (seeds.size() != envs_.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(seeds.size(), " seeds for ", envs_.size(), " copies: give one seed per copy"));
  }
  return ResetCopies({seeds.begin(), seeds.end()}, options, mask);
}

absl::StatusOr<VectorResetResult> VectorEnv::ResetCopies(
    const std::vector<std::optional<uint64_t>>& copy_seeds, const Struct& options,
    const std::vector<bool>* mask) {
  const auto n = static_cast<size_t>(num_envs());
  if (mask != nullptr) {
    if (mask->size() != n) {
      return absl::InvalidArgumentError(absl::StrCat("the reset mask has ", mask->size(),
                                                     " entries, but there are ", n, " copies"));
    }
    if (std::none_of(mask->begin(), mask->end(), [](bool b) { return b; })) {
      return absl::InvalidArgumentError("the reset mask marks no copy: mark at least one");
    }
  }
  auto selected = [mask](size_t i) { return mask == nullptr || (*mask)[i]; };
  VectorResetResult result;
  result.infos.resize(n);
  std::vector<absl::Status> statuses(n);
  std::vector<uint8_t> reset(n, 0);  // Whether the copy's own Reset succeeded.
  ForEachCopy(
      [&](int64_t i) {
        const auto c = static_cast<size_t>(i);
        if (!selected(c)) return;
        absl::StatusOr<ResetResult> r = envs_[c]->Reset(copy_seeds[c], options);
        if (!r.ok()) {
          statuses[c] = r.status();
          return;
        }
        reset[c] = 1;
        statuses[c] = StoreObservation(i, r->observation);
        result.infos[c] = std::move(r->info);
      },
      /*is_step=*/false);
  if (absl::Status error = FirstError(statuses); !error.ok()) {
    // Copies that refused changed nothing; if none reset, neither did the vector environment.
    if (std::find(reset.begin(), reset.end(), 1) != reset.end()) {
      phases_.assign(n, Phase::kNeedsReset);
    }
    return error;
  }
  for (size_t i = 0; i < n; ++i) {
    if (selected(i)) phases_[i] = Phase::kRunning;
  }
  result.observations = StackedObservations();
  return result;
}

absl::StatusOr<VectorStepResult> VectorEnv::Step(const Tensor& actions) {
  RETURN_IF_ERROR(CheckCanStep());
  ASSIGN_OR_RETURN(const std::vector<Tensor> rows, SplitActions(actions));
  const auto n = static_cast<size_t>(num_envs());
  VectorStepResult result;
  result.infos.resize(n);
  std::vector<CopyStep> steps(n);
  ForEachCopy(
      [&](int64_t i) {
        const auto c = static_cast<size_t>(i);
        steps[c].status = StepCopy(i, rows[c], steps[c], result.infos[c]);
      },
      /*is_step=*/true);
  for (size_t i = 0; i < n; ++i) {
    if (!steps[i].status.ok()) {
      phases_.assign(n, Phase::kNeedsReset);
      return CopyError(static_cast<int64_t>(i), steps[i].status);
    }
  }
  for (const CopyStep& step : steps) {
    result.rewards.push_back(step.reward);
    result.terminated.push_back(step.terminated);
    result.truncated.push_back(step.truncated);
  }
  result.observations = StackedObservations();
  return result;
}

bool VectorEnv::runs_in_parallel() const {
  if (pool_ == nullptr || pool_->num_threads() < 2 || num_envs() < 2 || calls_measured_ == 0) {
    return false;
  }
  const int n = std::min(calls_measured_, kRecentCalls);
  const double least =
      *std::min_element(recent_work_seconds_.begin(), recent_work_seconds_.begin() + n);
  return least >= std::chrono::duration<double>(parallel_work_threshold_).count();
}

void VectorEnv::ForEachCopy(absl::FunctionRef<void(int64_t)> fn, bool is_step) {
  // The work is the sum of the copies' own times: what one thread would take. Measured per copy,
  // it leaves out the pool's wake-ups, which would otherwise keep a vector environment on the
  // pool that a slow first call put there.
  std::atomic<int64_t> work_nanoseconds = 0;
  auto timed = [&](int64_t i) {
    const auto start = std::chrono::steady_clock::now();
    fn(i);
    work_nanoseconds += std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::steady_clock::now() - start)
                            .count();
  };
  if (runs_in_parallel()) {
    pool_->ParallelFor(num_envs(), timed);
  } else {
    for (int64_t i = 0; i < num_envs(); ++i) timed(i);
  }
  if (!is_step) return;
  recent_work_seconds_[calls_measured_ % kRecentCalls] =
      static_cast<double>(work_nanoseconds.load()) * 1e-9;
  ++calls_measured_;
}

absl::Status VectorEnv::CheckCanStep() const {
  for (size_t i = 0; i < phases_.size(); ++i) {
    if (phases_[i] == Phase::kNeedsReset) {
      return absl::FailedPreconditionError(absl::StrCat(
          "copy ", i,
          " needs a Reset (none yet, or an earlier call failed part-way): call Reset first"));
    }
    if (phases_[i] == Phase::kEnded && autoreset_mode_ == AutoresetMode::kDisabled) {
      return absl::FailedPreconditionError(absl::StrCat(
          "copy ", i,
          "'s episode ended and autoreset is disabled: reset it (Reset with a mask that marks "
          "copy ",
          i, ") before stepping it again"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<Tensor>> VectorEnv::SplitActions(const Tensor& actions) const {
  const Space& single = single_action_space();
  if (actions.shape() != action_space_.shape()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "actions has shape ", ShapeString(actions.shape()), ", but ", num_envs(), " copies of ",
        single.ToString(), " need shape ", ShapeString(action_space_.shape())));
  }
  std::vector<Tensor> rows;
  rows.reserve(envs_.size());
  for (int64_t i = 0; i < num_envs(); ++i) {
    rows.push_back(TensorRow(actions, i));
    RETURN_IF_ERROR(single.Validate(rows.back(), absl::StrCat("actions[", i, "]")));
  }
  return rows;
}

absl::Status VectorEnv::StepCopy(int64_t i, const Tensor& action, CopyStep& out, Struct& info) {
  Env& env = *envs_[static_cast<size_t>(i)];
  Phase& phase = phases_[static_cast<size_t>(i)];
  if (phase == Phase::kEnded) {  // kNextStep: this step is the copy's reset.
    ASSIGN_OR_RETURN(ResetResult reset, env.Reset(std::nullopt, {}));
    phase = Phase::kRunning;
    info = std::move(reset.info);
    return StoreObservation(i, reset.observation);
  }
  ASSIGN_OR_RETURN(StepResult step, env.Step(action));
  out.reward = step.reward;
  out.terminated = step.terminated;
  out.truncated = step.truncated;
  if (!step.terminated && !step.truncated) {
    info = std::move(step.info);
    return StoreObservation(i, step.observation);
  }
  if (autoreset_mode_ != AutoresetMode::kSameStep) {
    phase = Phase::kEnded;
    info = std::move(step.info);
    return StoreObservation(i, step.observation);
  }
  ASSIGN_OR_RETURN(ResetResult reset, env.Reset(std::nullopt, {}));
  info = std::move(reset.info);
  info["final_obs"] = TensorToValue(step.observation);
  info["final_info"] = Value(std::move(step.info));
  return StoreObservation(i, reset.observation);
}

absl::Status VectorEnv::StoreObservation(int64_t i, const Tensor& observation) {
  const Space& single = single_observation_space();
  if (observation.shape() != single.shape()) {
    return absl::InternalError(absl::StrCat("the environment returned ", observation.DebugString(),
                                            ", but its space ", single.ToString(), " has shape ",
                                            ShapeString(single.shape())));
  }
  const int64_t k = observation.size();
  std::visit(
      [&](auto& stacked) {
        using T = typename std::decay_t<decltype(stacked)>::value_type;
        std::visit(
            [&](const auto& values) {
              std::transform(values.begin(), values.end(), stacked.begin() + i * k,
                             [](auto x) { return static_cast<T>(x); });
            },
            observation.storage());
      },
      observations_);
  return absl::OkStatus();
}

Tensor VectorEnv::StackedObservations() const {
  return Tensor(single_observation_space().dtype(), observations_shape_, observations_);
}

absl::StatusOr<std::unique_ptr<VectorEnv>> MakeVectorEnv(
    const Registry& registry, absl::string_view id, int num_envs, const Struct& kwargs,
    std::optional<int> max_episode_steps, AutoresetMode autoreset_mode, ThreadPool* pool) {
  if (num_envs < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("num_envs is ", num_envs, "; a vector environment needs at least one copy"));
  }
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(static_cast<size_t>(num_envs));
  for (int i = 0; i < num_envs; ++i) {
    ASSIGN_OR_RETURN(std::unique_ptr<Env> env, registry.Make(id, kwargs, "", max_episode_steps));
    envs.push_back(std::move(env));
  }
  return VectorEnv::Create(std::move(envs), autoreset_mode, pool);
}

}  // namespace gymrpc::envs
