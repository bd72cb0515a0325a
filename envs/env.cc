#include "envs/env.h"

#include <optional>

#include "common/status_macros.h"

namespace gymrpc::envs {

absl::StatusOr<ResetResult> EnvBase::Reset(std::optional<uint64_t> seed, const Struct& options) {
  std::optional<Kwargs> given;
  if (!options.empty()) given.emplace(Kwargs::WithDefaults(reset_options_, options));
  const Kwargs& parsed = given.has_value() ? *given : default_reset_options_;
  RETURN_IF_ERROR(CheckResetOptions(parsed));
  if (seed.has_value()) rng_ = Rng(*seed);
  return StartEpisode(parsed);
}

absl::Status EnvBase::CheckResetOptions(const Kwargs&) const { return absl::OkStatus(); }

}  // namespace gymrpc::envs
