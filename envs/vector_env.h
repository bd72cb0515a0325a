// VectorEnv: N copies of one environment stepped as one, with Gymnasium 1.x's semantics
// (gymnasium.vector.SyncVectorEnv and its AutoresetMode), the copies stepping in parallel on a
// ThreadPool that the server shares among all its vector environments.
//
// ## Copies and spaces
// The copies come made through Registry::Make (MakeVectorEnv makes them), so each has its own
// TimeLimit, OrderEnforcing and generator. observation_space() and action_space() are the
// single spaces batched as gymnasium.vector.utils.batch_space does (BatchSpace in
// common/space.h): Box(low, high, shape) -> Box of shape (N, *shape); Discrete(n, start) ->
// MultiDiscrete of N times (n, start); a MultiDiscrete copy is Unimplemented (Gymnasium batches
// it into an integer Box, which Space lacks). Observations come back as one packed tensor of shape
// (N, *single shape) in the single space's dtype (int64 for Discrete), and actions go in the
// same way. Rewards, terminated, truncated and infos are per copy; infos are one Struct per copy
// rather than Gymnasium's dict of arrays with "_key" masks, since a Struct is what one copy's
// info already is and needs no mask.
//
// ## Reset(seed, options, mask)
// Copy i is reset with seed + i: the copies differ, yet one seed reproduces all of them (copy i
// is, bit for bit, a single environment reset with seed + i). Without a seed, each copy's
// generator goes on. `options` go to every copy reset, whose OrderEnforcing checks them against
// the spec, so bad ones are refused as one environment refuses them ("copy 0: " before the
// message) and change nothing. A mask (Gymnasium's options["reset_mask"], meant for kDisabled
// but allowed in every mode) resets only the copies it marks, still with seed + i, and clears
// their pending autoreset; the others keep their last observation in the returned tensor (zeros
// before their first reset, as in Gymnasium's buffer) and get an empty info. The mask has N
// entries, at least one true (InvalidArgument otherwise). A seed above 2^64 - N, which would
// wrap some copy's seed around to a small one, is InvalidArgument too, changing nothing.
//
// ## Step(actions)
// Everything is checked before any copy moves, so that a refused call changes nothing: every
// copy must have been reset, and with kDisabled none may have ended its episode
// (FailedPrecondition naming the copy); `actions` must have shape (N, *single action shape) and
// each copy's action must be in the single action space (InvalidArgument naming "actions[i]"),
// the actions that an autoreset ignores included, so that whether a batch is valid never
// depends on which copies happen to reset. Then each copy is stepped by one thread of the pool;
// a copy's outcome depends on that copy alone, so results do not depend on the thread count.
//
// ## Autoreset: what copy i returns around the end of an episode
// kNextStep (the default, as in Gymnasium 1.x): the step that ends the episode returns what one
// environment returns. The next Step resets the copy (unseeded, no options) instead of
// stepping it, ignores its action, and returns the reset observation, reward 0, terminated and
// truncated false, and the reset info. Why: the final observation stays in the ordinary return,
// at the cost of one step per episode boundary, whose (final, reset) pair is no transition.
// kSameStep: the step that ends the episode also resets the copy, and returns the reset
// observation with the step's reward, terminated and truncated; its info is the reset info plus
// "final_obs", the final observation, and "final_info", the step's info. A Value holds no tensor,
// so final_obs is nested lists of numbers (TensorToValue; TensorFromValue with the single
// observation space's dtype and shape turns it back). Why: no step is lost, but the final
// observation leaves the batch, and a learner that bootstraps on truncation must read it there.
// kDisabled: nothing resets by itself; stepping a copy whose episode ended is
// FailedPrecondition, and the caller resets the copies it chooses with a mask.
//
// ## Errors
// A copy's error keeps its code, its message prefixed with "copy i: " (the lowest i when several
// fail). An error past the checks above (a failing environment) may leave other copies stepped
// or reset without the caller seeing their results, so the vector environment then needs a full
// Reset (Step is FailedPrecondition until then); a Reset that every copy refuses (bad options)
// changes nothing.
//
// ## Threads
// One call at a time, as for an Env (the server holds each handle's lock); vector environments
// sharing a pool may be called at once. The pool must outlive them. Vector environments do not
// render.
#ifndef GYMRPC_ENVS_VECTOR_ENV_H_
#define GYMRPC_ENVS_VECTOR_ENV_H_

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/gym_types.h"
#include "common/space.h"
#include "common/thread_pool.h"
#include "common/value.h"
#include "envs/env.h"
#include "envs/registry.h"

