#include "server/metrics.h"

#include <google/protobuf/descriptor.h>

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace gymrpc::server {
namespace {

// From a ListEnvs (microseconds) to a Make of many Bullet copies (seconds): a step over the wire
// falls in the lowest buckets, so they are the finest.
const prometheus::Histogram::BucketBoundaries& DurationBuckets() {
  static const auto* const kBuckets = new prometheus::Histogram::BucketBoundaries{
      10e-6, 25e-6, 50e-6, 100e-6, 250e-6, 500e-6, 1e-3, 2.5e-3, 5e-3,
      10e-3, 25e-3, 50e-3, 100e-3, 250e-3, 1.0,    2.5,  10.0};
  return *kBuckets;
}

const char* ReasonLabel(Refusal refusal) {
  switch (refusal) {
    case Refusal::kMaxEnvs:
      return "max_envs";
    case Refusal::kMaxEnvsPerClient:
      return "max_envs_per_client";
    case Refusal::kMaxEnvBytes:
      return "max_env_bytes";
    case Refusal::kMaxEnvBytesPerClient:
      return "max_env_bytes_per_client";
    case Refusal::kMaxVectorCopies:
      return "max_vector_copies";
    case Refusal::kMaxStreams:
      return "max_streams";
    case Refusal::kMaxStreamsPerClient:
      return "max_streams_per_client";
    case Refusal::kMaxMessageBytes:
      return "max_message_bytes";
    case Refusal::kAuthTokenFile:
      return "auth_token_file";
  }
  return "unknown";
}

absl::StatusCode CodeOf(Refusal refusal) {
  return refusal == Refusal::kAuthTokenFile ? absl::StatusCode::kUnauthenticated
                                            : absl::StatusCode::kResourceExhausted;
}

// The label set `base` with the client's identity, when there is one.
prometheus::Labels WithClient(prometheus::Labels base, const std::string& client) {
  if (!client.empty()) base.emplace("client", client);
  return base;
}

}  // namespace

std::string MethodOfRequest(absl::string_view request_name) {
  return std::string(absl::StripSuffix(request_name, "Request"));
}

RpcMetrics::RpcMetrics(prometheus::Family<prometheus::Histogram>& family, std::string method)
    : family_(family), method_(std::move(method)) {
  by_code_[0] = &family_.Add({{"method", method_}, {"code", "OK"}}, DurationBuckets());
}

void RpcMetrics::Observe(absl::StatusCode code, std::chrono::steady_clock::duration elapsed) {
  int index = static_cast<int>(code);
  if (index < 0 || index >= kCodes) index = static_cast<int>(absl::StatusCode::kUnknown);
  prometheus::Histogram* histogram = by_code_[index].load(std::memory_order_acquire);
  if (histogram == nullptr) {
    // Two threads may get here at once: the family gives both the same histogram.
    histogram =
        &family_.Add({{"method", method_},
                      {"code", absl::StatusCodeToString(static_cast<absl::StatusCode>(index))}},
                     DurationBuckets());
    by_code_[index].store(histogram, std::memory_order_release);
  }
  histogram->Observe(std::chrono::duration<double>(elapsed).count());
}

ServerMetrics::ServerMetrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      environments_(prometheus::BuildGauge()
                        .Name("gymrpc_environments")
                        .Help("Live environments, a vector environment counting its copies, by "
                              "environment id and client identity.")
                        .Register(*registry_)),
      steps_(prometheus::BuildCounter()
                 .Name("gymrpc_steps_total")
                 .Help("Environment steps served, a vector step of N copies counting N, by "
                       "environment id and client identity.")
                 .Register(*registry_)),
      rpc_duration_(prometheus::BuildHistogram()
                        .Name("gymrpc_rpc_duration_seconds")
                        .Help("Time the server took to answer a call, from its request read to "
                              "its answer ready, by method (a Session stream's requests as "
                              "Session.Step and so on) and gRPC status code.")
                        .Register(*registry_)),
      refusals_(prometheus::BuildCounter()
                    .Name("gymrpc_refusals_total")
                    .Help("Calls refused by a limit or for want of a token, by gRPC status "
                          "code, reason (the flag: max_envs, max_envs_per_client, "
                          "max_env_bytes, max_env_bytes_per_client, max_vector_copies, "
                          "max_streams, max_streams_per_client, max_message_bytes, "
                          "auth_token_file) and client identity.")
                    .Register(*registry_)),
      session_streams_(prometheus::BuildGauge()
                           .Name("gymrpc_session_streams")
                           .Help("Session streams open.")
                           .Register(*registry_)
                           .Add({})),
      idle_reaps_(prometheus::BuildCounter()
                      .Name("gymrpc_idle_reaps_total")
                      .Help("Environments closed after --idle_timeout_seconds without a call.")
                      .Register(*registry_)
                      .Add({})) {
  // SessionRequest's cases are its oneof's field numbers; 0 is a request with none set.
  const google::protobuf::OneofDescriptor* request =
      v1::SessionRequest::descriptor()->FindOneofByName("request");
  int largest = 0;
  for (int i = 0; i < request->field_count(); ++i) {
    largest = std::max(largest, request->field(i)->number());
  }
  session_requests_.assign(largest + 1, ForMethod("Session"));
  for (int i = 0; i < request->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* field = request->field(i);
    session_requests_[field->number()] =
        ForMethod(absl::StrCat("Session.", MethodOfRequest(field->message_type()->name())));
  }
}

EnvMetrics* ServerMetrics::ForEnv(const std::string& env_id, const std::string& client) {
  std::lock_guard lock(mu_);
  auto key = std::make_pair(env_id, client);
  if (auto it = envs_.find(key); it != envs_.end()) return &it->second;
  const prometheus::Labels labels = WithClient({{"env_id", env_id}}, client);
  auto [it, inserted] =
      envs_.emplace(std::move(key), EnvMetrics{environments_.Add(labels), steps_.Add(labels)});
  return &it->second;
}

RpcMetrics* ServerMetrics::ForMethod(const std::string& method) {
  std::lock_guard lock(mu_);
  auto [it, inserted] = methods_.try_emplace(method, rpc_duration_, method);
  return &it->second;
}

void ServerMetrics::ObserveSessionRequest(const v1::SessionRequest& request,
                                          const v1::SessionResponse& response,
                                          std::chrono::steady_clock::duration elapsed) {
  const size_t index = static_cast<size_t>(request.request_case());
  RpcMetrics* rpc =
      index < session_requests_.size() ? session_requests_[index] : session_requests_[0];
  rpc->Observe(response.has_error() ? static_cast<absl::StatusCode>(response.error().code())
                                    : absl::StatusCode::kOk,
               elapsed);
}

void ServerMetrics::Refused(Refusal refusal, const std::string& client) {
  refusals_
      .Add(WithClient(
          {{"code", absl::StatusCodeToString(CodeOf(refusal))}, {"reason", ReasonLabel(refusal)}},
          client))
      .Increment();
}

}  // namespace gymrpc::server
