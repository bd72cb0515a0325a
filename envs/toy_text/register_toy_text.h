// Registers the discrete ("toy text") environments: Taxi-v3 and GridWorld-v0.
#ifndef GYMRPC_ENVS_TOY_TEXT_REGISTER_TOY_TEXT_H_
#define GYMRPC_ENVS_TOY_TEXT_REGISTER_TOY_TEXT_H_

#include "absl/status/status.h"
#include "envs/registry.h"

namespace gymrpc::envs {

absl::Status RegisterToyTextEnvs(Registry& registry);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_TOY_TEXT_REGISTER_TOY_TEXT_H_
