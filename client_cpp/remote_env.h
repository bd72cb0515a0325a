// RemoteEnv: an environment that lives in a gymrpc-server, with the Gym API. Every call has a
// deadline; errors are absl::Status values carrying the server's gRPC code and message. Calls
// are unary RPCs, or with MakeOptions::streaming ride on one Session stream. A server that has
// gone away answers every call with UNAVAILABLE at once (calls do not wait for it to come back);
// Reconnect then waits for it and makes the environment again.
//
//   auto env = gymrpc::client::RemoteEnv::Make("127.0.0.1:50051", "Taxi-v3", {},
//                                              {.render_mode = "ansi"});
//   auto [obs, info] = *(*env)->Reset(42, {});
//   auto step = (*env)->Step(Tensor::Scalar(int64_t{1}));
#ifndef GYMRPC_CLIENT_CPP_REMOTE_ENV_H_
#define GYMRPC_CLIENT_CPP_REMOTE_ENV_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "client_cpp/backoff.h"
#include "client_cpp/env.h"
#include "client_cpp/env_transport.h"
#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::client {

struct MakeOptions {
  // One of the spec's render modes, or empty for no rendering.
  std::string render_mode;
  // Overrides the spec's time limit when set.
  std::optional<int> max_episode_steps;
  // The deadline of each call, from when it starts.
  std::chrono::milliseconds timeout{10'000};
  // Reset, Step and Render travel on one Session stream (streaming_transport.h) instead of a
  // unary call each: the same answers and errors, without a round of call setup per step. A stream
  // that ends or misses a deadline fails that call; the next call opens a new stream.
  bool streaming = false;
  // How Reconnect waits for a server that went away: 250 ms growing to 5 s between attempts,
  // for 60 s in all.
  BackoffPolicy reconnect;
};

class RemoteEnv final : public Env {
 public:
  // Makes `env_id` on the server behind `channel` (gymnasium.make(env_id, **kwargs)).
  static absl::StatusOr<std::unique_ptr<RemoteEnv>> Make(std::shared_ptr<grpc::Channel> channel,
                                                         std::string_view env_id,
                                                         const Struct& kwargs = {},
                                                         MakeOptions options = {});
  // The same over a new insecure channel to `target` ("127.0.0.1:50051").
  static absl::StatusOr<std::unique_ptr<RemoteEnv>> Make(const std::string& target,
                                                         std::string_view env_id,
                                                         const Struct& kwargs = {},
                                                         MakeOptions options = {});

  // Closes the remote environment if Close was not called (errors are ignored: the server's
  // idle timeout frees it anyway).
  ~RemoteEnv() override;
  RemoteEnv(const RemoteEnv&) = delete;
  RemoteEnv& operator=(const RemoteEnv&) = delete;

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }

  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override;
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed = std::nullopt) {
    return Reset(seed, Struct{});
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  // Step with a Discrete action.
  absl::StatusOr<StepResult> Step(int64_t action) { return Step(Tensor::Scalar(action)); }
  absl::StatusOr<RenderFrame> Render() override;
  absl::Status Close() override;
  // Makes the environment again on the same channel after its server went away (a call failed
  // with UNAVAILABLE) or forgot it (NOT_FOUND: a restarted server, or one that closed it for
  // being idle): waits, with MakeOptions::reconnect's backoff, until the server answers, closes
  // the old environment if the server still has it, and makes a new one with the same id,
  // kwargs, render mode, time limit and streaming mode. The episode in flight is lost: as after
  // Make, the next call must be Reset (Step is FAILED_PRECONDITION before it). Errors:
  // DEADLINE_EXCEEDED when the server did not answer within the policy's deadline (the message
  // says how long and the last failure); the server's own status when it refuses the new
  // environment (no such id, RESOURCE_EXHAUSTED, UNAUTHENTICATED); FAILED_PRECONDITION when it
  // offers the environment with other spaces, or after Close.
  absl::Status Reconnect() override;

  // Gymnasium's env.unwrapped.P, for environments whose spec has has_transition_model.
  absl::StatusOr<TransitionModel> GetTransitionModel();

  // The spec as made: id, description, spaces, limits, render modes, kwargs.
  const v1::EnvSpec& spec() const { return spec_; }
  // The server's handle; a new one after Reconnect.
  const std::string& handle() const { return handle_; }

 private:
  RemoteEnv(std::shared_ptr<grpc::Channel> channel, MakeOptions options,
            v1::MakeRequest make_request, std::string handle, v1::EnvSpec spec,
            Space observation_space, Space action_space);

  absl::Status CheckOpen() const;

  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::EnvService::Stub> stub_;
  MakeOptions options_;
  v1::MakeRequest make_request_;  // what Reconnect sends again
  std::string handle_;
  v1::EnvSpec spec_;
  Space observation_space_;
  Space action_space_;
  bool closed_ = false;
  std::unique_ptr<EnvTransport> transport_;  // unary calls, or the Session stream
};

// The specs of every environment the server offers (for their default kwargs).
absl::StatusOr<std::vector<v1::EnvSpec>> ListEnvs(
    const std::shared_ptr<grpc::Channel>& channel,
    std::chrono::milliseconds timeout = std::chrono::milliseconds(10'000));

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_REMOTE_ENV_H_
