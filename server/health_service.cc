#include "server/health_service.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "common/message_text.h"
#include "server/request_bytes.h"
#include "wire/convert.h"

namespace gymrpc::server {
namespace {

bool Offered(const std::string& service) {
  return service.empty() || service == "gymrpc.v1.EnvService";
}

// Watch is the service's method 1 (health.proto's order).
constexpr int kWatchMethod = 1;

}  // namespace

HealthService::HealthService(size_t max_request_bytes) : max_request_bytes_(max_request_bytes) {
  // The generated WithSplitStreamingMethod_Watch does this with typed messages, which gRPC
  // would parse; bytes let Watch parse its request as Check does.
  MarkMethodStreamed(
      kWatchMethod,
      new grpc::internal::SplitServerStreamingHandler<grpc::ByteBuffer, grpc::ByteBuffer>(
          [this](grpc::ServerContext* context,
                 grpc::ServerSplitStreamer<grpc::ByteBuffer, grpc::ByteBuffer>* stream) {
            return WatchBytes(context, stream);
          }));
}

HealthService::Response::ServingStatus HealthService::StatusOf(const std::string& service) const {
  if (!Offered(service)) return Response::SERVICE_UNKNOWN;
  return serving_ ? Response::SERVING : Response::NOT_SERVING;
}

grpc::Status HealthService::Answer(const Request& request, Response* response) const {
  if (!Offered(request.service())) {
    return grpc::Status(
        grpc::StatusCode::NOT_FOUND,
        absl::StrCat("this server offers no service named \"", ShortForMessage(request.service()),
                     "\"; it offers \"\" and gymrpc.v1.EnvService"));
  }
  std::lock_guard lock(mu_);
  response->set_status(StatusOf(request.service()));
  return grpc::Status::OK;
}

void HealthService::StopServing() {
  std::lock_guard lock(mu_);
  serving_ = false;
  changed_.notify_all();
}

void HealthService::EndWatches() {
  std::lock_guard lock(mu_);
  watches_ended_ = true;
  changed_.notify_all();
}

grpc::Status HealthService::WatchBytes(
    grpc::ServerContext* context,
    grpc::ServerSplitStreamer<grpc::ByteBuffer, grpc::ByteBuffer>* stream) {
  grpc::ByteBuffer request_bytes;
  Request request;
  if (!stream->Read(&request_bytes)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "Watch takes one HealthCheckRequest; the client sent none");
  }
  if (absl::Status parsed = ParseRequest(request_bytes, max_request_bytes_, request);
      !parsed.ok()) {
    return wire::ToGrpcStatus(parsed);
  }
  std::unique_lock lock(mu_);
  bool first = true;
  Response::ServingStatus sent = Response::UNKNOWN;
  while (!watches_ended_ && !context->IsCancelled()) {
    const Response::ServingStatus now = StatusOf(request.service());
    if (first || now != sent) {
      Response response;
      response.set_status(now);
      lock.unlock();
      grpc::ByteBuffer response_bytes;
      if (absl::Status serialized = SerializeResponse(response, &response_bytes);
          !serialized.ok()) {
        return wire::ToGrpcStatus(serialized);
      }
      if (!stream->Write(response_bytes)) return grpc::Status::OK;  // the client went away
      lock.lock();
      first = false;
      sent = now;
    }
    // Woken by a change; the timeout notices a cancelled client.
    changed_.wait_for(lock, std::chrono::milliseconds(100));
  }
  return grpc::Status(grpc::StatusCode::UNAVAILABLE, "gymrpc-server is shutting down");
}

}  // namespace gymrpc::server
