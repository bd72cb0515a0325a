#include "wire/parse_message.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/stubs/common.h>
#include <google/protobuf/wire_format_lite.h>

#include <cstdint>
#include <optional>
#include <string>

#include "absl/strings/str_cat.h"

namespace gymrpc::wire {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::FileDescriptor;
using google::protobuf::internal::WireFormatLite;
using google::protobuf::io::CodedInputStream;

// "kwargs", the request's field in which a problem sits.
std::string FieldName(const FieldDescriptor* top) {
  return top != nullptr ? top->name() : std::string("the request");
}

// The problem the walk found, in words after "the request is not a valid gymrpc.v1.X: ".
using Fault = std::optional<std::string>;

// The packed values of a repeated varint field must each be a whole varint.
bool PackedVarintsAreWhole(absl::string_view payload) {
  CodedInputStream in(reinterpret_cast<const uint8_t*>(payload.data()),
                      static_cast<int>(payload.size()));
  uint64_t value = 0;
  while (in.CurrentPosition() < static_cast<int>(payload.size())) {
    if (!in.ReadVarint64(&value)) return false;
  }
  return true;
}

// Walks the bytes of a `type` nested `depth` messages below the request, the way protobuf's
// parser reads them, and says what it refuses first. `top` is the request's field the bytes
// sit in (null for the request itself), `base` their offset in the request. The recursion
// stops at kMaxMessageDepth, so its own depth is bounded.
Fault FindFault(absl::string_view bytes, const Descriptor& type, int depth,
                const FieldDescriptor* top, size_t base) {
  CodedInputStream in(reinterpret_cast<const uint8_t*>(bytes.data()),
                      static_cast<int>(bytes.size()));
  // Unknown groups nest too, and protobuf counts them against the same limit.
  in.SetRecursionLimit(kMaxMessageDepth - depth);
  auto malformed = [&](size_t at, const FieldDescriptor* where) -> Fault {
    return absl::StrCat("malformed bytes at offset ", base + at,
                        where != nullptr ? absl::StrCat(" (in ", where->name(), ")") : "",
                        ": a truncated field, a length past the end, an invalid tag, or "
                        "unknown groups nested deeper than ",
                        kMaxMessageDepth, " levels");
  };
  while (in.CurrentPosition() < static_cast<int>(bytes.size())) {
    const size_t at = static_cast<size_t>(in.CurrentPosition());
    const uint32_t tag = in.ReadTag();
    if (tag == 0) return malformed(at, top);
    const FieldDescriptor* field = type.FindFieldByNumber(WireFormatLite::GetTagFieldNumber(tag));
    const FieldDescriptor* where = top != nullptr ? top : field;
    if (field == nullptr ||
        WireFormatLite::GetTagWireType(tag) != WireFormatLite::WIRETYPE_LENGTH_DELIMITED) {
      // An unknown field, or one of another wire type, which protobuf keeps as unknown.
      if (!WireFormatLite::SkipField(&in, tag)) return malformed(at, where);
      continue;
    }
    uint32_t length = 0;
    const size_t start = static_cast<size_t>(in.CurrentPosition());
    if (!in.ReadVarint32(&length) || length > bytes.size() - start ||
        static_cast<size_t>(in.CurrentPosition()) + length > bytes.size()) {
      return malformed(at, where);
    }
    const absl::string_view payload =
        bytes.substr(static_cast<size_t>(in.CurrentPosition()), length);
    const size_t payload_at = static_cast<size_t>(in.CurrentPosition());
    in.Skip(static_cast<int>(length));
    if (field->type() == FieldDescriptor::TYPE_MESSAGE) {
      if (depth + 1 > kMaxMessageDepth) {
        return absl::StrCat(FieldName(where), " nests messages deeper than ", kMaxMessageDepth,
                            " levels (kwargs, options and infos may nest about 32 levels of "
                            "structs or lists): flatten it");
      }
      if (Fault fault =
              FindFault(payload, *field->message_type(), depth + 1, where, base + payload_at)) {
        return fault;
      }
    } else if (field->type() == FieldDescriptor::TYPE_STRING &&
               field->file()->syntax() == FileDescriptor::SYNTAX_PROTO3) {
      // The check protobuf's parser makes of every proto3 string.
      if (!google::protobuf::internal::IsStructurallyValidUTF8(payload.data(),
                                                               static_cast<int>(length))) {
        return absl::StrCat(FieldName(where), " holds a string that is not valid UTF-8 (",
                            field->full_name(),
                            "); protobuf strings are text: send UTF-8, or numbers for bytes");
      }
    } else if (field->is_packable() &&
               WireFormatLite::WireTypeForFieldType(static_cast<WireFormatLite::FieldType>(
                   field->type())) == WireFormatLite::WIRETYPE_VARINT &&
               !PackedVarintsAreWhole(payload)) {
      return malformed(payload_at, where);
    }
  }
  return std::nullopt;
}

}  // namespace

bool ParseMessageFrom(google::protobuf::io::ZeroCopyInputStream& input,
                      google::protobuf::Message& message) {
  CodedInputStream coded(&input);
  coded.SetRecursionLimit(kMaxMessageDepth);
  return message.ParseFromCodedStream(&coded) && coded.ConsumedEntireMessage();
}

absl::Status DescribeBadBytes(absl::string_view bytes, const google::protobuf::Descriptor& type) {
  const Fault fault = FindFault(bytes, type, /*depth=*/0, /*top=*/nullptr, /*base=*/0);
  return absl::InvalidArgumentError(absl::StrCat(
      "the request is not a valid ", type.full_name(), ": ",
      fault.value_or("its bytes do not parse (the server cannot say which field is at fault)")));
}

absl::Status ParseMessage(absl::string_view bytes, google::protobuf::Message& message) {
  google::protobuf::io::ArrayInputStream input(bytes.data(), static_cast<int>(bytes.size()));
  if (ParseMessageFrom(input, message)) return absl::OkStatus();
  return DescribeBadBytes(bytes, *message.GetDescriptor());
}

}  // namespace gymrpc::wire
