// The vector-environment interface that the vector training loop uses (gymnasium.vector.VectorEnv
// as the client sees it). RemoteVectorEnv implements it over gRPC; tests implement it locally.
#ifndef GYMRPC_CLIENT_CPP_VECTOR_ENV_H_
#define GYMRPC_CLIENT_CPP_VECTOR_ENV_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "common/gym_types.h"
#include "common/space.h"
#include "common/value.h"

namespace gymrpc::client {

class VectorEnv {
 public:
  virtual ~VectorEnv() = default;

  virtual int num_envs() const = 0;
  virtual AutoresetMode autoreset_mode() const = 0;
  virtual const Space& single_observation_space() const = 0;
  virtual const Space& single_action_space() const = 0;

  // Copy i is reset with seed + i; with `mask` (num_envs flags), only the marked copies.
  virtual absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed,
                                                  const Struct& options,
                                                  const std::vector<bool>& mask) = 0;
  // One action per copy, stacked: shape (num_envs, *single action shape).
  virtual absl::StatusOr<VectorStepResult> Step(const Tensor& actions) = 0;
  // As Env::Reconnect: makes the copies again after they were lost; every copy's episode is
  // lost and the next call must be Reset. Unimplemented for copies that cannot be lost.
  virtual absl::Status Reconnect() {
    return absl::UnimplementedError("this vector environment cannot be made again");
  }
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_VECTOR_ENV_H_
