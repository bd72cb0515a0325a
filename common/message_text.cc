#include "common/message_text.h"

#include <charconv>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace gymrpc {
namespace {

// A byte that continues a UTF-8 character (10xxxxxx) rather than starting one.
bool IsContinuationByte(char byte) { return (static_cast<unsigned char>(byte) & 0xC0) == 0x80; }

}  // namespace

std::string ShortForMessage(absl::string_view text) {
  if (text.size() <= kMaxEchoedBytes) return std::string(text);
  size_t cut = kMaxEchoedBytes;
  while (cut > 0 && IsContinuationByte(text[cut])) --cut;
  return absl::StrCat(text.substr(0, cut), "... (", text.size(), " bytes)");
}

std::string ExactNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}

}  // namespace gymrpc
