// The registry of environment ids (Gym-style "Name-vN") and how to make each one. Registration
// is explicit (RegisterToyTextEnvs(registry)), never through static initialisers, which the
// linker silently drops from static libraries.
#ifndef GYMRPC_ENVS_REGISTRY_H_
#define GYMRPC_ENVS_REGISTRY_H_

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/env_spec.h"
#include "envs/env.h"
#include "envs/kwargs.h"

namespace gymrpc::envs {

// Builds the raw environment from validated kwargs. Returns InvalidArgument for kwargs that are
// each valid but not together. The render mode is not passed: the registry checks it against
// the spec, OrderEnforcing refuses Render without one, and a spec declares at most one, so the
// environment always draws in that one.
using EnvFactory = std::function<absl::StatusOr<std::unique_ptr<Env>>(const Kwargs& kwargs)>;
// The same for an environment that draws in several render modes (Taxi's "ansi" and
// "rgb_array"): it is told the one it was made with, already checked against the spec ("" for
// none).
using RenderingEnvFactory = std::function<absl::StatusOr<std::unique_ptr<Env>>(
    const Kwargs& kwargs, const std::string& render_mode)>;

class Registry {
 public:
  // AlreadyExists for an id registered twice, InvalidArgument for an id not of the form
  // "Name-vN" or a spec that declares more than one render mode. The lists and strings among
  // the spec's kwargs and reset options that declare no size limit get the defaults
  // (kDefaultMaxItems, kDefaultMaxStringBytes), which List then shows.
  absl::Status Register(EnvSpec spec, EnvFactory factory);
  // As above, for a factory told its render mode: the spec may declare any number of them.
  absl::Status Register(EnvSpec spec, RenderingEnvFactory factory);

  // Every spec, ordered by id.
  std::vector<const EnvSpec*> List() const;
  // NotFound, naming the registered versions or ids, for an unknown id.
  absl::StatusOr<const EnvSpec*> Find(absl::string_view id) const;

  // What an environment of `id` made with `kwargs` would hold, in bytes (EnvSpec::held_bytes),
  // without making it; Find's and Make's errors for an unknown id or bad kwargs.
  absl::StatusOr<int64_t> HeldBytes(absl::string_view id, const Struct& kwargs = {}) const;

  // Makes `id` as gymnasium.make does: validates the kwargs and the render mode, builds the
  // environment and wraps it in the time limit (the spec's, or `max_episode_steps` when given)
  // and in OrderEnforcing (reset before step, no step after the end, reset options checked
  // against the spec's and actions against the action space).
  absl::StatusOr<std::unique_ptr<Env>> Make(absl::string_view id, const Struct& kwargs = {},
                                            const std::string& render_mode = "",
                                            std::optional<int> max_episode_steps = {}) const;

 private:
  struct Entry {
    EnvSpec spec;
    RenderingEnvFactory factory;
  };
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_REGISTRY_H_
