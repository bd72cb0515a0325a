#include "bench/grpc_echo_probe.h"

#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"
#include "bench/echo_message.h"
#include "common/status_macros.h"

namespace gymrpc::bench {

absl::StatusOr<std::unique_ptr<GrpcEchoProbe>> GrpcEchoProbe::Make(const std::string& target,
                                                                   Mode mode, size_t request_bytes,
                                                                   size_t reply_bytes) {
  std::unique_ptr<GrpcEchoProbe> probe(new GrpcEchoProbe);
  ASSIGN_OR_RETURN(probe->request_,
                   SizedEchoMessage(request_bytes, static_cast<uint32_t>(reply_bytes)));
  probe->channel_ = grpc::CreateChannel(target, grpc::InsecureChannelCredentials());
  probe->stub_ = Echo::NewStub(probe->channel_);
  if (mode == Mode::kStream) {
    ASSIGN_OR_RETURN(probe->stream_, EchoStream::Open(*probe->stub_));
  }
  RETURN_IF_ERROR(probe->Call());
  // A wrong size would compare other messages than the baseline's.
  if (probe->reply_.ByteSizeLong() != reply_bytes) {
    return absl::InternalError(absl::StrCat("echo answer of ", probe->reply_.ByteSizeLong(),
                                            " bytes, expected ", reply_bytes));
  }
  return probe;
}

absl::Status GrpcEchoProbe::Call() {
  return stream_ ? stream_->Call(request_, &reply_) : EchoUnaryCall(*stub_, request_, &reply_);
}

Probe GrpcEchoProbe::probe() {
  return Probe{.run = [this] { return Call(); }};
}

}  // namespace gymrpc::bench
