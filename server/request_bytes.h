// Requests and responses as the bytes gRPC carries. The server's methods are raw (the
// service's WithRawMethod_ variants), so that it parses every request itself: gRPC's own
// parse answers bytes it cannot read with INTERNAL, and refuses a message over its size limit
// by ending the call, a Session stream included. Here a request over --max_message_bytes is
// RESOURCE_EXHAUSTED and bytes that are no request INVALID_ARGUMENT (wire/parse_message.h),
// each a status the call, or the Session answer, carries.
#ifndef GYMRPC_SERVER_REQUEST_BYTES_H_
#define GYMRPC_SERVER_REQUEST_BYTES_H_

#include <google/protobuf/message.h>
#include <grpcpp/support/byte_buffer.h>

#include <cstddef>

#include "absl/status/status.h"

namespace gymrpc::server {

// The largest message gRPC reads for a server whose requests may have `max_request_bytes`:
// twice that, so that a request somewhat over the limit is read and answered (inside its
// Session stream, which goes on) rather than ending the call; gRPC ends a call whose message
// is larger still before reading it.
int TransportMessageLimit(int max_request_bytes);

// Parses `bytes` into `request`: ResourceExhausted naming --max_message_bytes for more than
// `max_request_bytes` bytes, InvalidArgument for bytes that are not a `request`.
absl::Status ParseRequest(grpc::ByteBuffer& bytes, size_t max_request_bytes,
                          google::protobuf::Message& request);

// `response` serialized as gRPC's own serializer does; Internal only for a message over
// protobuf's 2 GiB, which no answer of gymrpc's comes near.
absl::Status SerializeResponse(const google::protobuf::Message& response, grpc::ByteBuffer* bytes);

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_REQUEST_BYTES_H_
