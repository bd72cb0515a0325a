// WriteFileAtomically: a file that is either wholly the old or wholly the new, never half
// written, however the writing process dies or the machine loses power. The bytes go to
// PATH.tmp beside it (the same directory, so the same file system), which is flushed to the
// disk (fsync) and then renamed over PATH: rename replaces a file atomically on POSIX file
// systems, and the directory is synced after it so that the new name survives a power cut too.
// Every saved file of the project that is replaced whole (policies, networks, checkpoints, a
// CSV log cut back to a checkpoint, a sweep's files) is written through it.
#ifndef GYMRPC_COMMON_ATOMIC_FILE_H_
#define GYMRPC_COMMON_ATOMIC_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace gymrpc {

// Writes `bytes` to `path` as the header comment says. On an error, PATH is as it was and no
// PATH.tmp is left; the status's code is the OS error's (absl::ErrnoToStatus: NotFound for a
// missing directory, PermissionDenied, ResourceExhausted for a full disk, ...) and its message
// names `path`, the step that failed and the OS error.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view bytes);

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_ATOMIC_FILE_H_
