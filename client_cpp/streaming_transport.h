// StreamingTransport: an EnvTransport whose calls ride on one Session stream (session_stream.h),
// which saves a round of call setup per step. The stream is opened at the first call, and again
// after one broke (the server ended it, or a call missed its deadline: that call fails, the next
// opens a new stream); its first request names the environment, later ones leave the handle
// empty. One thread at a time may use it, as SessionStream.
#ifndef GYMRPC_CLIENT_CPP_STREAMING_TRANSPORT_H_
#define GYMRPC_CLIENT_CPP_STREAMING_TRANSPORT_H_

#include <chrono>
#include <memory>
#include <string>
#include <utility>

#include "client_cpp/env_transport.h"
#include "client_cpp/session_stream.h"

namespace gymrpc::client {

class StreamingTransport final : public EnvTransport {
 public:
  StreamingTransport(v1::EnvService::Stub& stub, std::string handle,
                     std::chrono::milliseconds timeout)
      : stub_(stub), handle_(std::move(handle)), timeout_(timeout) {}

  absl::Status Reset(v1::ResetRequest& request, v1::ResetResponse* response) override;
  absl::Status Step(v1::StepRequest& request, v1::StepResponse* response) override;
  absl::Status Render(v1::RenderRequest& request, v1::RenderResponse* response) override;
  absl::Status VectorReset(v1::VectorResetRequest& request,
                           v1::VectorResetResponse* response) override;
  absl::Status VectorStep(v1::VectorStepRequest& request,
                          v1::VectorStepResponse* response) override;
  void End() override { stream_.reset(); }
  void Rebind(std::string handle) override {
    End();
    handle_ = std::move(handle);
  }

 private:
  // How one kind of call sits in the Session's oneofs: the SessionRequest member that carries
  // its request (lent to it and taken back) and the SessionResponse member of its answer.
  template <typename Request, typename Response>
  struct Member {
    void (v1::SessionRequest::*lend)(Request*);
    Request* (v1::SessionRequest::*take_back)();
    v1::SessionResponse::ResponseCase answer_case;
    Response* (v1::SessionResponse::*answer)();
  };

  template <typename Request, typename Response>
  absl::Status Call(const Member<Request, Response>& member, Request& request, Response* response);

  v1::EnvService::Stub& stub_;
  std::string handle_;
  std::chrono::milliseconds timeout_;
  std::unique_ptr<SessionStream> stream_;
  bool bound_ = false;  // the open stream knows the handle
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_STREAMING_TRANSPORT_H_
