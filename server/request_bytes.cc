#include "server/request_bytes.h"

#include <grpcpp/impl/codegen/proto_utils.h>
#include <grpcpp/support/proto_buffer_reader.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "wire/parse_message.h"

namespace gymrpc::server {

int TransportMessageLimit(int max_request_bytes) {
  return static_cast<int>(
      std::min<int64_t>(int64_t{2} * max_request_bytes, std::numeric_limits<int>::max()));
}

absl::Status ParseRequest(grpc::ByteBuffer& bytes, size_t max_request_bytes,
                          google::protobuf::Message& request) {
  const size_t size = bytes.Length();
  if (size > max_request_bytes) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "the request has ", size, " bytes, over the server's limit of ", max_request_bytes,
        " (--max_message_bytes): send smaller requests (fewer copies per vector step, smaller "
        "kwargs or options)"));
  }
  {
    grpc::ProtoBufferReader reader(&bytes);
    if (reader.status().ok() && wire::ParseMessageFrom(reader, request)) return absl::OkStatus();
  }
  // Only bytes that fail are copied, to find out why.
  std::vector<grpc::Slice> slices;
  std::string flat;
  if (bytes.Dump(&slices).ok()) {
    flat.reserve(size);
    for (const grpc::Slice& slice : slices) {
      flat.append(reinterpret_cast<const char*>(slice.begin()), slice.size());
    }
  }
  return wire::DescribeBadBytes(flat, *request.GetDescriptor());
}

absl::Status SerializeResponse(const google::protobuf::Message& response, grpc::ByteBuffer* bytes) {
  bool own_buffer = false;
  const grpc::Status status =
      grpc::SerializationTraits<google::protobuf::Message>::Serialize(response, bytes, &own_buffer);
  if (status.ok()) return absl::OkStatus();
  return absl::InternalError(
      absl::StrCat("the server could not serialize its answer: ", status.error_message()));
}

}  // namespace gymrpc::server
