// HealthService: gRPC's health-checking protocol (grpc.health.v1.Health), for load balancers,
// Kubernetes probes and Docker's HEALTHCHECK. SERVING for the server ("") and for
// gymrpc.v1.EnvService until the drain starts, NOT_SERVING from then on.
//
// Check runs on the server's completion queues like every gymrpc call, raw like them (its
// request parsed by EnvServer, request_bytes.h). gRPC's default health service would bring a
// polling thread of its own, which takes the gymrpc calls' socket events off the io threads and
// costs every step a hand-over between threads (about 20 us on the 2-core machine). Watch, a
// long-lived stream that few clients open, blocks one of gRPC's sync threads; it too takes its
// request as bytes and parses it itself, where gRPC's parse would answer bad bytes INTERNAL.
#ifndef GYMRPC_SERVER_HEALTH_SERVICE_H_
#define GYMRPC_SERVER_HEALTH_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <cstddef>
#include <mutex>

#include "grpc/health/v1/health.grpc.pb.h"

namespace gymrpc::server {

class HealthService final
    : public grpc::health::v1::Health::WithRawMethod_Check<grpc::health::v1::Health::Service> {
 public:
  using Request = grpc::health::v1::HealthCheckRequest;
  using Response = grpc::health::v1::HealthCheckResponse;

  // Requests over `max_request_bytes` are refused, as every other call's (request_bytes.h).
  explicit HealthService(size_t max_request_bytes);

  // Answers a Check call; NOT_FOUND for a service this server does not offer.
  grpc::Status Answer(const Request& request, Response* response) const;

  // NOT_SERVING from now on.
  void StopServing();
  // Ends the Watch streams, so that the server's shutdown need not wait for them.
  void EndWatches();

 private:
  // Watch, its request as bytes: one request, then the status at once and at every change,
  // until the client goes or the watches end. (Not an overload of the generated Watch, which
  // the bytes handler replaces.)
  grpc::Status WatchBytes(grpc::ServerContext* context,
                          grpc::ServerSplitStreamer<grpc::ByteBuffer, grpc::ByteBuffer>* stream);

  Response::ServingStatus StatusOf(const std::string& service) const;

  const size_t max_request_bytes_;
  mutable std::mutex mu_;
  std::condition_variable changed_;
  bool serving_ = true;
  bool watches_ended_ = false;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_HEALTH_SERVICE_H_
