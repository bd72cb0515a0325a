// The small files that flags name: certificates and keys, read whole, and token files (one
// token per line), read by the server and the client alike.
#ifndef GYMRPC_COMMON_TEXT_FILE_H_
#define GYMRPC_COMMON_TEXT_FILE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc {

// The whole of `path`; NotFound when it cannot be read.
absl::StatusOr<std::string> ReadWholeFile(const std::string& path);

// A token and the line it stands on (from 1).
struct TokenLine {
  int line = 0;
  std::string token;
};

// The tokens of `path`, one per line: blank lines and lines starting with '#' are skipped,
// spaces around a token trimmed. NotFound when the file cannot be read; an empty list when it
// holds no token.
absl::StatusOr<std::vector<TokenLine>> ReadTokenLines(const std::string& path);

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_TEXT_FILE_H_
