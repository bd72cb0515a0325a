// The --env_kwargs flag of the command-line tools: "preset=4x4,slip=[0.8,0.1,0.1,0],mode=pid"
// becomes the Struct that RemoteEnv::Make sends. Values are typed as a user means them:
// true/false are bools, numbers are numbers, [a,b,...] are lists, anything else a string.
#ifndef GYMRPC_RL_TRAIN_KWARGS_FLAG_H_
#define GYMRPC_RL_TRAIN_KWARGS_FLAG_H_

#include <string>

#include "absl/status/statusor.h"
#include "common/value.h"

namespace gymrpc::train {

// InvalidArgument, naming the part, for an entry without "=", an empty key, a key given twice
// or unbalanced brackets.
absl::StatusOr<Struct> ParseKwargsFlag(const std::string& text);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_KWARGS_FLAG_H_
