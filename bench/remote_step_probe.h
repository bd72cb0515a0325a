// RemoteStepProbe: Step after Step on a RemoteEnv, as a Probe to time: what an agent's step
// costs over the wire, conversions and deadline included. Unary or streaming as the
// MakeOptions say, so the step figures differ only in those options.
#ifndef GYMRPC_BENCH_REMOTE_STEP_PROBE_H_
#define GYMRPC_BENCH_REMOTE_STEP_PROBE_H_

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "bench/interleave.h"
#include "client_cpp/remote_env.h"

namespace gymrpc::bench {

class RemoteStepProbe {
 public:
  // Makes `env_id` on `target`, draws seeded random actions (so sampling is not timed), resets
  // with a seed and takes one step to learn the messages' sizes.
  static absl::StatusOr<std::unique_ptr<RemoteStepProbe>> Make(const std::string& target,
                                                               const std::string& env_id,
                                                               const client::MakeOptions& options);
  RemoteStepProbe(const RemoteStepProbe&) = delete;
  RemoteStepProbe& operator=(const RemoteStepProbe&) = delete;

  // One Step timed, the actions used in turn; an ended episode is reset untimed before the
  // next. Refers to this object, which must outlive it.
  Probe probe();

  // The serialized protobuf a step sends and gets back (StepRequest and StepResponse, or the
  // SessionRequest and SessionResponse around them when streaming); gRPC's framing and headers
  // come on top.
  size_t request_bytes() const { return request_bytes_; }
  size_t response_bytes() const { return response_bytes_; }

  absl::Status Close() { return env_->Close(); }

 private:
  RemoteStepProbe(std::unique_ptr<client::RemoteEnv> env, std::vector<Tensor> actions)
      : env_(std::move(env)), actions_(std::move(actions)) {}

  std::unique_ptr<client::RemoteEnv> env_;
  std::vector<Tensor> actions_;
  size_t next_action_ = 0;
  bool episode_over_ = false;
  size_t request_bytes_ = 0;
  size_t response_bytes_ = 0;
};

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_REMOTE_STEP_PROBE_H_
