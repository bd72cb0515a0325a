#include "envs/toy_text/register_toy_text.h"

#include "common/status_macros.h"
#include "envs/toy_text/grid_world.h"
#include "envs/toy_text/taxi.h"

namespace gymrpc::envs {

absl::Status RegisterToyTextEnvs(Registry& registry) {
  RETURN_IF_ERROR(registry.Register(TaxiSpec(), MakeTaxi));
  RETURN_IF_ERROR(registry.Register(GridWorldSpec(), MakeGridWorld));
  return absl::OkStatus();
}

}  // namespace gymrpc::envs
