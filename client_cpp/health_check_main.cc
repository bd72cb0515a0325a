// gymrpc-health-check: asks a gymrpc-server whether it serves (gRPC's health protocol), for
// Docker's HEALTHCHECK, systemd and scripts. Exits 0 when it answers SERVING, 1 when it answers
// anything else (NOT_SERVING while it drains), 2 when it cannot be asked (nothing listening, a
// TLS mismatch, the deadline passed). Health checks need no token.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <iostream>
#include <string>

#include "client_cpp/channel.h"
#include "gflags/gflags.h"
#include "grpc/health/v1/health.grpc.pb.h"

DEFINE_string(target, "127.0.0.1:50051", "The server's host:port.");
DEFINE_double(timeout_seconds, 3, "How long to wait for the answer.");
DEFINE_string(tls_ca_file, "",
              "PEM file of the CA that signed the server's certificate, for a server started "
              "with --tls_cert_file; empty: plaintext.");
DEFINE_string(service, "", "The service to ask about; empty: the server as a whole.");

int main(int argc, char** argv) {
  gflags::SetUsageMessage("gymrpc-health-check [--target=HOST:PORT]: is the server serving?");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  gymrpc::client::ChannelOptions options;
  if (!FLAGS_tls_ca_file.empty()) {
    absl::StatusOr<std::string> certs = gymrpc::client::ReadPemFile(FLAGS_tls_ca_file);
    if (!certs.ok()) {
      std::cerr << "--tls_ca_file: " << certs.status() << "\n";
      return 2;
    }
    options.tls_root_certs = *certs;
  }
  auto stub = grpc::health::v1::Health::NewStub(gymrpc::client::MakeChannel(FLAGS_target, options));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::duration<double>(FLAGS_timeout_seconds)));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(FLAGS_service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) {
    std::cerr << FLAGS_target << ": " << status.error_message() << "\n";
    return 2;
  }
  std::cout << FLAGS_target << ": "
            << grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status()) << "\n";
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? 0 : 1;
}
