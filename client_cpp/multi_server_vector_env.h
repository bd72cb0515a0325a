// MultiServerVectorEnv: one vector environment whose copies are spread over several
// gymrpc-servers, so a trainer collects from many machines at once. Each server holds a
// RemoteVectorEnv of its share of the copies (shares differ by at most one, the first servers
// taking the extra ones), on a channel of its own; a step sends every share its actions at
// once and joins the answers in copy order. To the trainer it is one VectorEnv: copy i is copy
// i wherever it lives, reset with seed + i, so a run's episodes do not depend on how many
// servers it is spread over.
//
//   std::vector<std::shared_ptr<grpc::Channel>> channels = {MakeChannel("10.0.0.1:50051"),
//                                                           MakeChannel("10.0.0.2:50051")};
//   auto envs = MultiServerVectorEnv::Make(channels, "CartPole-v1", 64);  // 32 on each
#ifndef GYMRPC_CLIENT_CPP_MULTI_SERVER_VECTOR_ENV_H_
#define GYMRPC_CLIENT_CPP_MULTI_SERVER_VECTOR_ENV_H_

#include <grpcpp/grpcpp.h>

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/remote_vector_env.h"
#include "client_cpp/vector_env.h"
#include "common/thread_pool.h"

namespace gymrpc::client {

class MultiServerVectorEnv final : public VectorEnv {
 public:
  // Makes `num_envs` copies over `channels` (one per server, at most num_envs of them); every
  // server must offer `env_id` with the same spaces. The first error of any server, with the
  // copies already made on the others closed.
  static absl::StatusOr<std::unique_ptr<MultiServerVectorEnv>> Make(
      std::vector<std::shared_ptr<grpc::Channel>> channels, std::string_view env_id, int num_envs,
      const Struct& kwargs = {}, const VectorMakeOptions& options = {});

  int num_envs() const override { return num_envs_; }
  AutoresetMode autoreset_mode() const override { return parts_[0]->autoreset_mode(); }
  const Space& single_observation_space() const override {
    return parts_[0]->single_observation_space();
  }
  const Space& single_action_space() const override { return parts_[0]->single_action_space(); }

  absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed, const Struct& options,
                                          const std::vector<bool>& mask) override;
  absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed = std::nullopt) {
    return Reset(seed, {}, {});
  }
  absl::StatusOr<VectorStepResult> Step(const Tensor& actions) override;
  // Makes every server's copies again (RemoteVectorEnv::Reconnect, one server after the
  // other); every copy's episode is lost. Each server's copies are reset and stepped in one
  // call to it, so one server's failure fails the whole call, naming the server.
  absl::Status Reconnect() override;
  // Closes every server's copies; the first error.
  absl::Status Close();

  int num_servers() const { return static_cast<int>(parts_.size()); }
  // Server k's share: its copies are first_copy(k) .. first_copy(k) + part(k).num_envs() - 1.
  const RemoteVectorEnv& part(int k) const { return *parts_[k]; }
  int first_copy(int k) const { return first_copies_[k]; }

 private:
  explicit MultiServerVectorEnv(std::vector<std::unique_ptr<RemoteVectorEnv>> parts);

  std::vector<std::unique_ptr<RemoteVectorEnv>> parts_;
  std::vector<int> first_copies_;
  int num_envs_ = 0;
  // Each server's copies' last observations, for a masked reset that leaves all of them
  // alone (zeros before their first reset, as Gymnasium's buffer).
  std::vector<Tensor> last_observations_;
  // One thread per server, the caller's included, so the servers' calls overlap.
  ThreadPool pool_;
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_MULTI_SERVER_VECTOR_ENV_H_
