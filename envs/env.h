// The environment interface every gymrpc environment implements: Gymnasium's reset / step /
// render, with absl::Status errors instead of exceptions. Nothing here knows about the network.
#ifndef GYMRPC_ENVS_ENV_H_
#define GYMRPC_ENVS_ENV_H_

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "common/gym_types.h"
#include "common/rng.h"
#include "common/space.h"
#include "common/value.h"

namespace gymrpc::envs {

class Env {
 public:
  virtual ~Env() = default;

  virtual const Space& observation_space() const = 0;
  virtual const Space& action_space() const = 0;

  // Starts an episode. A seed reseeds the environment's generator, so the same seed gives the
  // same episode bit for bit; without one the generator goes on from where it was. `options`
  // are the environment's reset options (InvalidArgument for ones it does not know).
  virtual absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed,
                                            const Struct& options) = 0;

  // Advances one step. A raw environment may assume a Reset came first and that `action` is in
  // action_space(); the OrderEnforcing wrapper that Registry::Make puts around it checks both.
  virtual absl::StatusOr<StepResult> Step(const Tensor& action) = 0;

  // Draws the current state in the render mode chosen when the environment was made.
  virtual absl::StatusOr<RenderFrame> Render() = 0;

  // Gymnasium's env.unwrapped.P for environments with a finite, known model; nullptr otherwise.
  virtual const TransitionModel* transition_model() const { return nullptr; }
};

// The part every concrete environment shares: the render mode and a seeded generator that
// follows Gymnasium's rule (seeded from entropy until the first Reset with a seed).
class EnvBase : public Env {
 protected:
  explicit EnvBase(std::string render_mode)
      : render_mode_(std::move(render_mode)), rng_(Rng::FromEntropy()) {}

  // Call in Reset once the options are known to be valid, so a refused Reset changes nothing.
  void SeedIfGiven(std::optional<uint64_t> seed) {
    if (seed.has_value()) rng_ = Rng(*seed);
  }

  const std::string& render_mode() const { return render_mode_; }
  Rng& rng() { return rng_; }

 private:
  std::string render_mode_;
  Rng rng_;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_ENV_H_
