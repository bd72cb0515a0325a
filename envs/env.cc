#include "envs/env.h"

#include "common/status_macros.h"

namespace gymrpc::envs {

absl::StatusOr<ResetResult> EnvBase::Reset(std::optional<uint64_t> seed, const Struct& options) {
  const Kwargs parsed = Kwargs::WithDefaults(reset_options_, options);
  RETURN_IF_ERROR(CheckResetOptions(parsed));
  if (seed.has_value()) rng_ = Rng(*seed);
  return StartEpisode(parsed);
}

absl::Status EnvBase::CheckResetOptions(const Kwargs&) const { return absl::OkStatus(); }

}  // namespace gymrpc::envs
