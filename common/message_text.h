// How what a client sent appears in the messages of the errors it gets back: strings shortened,
// numbers exact. A status message travels in the call's trailing metadata (8 KiB by default at a
// gRPC client) or inside a Session answer, so echoing a 10 KB env_id whole would turn NOT_FOUND
// into the client's own RESOURCE_EXHAUSTED; and a bound reported as "1 is outside [-1, 1]"
// for 1 + 1e-9 names no problem at all.
#ifndef GYMRPC_COMMON_MESSAGE_TEXT_H_
#define GYMRPC_COMMON_MESSAGE_TEXT_H_

#include <cstddef>
#include <string>

#include "absl/strings/string_view.h"

namespace gymrpc {

// The most of a client's string that a message echoes, in bytes.
inline constexpr size_t kMaxEchoedBytes = 64;

// `text` itself when it has at most kMaxEchoedBytes bytes; otherwise its start (cut at a UTF-8
// character boundary, so that the message stays valid UTF-8), "...", and its length:
// "XXXX...XXX... (10000 bytes)". For every client-supplied string in a message: env ids, handles,
// kwarg and option names, string values and the text of structs and lists.
std::string ShortForMessage(absl::string_view text);

// The shortest decimal text that reads back as exactly `x` ("1.000000001", "0.1", "1e+300",
// "nan", "inf"): absl::StrCat keeps 6 significant digits, which can show a value just outside a
// bound as the bound itself.
std::string ExactNumber(double x);

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_MESSAGE_TEXT_H_
