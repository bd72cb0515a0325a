#include "client_cpp/streaming_transport.h"

#include "absl/strings/str_cat.h"

namespace gymrpc::client {

template <typename Request, typename Response>
absl::Status StreamingTransport::Call(const Member<Request, Response>& member, Request& request,
                                      Response* response) {
  if (stream_ == nullptr || stream_->broken()) {
    stream_ = std::make_unique<SessionStream>(stub_);
    bound_ = false;
  }
  // The stream is bound by its first request; later ones need not repeat the handle.
  if (!bound_) request.set_handle(handle_);
  // The request is lent to the SessionRequest rather than copied or moved into it: this is a
  // step's hot path. No arena is involved, so the unsafe_arena_ accessors only set and clear
  // the oneof's pointer; the request is taken back before `session_request` goes, and nothing
  // refers to it once Call returns (SessionStream waits for, or cancels, every operation).
  v1::SessionRequest session_request;
  (session_request.*member.lend)(&request);
  v1::SessionResponse session_response;
  absl::Status status = stream_->Call(session_request, &session_response, timeout_);
  (session_request.*member.take_back)();
  bound_ = !stream_->broken();
  if (!status.ok()) return status;
  if (session_response.response_case() != member.answer_case) {
    return absl::InternalError(absl::StrCat("the session answered a request with response case ",
                                            session_response.response_case(), ", not ",
                                            member.answer_case));
  }
  // Swapping messages of no arena exchanges their pointers: no copy.
  response->Swap((session_response.*member.answer)());
  return absl::OkStatus();
}

absl::Status StreamingTransport::Reset(v1::ResetRequest& request, v1::ResetResponse* response) {
  static constexpr Member<v1::ResetRequest, v1::ResetResponse> kReset{
      &v1::SessionRequest::unsafe_arena_set_allocated_reset,
      &v1::SessionRequest::unsafe_arena_release_reset, v1::SessionResponse::kReset,
      &v1::SessionResponse::mutable_reset};
  return Call(kReset, request, response);
}

absl::Status StreamingTransport::Step(v1::StepRequest& request, v1::StepResponse* response) {
  static constexpr Member<v1::StepRequest, v1::StepResponse> kStep{
      &v1::SessionRequest::unsafe_arena_set_allocated_step,
      &v1::SessionRequest::unsafe_arena_release_step, v1::SessionResponse::kStep,
      &v1::SessionResponse::mutable_step};
  return Call(kStep, request, response);
}

absl::Status StreamingTransport::Render(v1::RenderRequest& request, v1::RenderResponse* response) {
  static constexpr Member<v1::RenderRequest, v1::RenderResponse> kRender{
      &v1::SessionRequest::unsafe_arena_set_allocated_render,
      &v1::SessionRequest::unsafe_arena_release_render, v1::SessionResponse::kRender,
      &v1::SessionResponse::mutable_render};
  return Call(kRender, request, response);
}

absl::Status StreamingTransport::VectorReset(v1::VectorResetRequest& request,
                                             v1::VectorResetResponse* response) {
  static constexpr Member<v1::VectorResetRequest, v1::VectorResetResponse> kVectorReset{
      &v1::SessionRequest::unsafe_arena_set_allocated_vector_reset,
      &v1::SessionRequest::unsafe_arena_release_vector_reset, v1::SessionResponse::kVectorReset,
      &v1::SessionResponse::mutable_vector_reset};
  return Call(kVectorReset, request, response);
}

absl::Status StreamingTransport::VectorStep(v1::VectorStepRequest& request,
                                            v1::VectorStepResponse* response) {
  static constexpr Member<v1::VectorStepRequest, v1::VectorStepResponse> kVectorStep{
      &v1::SessionRequest::unsafe_arena_set_allocated_vector_step,
      &v1::SessionRequest::unsafe_arena_release_vector_step, v1::SessionResponse::kVectorStep,
      &v1::SessionResponse::mutable_vector_step};
  return Call(kVectorStep, request, response);
}

}  // namespace gymrpc::client
