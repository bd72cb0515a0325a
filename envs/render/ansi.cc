#include "envs/render/ansi.h"

#include "absl/strings/str_cat.h"

namespace gymrpc::envs {

std::string Colorize(absl::string_view text, AnsiColor color, bool bold, bool highlight) {
  const int code = 30 + static_cast<int>(color) + (highlight ? 10 : 0);
  return absl::StrCat("\x1b[", code, bold ? ";1" : "", "m", text, "\x1b[0m");
}

}  // namespace gymrpc::envs