namespace gymrpc::envs {

class VectorEnv {
 public:
  // InvalidArgument for no copies, a null copy, or copies whose spaces differ; Unimplemented
  // for spaces that cannot be batched (BatchSpace). `pool` (not owned) may be null: the copies
  // then step one after the other on the caller's thread. With a pool, they step on it only
  // when stepping them all takes long enough to pay for waking its threads (see
  // kParallelWorkThreshold): 16 CartPoles take 28 us, about what a wake-up costs.
  static absl::StatusOr<std::unique_ptr<VectorEnv>> Create(
      std::vector<std::unique_ptr<Env>> envs,
      AutoresetMode autoreset_mode = AutoresetMode::kNextStep, ThreadPool* pool = nullptr);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  AutoresetMode autoreset_mode() const { return autoreset_mode_; }
  const Space& single_observation_space() const { return envs_.front()->observation_space(); }
  const Space& single_action_space() const { return envs_.front()->action_space(); }
  // The batched spaces: (N, *single shape).
  const Space& observation_space() const { return observation_space_; }
  const Space& action_space() const { return action_space_; }

  // Resets every copy, or those `mask` marks (N entries), copy i with seed + i.
  absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed, const Struct& options,
                                          const std::vector<bool>* mask = nullptr);
  // The same, copy i with seeds[i] (N entries: a list of seeds, as Gymnasium's reset(seed=[...])
  // takes).
  absl::StatusOr<VectorResetResult> ResetEach(const std::vector<uint64_t>& seeds,
                                              const Struct& options,
                                              const std::vector<bool>* mask = nullptr);
  // Steps every copy with its row of `actions`, autoresetting as autoreset_mode() says.
  absl::StatusOr<VectorStepResult> Step(const Tensor& actions);

  // The work of one call over all copies, above which they run on the pool: a little more than
  // two thread wake-ups on the 2-core development machine.
  static constexpr std::chrono::microseconds kParallelWorkThreshold{60};
  // Whether the next call runs on the pool: the measured work of each of the recent calls is
  // above the threshold (the least of them, so that one slow call, a cold start or a
  // preemption, does not move cheap copies onto the pool).
  bool runs_in_parallel() const;
  // Replaces kParallelWorkThreshold for this vector environment (0: always on the pool).
  void set_parallel_work_threshold(std::chrono::microseconds threshold) {
    parallel_work_threshold_ = threshold;
  }

 private:
  // Reset and ResetEach: copy i with copy_seeds[i] (N entries).
  absl::StatusOr<VectorResetResult> ResetCopies(
      const std::vector<std::optional<uint64_t>>& copy_seeds, const Struct& options,
      const std::vector<bool>* mask);
  enum class Phase { kNeedsReset, kRunning, kEnded };
  struct CopyStep;

  VectorEnv(std::vector<std::unique_ptr<Env>> envs, AutoresetMode autoreset_mode, ThreadPool* pool,
            Space observation_space, Space action_space);

  // Runs fn(i) for every copy, on the pool when runs_in_parallel(); a step (`is_step`) also
  // records its work, which resets, cheaper and rare, would only blur.
  void ForEachCopy(absl::FunctionRef<void(int64_t)> fn, bool is_step);
  absl::Status CheckCanStep() const;
  // The copies' actions, each checked against the single action space.
  absl::StatusOr<std::vector<Tensor>> SplitActions(const Tensor& actions) const;
  // Runs on a worker; touches only copy i's env, phase and slice.
  absl::Status StepCopy(int64_t i, const Tensor& action, CopyStep& out, Struct& info);
  // Writes copy i's slice of observations_, converted to the single space's dtype.
  absl::Status StoreObservation(int64_t i, const Tensor& observation);
  Tensor StackedObservations() const;

  std::vector<std::unique_ptr<Env>> envs_;
  AutoresetMode autoreset_mode_;
  ThreadPool* pool_;
  Space observation_space_;
  Space action_space_;
  std::vector<Phase> phases_;
  // The work of the last calls over all copies (the time one thread would take), in seconds,
  // oldest overwritten first; the first call runs on the caller's thread to measure it.
  static constexpr int kRecentCalls = 8;
  std::array<double, kRecentCalls> recent_work_seconds_{};
  int calls_measured_ = 0;
  std::chrono::microseconds parallel_work_threshold_ = kParallelWorkThreshold;
  std::vector<int64_t> observations_shape_;  // (N, *single shape)
  Tensor::Storage observations_;             // The copies' last observations, stacked.
};

// gymnasium.make_vec with vectorization_mode="sync": num_envs copies of `id`, each made by
// registry.Make(id, kwargs, "", max_episode_steps), then VectorEnv::Create.
absl::StatusOr<std::unique_ptr<VectorEnv>> MakeVectorEnv(
    const Registry& registry, absl::string_view id, int num_envs, const Struct& kwargs = {},
    std::optional<int> max_episode_steps = {},
    AutoresetMode autoreset_mode = AutoresetMode::kNextStep, ThreadPool* pool = nullptr);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_VECTOR_ENV_H_
