// A request's bytes into its message, with the reason when they are not one. The server parses
// requests itself rather than through gRPC, which answers any bytes it cannot parse with
// INTERNAL "Unable to parse request": malformed bytes, messages nested deeper than protobuf's
// limit and strings that are not UTF-8 are the client's mistakes, so they get INVALID_ARGUMENT
// and a message saying which. Valid bytes take the path gRPC's own deserializer takes, at the
// same cost; only bytes that fail are read again, to find out why.
#ifndef GYMRPC_WIRE_PARSE_MESSAGE_H_
#define GYMRPC_WIRE_PARSE_MESSAGE_H_

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/zero_copy_stream.h>
#include <google/protobuf/message.h>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace gymrpc::wire {

// How deep messages may nest below the request, protobuf's default recursion limit: a level of
// google.protobuf.Struct takes three (Struct, its map entry, Value) and of ListValue two, so
// kwargs and options may nest about 32 levels of structs.
inline constexpr int kMaxMessageDepth = 100;

// Parses all of `input` into `message` (cleared first); false when the bytes are not a valid
// encoding of it, nest deeper than kMaxMessageDepth or hold a string that is not UTF-8.
bool ParseMessageFrom(google::protobuf::io::ZeroCopyInputStream& input,
                      google::protobuf::Message& message);

// Why `bytes`, which ParseMessageFrom refused, are not a `type`: InvalidArgument naming the
// field at fault and the problem (malformed bytes at an offset, nesting deeper than the
// limit, a string that is not UTF-8), or saying only that they are not one when no single
// field is.
absl::Status DescribeBadBytes(absl::string_view bytes, const google::protobuf::Descriptor& type);

// Both at once: OK with `message` parsed, or DescribeBadBytes' error.
absl::Status ParseMessage(absl::string_view bytes, google::protobuf::Message& message);

}  // namespace gymrpc::wire

#endif  // GYMRPC_WIRE_PARSE_MESSAGE_H_
