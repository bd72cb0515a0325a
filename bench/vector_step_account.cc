#include "bench/vector_step_account.h"

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "bench/latency_figure.h"
#include "client_cpp/remote_vector_env.h"
#include "common/rng.h"
#include "common/status_macros.h"
#include "common/thread_pool.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "envs/vector_env.h"
#include "gymrpc/v1/env_service.pb.h"
#include "wire/convert.h"
#include "wire/results_convert.h"

namespace gymrpc::bench {
namespace {

constexpr uint64_t kSeed = 42;
// Action batches drawn beforehand and used in turn, and as many answers for the wire parts.
constexpr int kBatches = 64;

// What every part's figure needs: the remote copies (the baseline), the same copies in-process
// on the server's pool and on one thread, and the messages of real steps.
struct Account {
  std::unique_ptr<client::RemoteVectorEnv> remote;
  std::unique_ptr<ThreadPool> pool;
  std::unique_ptr<envs::VectorEnv> pooled;
  std::unique_ptr<envs::VectorEnv> one_thread;
  std::vector<Tensor> actions;
  std::vector<VectorStepResult> results;
  std::vector<std::string> answers;  // serialized VectorStepResponses of `results`
  size_t request_bytes = 0;
  size_t answer_bytes = 0;
  size_t next_remote = 0;
};

absl::StatusOr<std::unique_ptr<Account>> MakeAccount(const WireBench& bench,
                                                     const std::string& env_id, int num_envs) {
  auto account = std::make_unique<Account>();
  auto channel = grpc::CreateChannel(bench.server_target, grpc::InsecureChannelCredentials());
  ASSIGN_OR_RETURN(account->remote, client::RemoteVectorEnv::Make(channel, env_id, num_envs));
  envs::Registry registry;
  RETURN_IF_ERROR(envs::RegisterToyTextEnvs(registry));
  RETURN_IF_ERROR(envs::RegisterPhysicsEnvs(registry));
  account->pool = std::make_unique<ThreadPool>(
      std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, num_envs));
  ASSIGN_OR_RETURN(account->pooled,
                   envs::MakeVectorEnv(registry, env_id, num_envs, {}, {}, AutoresetMode::kNextStep,
                                       account->pool.get()));
  ASSIGN_OR_RETURN(account->one_thread, envs::MakeVectorEnv(registry, env_id, num_envs));
  Rng rng(kSeed);
  for (int i = 0; i < kBatches; ++i) {
    account->actions.push_back(account->remote->action_space().Sample(rng));
  }
  RETURN_IF_ERROR(account->remote->Reset(kSeed).status());
  RETURN_IF_ERROR(account->pooled->Reset(kSeed, {}).status());
  RETURN_IF_ERROR(account->one_thread->Reset(kSeed, {}).status());
  for (const Tensor& actions : account->actions) {
    ASSIGN_OR_RETURN(VectorStepResult result, account->one_thread->Step(actions));
    v1::VectorStepResponse response;
    wire::VectorStepResultToProto(result, /*pack_infos=*/true, &response);
    account->answers.push_back(response.SerializeAsString());
    account->results.push_back(std::move(result));
  }
  v1::VectorStepRequest request;
  request.set_handle(account->remote->handle());
  wire::TensorToProto(account->actions[0], request.mutable_actions());
  account->request_bytes = request.ByteSizeLong();
  account->answer_bytes = account->answers[0].size();
  return account;
}

// A part (`part`, called with the batch index to use) against the whole remote step.
absl::StatusOr<Figure> PartFigure(const WireBench& bench, const std::string& env_id, int num_envs,
                                  const InterleaveOptions& options, const std::string& part_name,
                                  const std::function<absl::Status(Account&, size_t)>& part) {
  ASSIGN_OR_RETURN(std::unique_ptr<Account> account, MakeAccount(bench, env_id, num_envs));
  size_t next_part = 0;
  const Probe subject{.run = [&]() -> absl::Status {
    RETURN_IF_ERROR(part(*account, next_part));
    next_part = (next_part + 1) % kBatches;
    return absl::OkStatus();
  }};
  const Probe whole{.run = [&]() -> absl::Status {
    RETURN_IF_ERROR(account->remote->Step(account->actions[account->next_remote]).status());
    account->next_remote = (account->next_remote + 1) % kBatches;
    return absl::OkStatus();
  }};
  ASSIGN_OR_RETURN(InterleavedSamples samples, MeasureInterleaved(subject, whole, options));
  RETURN_IF_ERROR(account->remote->Close());
  return LatencyFigure(
      absl::StrCat("vector_step_part/", env_id, "_x", num_envs, "/", part_name), std::move(samples),
      absl::StrCat("the whole unary RemoteVectorEnv::Step (", account->request_bytes, " B out, ",
                   account->answer_bytes, " B back)"),
      std::nullopt);
}

}  // namespace

std::vector<FigureFunction> VectorStepAccountFigures(const WireBench& bench,
                                                     const std::string& env_id, int num_envs,
                                                     const InterleaveOptions& options) {
  using Part = std::function<absl::Status(Account&, size_t)>;
  const std::vector<std::pair<std::string, Part>> parts = {
      {"server_steps", [](Account& a, size_t i) { return a.pooled->Step(a.actions[i]).status(); }},
      {"server_steps_one_thread",
       [](Account& a, size_t i) { return a.one_thread->Step(a.actions[i]).status(); }},
      {"server_answer",
       [](Account& a, size_t i) {
         v1::VectorStepResponse response;
         wire::VectorStepResultToProto(a.results[i], /*pack_infos=*/true, &response);
         std::string bytes;
         return response.SerializeToString(&bytes) ? absl::OkStatus()
                                                   : absl::InternalError("serialization failed");
       }},
      {"client_conversions",
       [](Account& a, size_t i) -> absl::Status {
         v1::VectorStepRequest request;
         request.set_handle(a.remote->handle());
         wire::TensorToProto(a.actions[i], request.mutable_actions());
         std::string bytes;
         if (!request.SerializeToString(&bytes)) return absl::InternalError("serialization failed");
         v1::VectorStepResponse response;
         if (!response.ParseFromString(a.answers[i])) return absl::InternalError("parse failed");
         return wire::VectorStepResultFromProto(response, a.remote->num_envs()).status();
       }},
      {"raw_round_trip",
       [&bench](Account& a, size_t) {
         return bench.ping_pong->RoundTrip(a.request_bytes, a.answer_bytes);
       }},
  };
  std::vector<FigureFunction> figures;
  for (const auto& [name, part] : parts) {
    figures.push_back([&bench, env_id, num_envs, options, name, part] {
      return PartFigure(bench, env_id, num_envs, options, name, part);
    });
  }
  return figures;
}

}  // namespace gymrpc::bench
