// RemoteVectorEnv: a vector environment that lives in a gymrpc-server (gymnasium.make_vec):
// num_envs copies of one environment, reset and stepped together in one call each, the copies
// stepping in parallel on the server. Observations travel packed, as one tensor of shape
// (num_envs, *single shape), and so do the infos' keys of numbers and bools, one tensor per key
// (wire/packed_infos.h), turned back into one Struct per copy; see envs/vector_env.h for the
// autoreset modes.
//
//   auto envs = gymrpc::client::RemoteVectorEnv::Make(channel, "CartPole-v1", 16);
//   auto reset = (*envs)->Reset(/*seed=*/0);          // copy i reset with seed 0 + i
//   auto step = (*envs)->Step(actions);               // actions: shape (16,), int64
#ifndef GYMRPC_CLIENT_CPP_REMOTE_VECTOR_ENV_H_
#define GYMRPC_CLIENT_CPP_REMOTE_VECTOR_ENV_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/backoff.h"
#include "client_cpp/env_transport.h"
#include "client_cpp/vector_env.h"
#include "common/gym_types.h"
#include "common/space.h"
#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::client {

struct VectorMakeOptions {
  // Overrides the spec's time limit of every copy when set.
  std::optional<int> max_episode_steps;
  AutoresetMode autoreset_mode = AutoresetMode::kNextStep;
  // The deadline of each call, from when it starts.
  std::chrono::milliseconds timeout{10'000};
  // Reset and Step ride on one Session stream (as MakeOptions::streaming).
  bool streaming = false;
  // How Reconnect waits for a server that went away (as MakeOptions::reconnect).
  BackoffPolicy reconnect;
};

class RemoteVectorEnv final : public VectorEnv {
 public:
  static absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> Make(
      std::shared_ptr<grpc::Channel> channel, std::string_view env_id, int num_envs,
      const Struct& kwargs = {}, VectorMakeOptions options = {});

  // Closes the remote vector environment if Close was not called (errors ignored).
  ~RemoteVectorEnv() override;
  RemoteVectorEnv(const RemoteVectorEnv&) = delete;
  RemoteVectorEnv& operator=(const RemoteVectorEnv&) = delete;

  int num_envs() const override { return num_envs_; }
  AutoresetMode autoreset_mode() const override { return options_.autoreset_mode; }
  const Space& single_observation_space() const override { return single_observation_space_; }
  const Space& single_action_space() const override { return single_action_space_; }
  // The batched spaces, (num_envs, *single shape).
  const Space& observation_space() const { return observation_space_; }
  const Space& action_space() const { return action_space_; }

  // Copy i is reset with seed + i; with `mask` (num_envs flags), only the marked copies.
  absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed, const Struct& options,
                                          const std::vector<bool>& mask) override;
  absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed = std::nullopt) {
    return Reset(seed, {}, {});
  }
  // One action per copy, stacked: shape (num_envs, *single action shape).
  absl::StatusOr<VectorStepResult> Step(const Tensor& actions) override;
  absl::Status Close();
  // As RemoteEnv::Reconnect: waits with VectorMakeOptions::reconnect's backoff for the server,
  // and makes the copies again with the same id, number, kwargs, time limit, autoreset and
  // streaming mode. Every copy's episode is lost: the next call must be Reset. The same errors,
  // and FAILED_PRECONDITION when the server makes another number of copies.
  absl::Status Reconnect() override;

  const v1::EnvSpec& spec() const { return spec_; }
  // The server's handle; a new one after Reconnect.
  const std::string& handle() const { return handle_; }

 private:
  RemoteVectorEnv(std::shared_ptr<grpc::Channel> channel, VectorMakeOptions options,
                  v1::MakeRequest make_request, std::string handle, int num_envs, v1::EnvSpec spec,
                  Space single_observation, Space single_action, Space observation, Space action);

  absl::Status CheckOpen() const;

  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::EnvService::Stub> stub_;
  VectorMakeOptions options_;
  v1::MakeRequest make_request_;  // what Reconnect sends again
  std::string handle_;
  int num_envs_;
  v1::EnvSpec spec_;
  Space single_observation_space_;
  Space single_action_space_;
  Space observation_space_;
  Space action_space_;
  bool closed_ = false;
  std::unique_ptr<EnvTransport> transport_;  // unary calls, or the Session stream
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_REMOTE_VECTOR_ENV_H_
