// WriteFileAtomically: a file that is either wholly the old or wholly the new, never half
// written, however the writing process dies: the bytes go to PATH.tmp, which is then renamed
// over PATH (rename replaces a file atomically on POSIX file systems). It guards against the
// process dying, not against the machine losing power (nothing is fsync'ed).
#ifndef GYMRPC_RL_TRAIN_ATOMIC_FILE_H_
#define GYMRPC_RL_TRAIN_ATOMIC_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace gymrpc::train {

// Unavailable, naming the file, when it cannot be written or renamed.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view bytes);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_ATOMIC_FILE_H_
