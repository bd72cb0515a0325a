#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "absl/strings/str_cat.h"

namespace gymrpc {
namespace {

// The OS error `error` of the step `what` (e.g. "creating a.tmp") of writing `path`.
absl::Status WriteError(int error, const std::string& path, absl::string_view what) {
  return absl::ErrnoToStatus(error, absl::StrCat("cannot write ", path, " (", what, ")"));
}

// All of `bytes` to `fd`, through short writes and interrupted ones; 0 or the errno.
int WriteAll(int fd, absl::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t written = write(fd, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    bytes.remove_prefix(static_cast<size_t>(written));
  }
  return 0;
}

int FsyncRetrying(int fd) {
  while (fsync(fd) != 0) {
    if (errno != EINTR) return errno;
  }
  return 0;
}

// Makes a rename inside `directory` durable. Best effort: some file systems refuse to sync a
// directory, and the file itself is whole either way.
void SyncDirectory(const std::string& directory) {
  const int fd = open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  FsyncRetrying(fd);
  close(fd);
}

}  // namespace

absl::Status WriteFileAtomically(const std::string& path, absl::string_view bytes) {
  const std::string temporary = absl::StrCat(path, ".tmp");
  // 0666 before the umask, as std::ofstream and fopen create files.
  const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return WriteError(errno, path, absl::StrCat("creating ", temporary));
  int error = WriteAll(fd, bytes);
  std::string step = absl::StrCat("writing ", temporary);
  if (error == 0) {
    error = FsyncRetrying(fd);
    step = absl::StrCat("syncing ", temporary);
  }
  // close reports a write-back error that fsync did not (as on NFS).
  if (close(fd) != 0 && error == 0) {
    error = errno;
    step = absl::StrCat("closing ", temporary);
  }
  if (error == 0 && std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = errno;
    step = absl::StrCat("renaming ", temporary, " over it");
  }
  if (error != 0) {
    std::remove(temporary.c_str());
    return WriteError(error, path, step);
  }
  const std::string directory = std::filesystem::path(path).parent_path().string();
  SyncDirectory(directory.empty() ? "." : directory);
  return absl::OkStatus();
}

}  // namespace gymrpc
