// The environment interface that agents and training loops use. RemoteEnv implements it over
// gRPC; tests implement it with local doubles. It says nothing about the network.
#ifndef GYMRPC_CLIENT_CPP_ENV_H_
#define GYMRPC_CLIENT_CPP_ENV_H_

#include <cstdint>
#include <optional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/gym_types.h"
#include "common/space.h"
#include "common/value.h"

namespace gymrpc::client {

class Env {
 public:
  virtual ~Env() = default;

  virtual const Space& observation_space() const = 0;
  virtual const Space& action_space() const = 0;

  // Gymnasium's reset(seed, options) -> (observation, info).
  virtual absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed,
                                            const Struct& options) = 0;
  // Gymnasium's step(action) -> (observation, reward, terminated, truncated, info).
  virtual absl::StatusOr<StepResult> Step(const Tensor& action) = 0;
  // Gymnasium's render(), in the mode chosen when the environment was made.
  virtual absl::StatusOr<RenderFrame> Render() = 0;
  // Gymnasium's close(). Later calls fail; closing twice is fine.
  virtual absl::Status Close() = 0;
  // Makes the environment again, with the same settings, after it was lost: a call failed with
  // UNAVAILABLE (its server went away) or NOT_FOUND (the server no longer knows it). The
  // episode in flight is lost; as after a make, the next call must be Reset. An environment that
  // cannot be lost (a local one) cannot be made again: Unimplemented.
  virtual absl::Status Reconnect() {
    return absl::UnimplementedError("this environment cannot be made again");
  }
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_ENV_H_
