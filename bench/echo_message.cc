#include "bench/echo_message.h"

#include <string>

#include "absl/strings/str_cat.h"

namespace gymrpc::bench {

absl::StatusOr<EchoMessage> SizedEchoMessage(size_t bytes, uint32_t reply_bytes) {
  EchoMessage message;
  message.set_reply_bytes(reply_bytes);
  const size_t bare = message.ByteSizeLong();
  // The payload's tag and length take a few bytes of their own: shrink it until it fits.
  for (size_t payload = bytes > bare ? bytes - bare : 0;; --payload) {
    message.set_payload(std::string(payload, 'e'));
    if (message.ByteSizeLong() <= bytes || payload == 0) break;
  }
  if (message.ByteSizeLong() != bytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("no EchoMessage serializes to exactly ", bytes, " bytes"));
  }
  return message;
}

}  // namespace gymrpc::bench
