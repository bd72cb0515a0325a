// The environment interface every gymrpc environment implements: Gymnasium's reset / step /
// render, with absl::Status errors instead of exceptions. Nothing here knows about the network.
#ifndef GYMRPC_ENVS_ENV_H_
#define GYMRPC_ENVS_ENV_H_

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "common/env_spec.h"
#include "common/gym_types.h"
#include "common/rng.h"
#include "common/space.h"
#include "common/value.h"
#include "envs/kwargs.h"

namespace gymrpc::envs {

// A raw environment may assume what the OrderEnforcing wrapper that Registry::Make puts around it
// checks: reset options valid against the spec, Step and Render only after a Reset, an action
// inside action_space(), Render only when made with a render mode.
class Env {
 public:
  virtual ~Env() = default;

  virtual const Space& observation_space() const = 0;
  virtual const Space& action_space() const = 0;

  // Starts an episode. A seed reseeds the environment's generator, so the same seed gives the
  // same episode bit for bit; without one the generator goes on from where it was. `options`
  // are the reset options the environment's spec declares.
  virtual absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed,
                                            const Struct& options) = 0;

  // Advances one step.
  virtual absl::StatusOr<StepResult> Step(const Tensor& action) = 0;

  // Draws the current state in the render mode the environment was made with (every
  // environment declares one, so it need not be told which).
  virtual absl::StatusOr<RenderFrame> Render() = 0;

  // Gymnasium's env.unwrapped.P for environments with a finite, known model; nullptr otherwise.
  // An environment may build it at the first call (GridWorld-v0 does: a large map's model is
  // megabytes), so, like every call, one at a time.
  virtual const TransitionModel* transition_model() const { return nullptr; }
  // Whether transition_model() gives one; an environment that builds it lazily says so without
  // building it.
  virtual bool has_transition_model() const { return transition_model() != nullptr; }
};

// The part every concrete environment shares: a generator that follows Gymnasium's rule (seeded
// from entropy until the first Reset with a seed) and Reset's order. Reset reads the options with
// their declared defaults, lets the environment refuse a combination of them, and only then
// reseeds and starts the episode, so a refused Reset changes nothing.
class EnvBase : public Env {
 public:
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) final;

 protected:
  // `reset_options` are the spec's; their defaults fill in what a Reset leaves out.
  explicit EnvBase(std::vector<KwargSpec> reset_options = {})
      : reset_options_(std::move(reset_options)),
        default_reset_options_(Kwargs::WithDefaults(reset_options_, {})),
        rng_(Rng::FromEntropy()) {}

  // InvalidArgument for options that are each valid but not together, or not with this
  // environment's kwargs (CartPole's low above high). None by default.
  virtual absl::Status CheckResetOptions(const Kwargs& options) const;
  // Draws the start state from rng(), reseeded already, and returns the first observation.
  virtual ResetResult StartEpisode(const Kwargs& options) = 0;

  Rng& rng() { return rng_; }

 private:
  std::vector<KwargSpec> reset_options_;
  // What a Reset without options parses to, parsed once: most Resets pass none.
  Kwargs default_reset_options_;
  Rng rng_;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_ENV_H_
