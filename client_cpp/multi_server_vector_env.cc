#include "client_cpp/multi_server_vector_env.h"

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace gymrpc::client {
namespace {

absl::Status OnServer(int k, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat("server ", k, ": ", status.message()));
}

// The first server's failure, naming it; OK when every server succeeded.
absl::Status FirstError(const std::vector<absl::Status>& statuses) {
  for (size_t k = 0; k < statuses.size(); ++k) {
    if (!statuses[k].ok()) return OnServer(static_cast<int>(k), statuses[k]);
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<MultiServerVectorEnv>> MultiServerVectorEnv::Make(
    std::vector<std::shared_ptr<grpc::Channel>> channels, std::string_view env_id, int num_envs,
    const Struct& kwargs, const VectorMakeOptions& options) {
  const int servers = static_cast<int>(channels.size());
  if (servers == 0) return absl::InvalidArgumentError("no server to make the copies on");
  if (num_envs < servers) {
    return absl::InvalidArgumentError(absl::StrCat(num_envs, " copies cannot be spread over ",
                                                   servers, " servers: each needs one at least"));
  }
  // Made one server after the other; on a failure, the copies made so far are closed as
  // `parts` goes.
  std::vector<std::unique_ptr<RemoteVectorEnv>> parts;
  for (int k = 0; k < servers; ++k) {
    const int share = num_envs / servers + (k < num_envs % servers ? 1 : 0);
    absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> part =
        RemoteVectorEnv::Make(std::move(channels[k]), env_id, share, kwargs, options);
    if (!part.ok()) return OnServer(k, part.status());
    if (!parts.empty() &&
        ((*part)->single_observation_space() != parts[0]->single_observation_space() ||
         (*part)->single_action_space() != parts[0]->single_action_space())) {
      return OnServer(k, absl::FailedPreconditionError(absl::StrCat(
                             std::string(env_id), " has other spaces here than on server 0: ",
                             (*part)->single_observation_space().ToString(), " and ",
                             (*part)->single_action_space().ToString())));
    }
    parts.push_back(*std::move(part));
  }
  return std::unique_ptr<MultiServerVectorEnv>(new MultiServerVectorEnv(std::move(parts)));
}

MultiServerVectorEnv::MultiServerVectorEnv(std::vector<std::unique_ptr<RemoteVectorEnv>> parts)
    : parts_(std::move(parts)), pool_(static_cast<int>(parts_.size())) {
  for (const auto& part : parts_) {
    first_copies_.push_back(num_envs_);
    num_envs_ += part->num_envs();
    const Space& single = part->single_observation_space();
    std::vector<int64_t> shape = {part->num_envs()};
    shape.insert(shape.end(), single.shape().begin(), single.shape().end());
    last_observations_.push_back(ZeroTensor(single.dtype(), std::move(shape)));
  }
}

absl::StatusOr<VectorResetResult> MultiServerVectorEnv::Reset(std::optional<uint64_t> seed,
                                                              const Struct& options,
                                                              const std::vector<bool>& mask) {
  if (!mask.empty() && mask.size() != static_cast<size_t>(num_envs_)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the reset mask has ", mask.size(), " entries, but there are ", num_envs_, " copies"));
  }
  const int servers = num_servers();
  std::vector<absl::StatusOr<VectorResetResult>> results(servers, VectorResetResult{});
  pool_.ParallelFor(servers, [&](int64_t k) {
    const int first = first_copies_[k];
    const int count = parts_[k]->num_envs();
    std::vector<bool> part_mask;
    if (!mask.empty()) {
      part_mask.assign(mask.begin() + first, mask.begin() + first + count);
      // A server whose copies the mask leaves alone is not asked: they keep their observations.
      if (std::none_of(part_mask.begin(), part_mask.end(), [](bool b) { return b; })) {
        results[k] = VectorResetResult{last_observations_[k], std::vector<Struct>(count)};
        return;
      }
    }
    std::optional<uint64_t> part_seed;
    if (seed) part_seed = *seed + static_cast<uint64_t>(first);
    results[k] = parts_[k]->Reset(part_seed, options, part_mask);
  });
  std::vector<absl::Status> statuses;
  for (const auto& result : results) statuses.push_back(result.status());
  RETURN_IF_ERROR(FirstError(statuses));
  VectorResetResult joined;
  std::vector<Tensor> observations;
  for (int k = 0; k < servers; ++k) {
    last_observations_[k] = results[k]->observations;
    observations.push_back(results[k]->observations);
    joined.infos.insert(joined.infos.end(), results[k]->infos.begin(), results[k]->infos.end());
  }
  ASSIGN_OR_RETURN(joined.observations, ConcatTensors(observations));
  return joined;
}

absl::StatusOr<VectorStepResult> MultiServerVectorEnv::Step(const Tensor& actions) {
  if (actions.shape().empty() || actions.shape()[0] != num_envs_) {
    return absl::InvalidArgumentError(absl::StrCat("actions are stacked one per copy, shape (",
                                                   num_envs_, ", *action shape); got shape ",
                                                   ShapeString(actions.shape())));
  }
  const int servers = num_servers();
  std::vector<absl::StatusOr<VectorStepResult>> results(servers, VectorStepResult{});
  pool_.ParallelFor(servers, [&](int64_t k) {
    const int first = first_copies_[k];
    results[k] = parts_[k]->Step(TensorRows(actions, first, first + parts_[k]->num_envs()));
  });
  std::vector<absl::Status> statuses;
  for (const auto& result : results) statuses.push_back(result.status());
  RETURN_IF_ERROR(FirstError(statuses));
  VectorStepResult joined;
  std::vector<Tensor> observations;
  for (int k = 0; k < servers; ++k) {
    VectorStepResult& part = *results[k];
    last_observations_[k] = part.observations;
    observations.push_back(std::move(part.observations));
    joined.rewards.insert(joined.rewards.end(), part.rewards.begin(), part.rewards.end());
    joined.terminated.insert(joined.terminated.end(), part.terminated.begin(),
                             part.terminated.end());
    joined.truncated.insert(joined.truncated.end(), part.truncated.begin(), part.truncated.end());
    joined.infos.insert(joined.infos.end(), std::make_move_iterator(part.infos.begin()),
                        std::make_move_iterator(part.infos.end()));
  }
  ASSIGN_OR_RETURN(joined.observations, ConcatTensors(observations));
  return joined;
}

absl::Status MultiServerVectorEnv::Reconnect() {
  for (int k = 0; k < num_servers(); ++k) {
    if (absl::Status status = parts_[k]->Reconnect(); !status.ok()) return OnServer(k, status);
  }
  return absl::OkStatus();
}

absl::Status MultiServerVectorEnv::Close() {
  std::vector<absl::Status> statuses;
  for (auto& part : parts_) statuses.push_back(part->Close());
  return FirstError(statuses);
}

}  // namespace gymrpc::client
