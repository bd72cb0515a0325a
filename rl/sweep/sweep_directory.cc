#include "rl/sweep/sweep_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "common/atomic_file.h"
#include "common/status_macros.h"
#include "common/text_file.h"

namespace gymrpc::sweep {
namespace {

// OK when `existing` (settings.txt's text) holds `settings`; otherwise the first difference.
absl::Status CompareSettings(const std::string& path, const std::string& existing,
                             const std::vector<std::string>& settings) {
  const std::vector<std::string> lines = absl::StrSplit(existing, '\n', absl::SkipEmpty());
  for (size_t i = 0; i < std::max(lines.size(), settings.size()); ++i) {
    const std::string before = i < lines.size() ? lines[i] : "(nothing)";
    const std::string now = i < settings.size() ? settings[i] : "(nothing)";
    if (before != now) {
      return absl::FailedPreconditionError(absl::StrCat(
          "the sweep in this directory ran with ", before, " (", path, "), this one with ", now,
          ": its runs could not be compared; rerun with that sweep's settings, or give another "
          "--out"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<SweepDirectory>> SweepDirectory::Open(
    const std::string& dir, const std::vector<std::string>& settings) {
  std::error_code error;
  std::filesystem::create_directories(std::filesystem::path(dir) / "runs", error);
  if (error) {
    return absl::UnavailableError(absl::StrCat("cannot create ", dir, ": ", error.message()));
  }
  const std::string lock_path = (std::filesystem::path(dir) / ".lock").string();
  const int fd = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return absl::UnavailableError(
        absl::StrCat("cannot open ", lock_path, ": ", std::strerror(errno)));
  }
  std::unique_ptr<SweepDirectory> directory(new SweepDirectory(dir, fd));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("another gymrpc-sweep is writing ", dir, " (it holds ", lock_path, ")"));
  }
  const std::string settings_path = directory->Path("settings.txt");
  if (absl::StatusOr<std::string> existing = ReadWholeFile(settings_path); existing.ok()) {
    RETURN_IF_ERROR(CompareSettings(settings_path, *existing, settings));
  } else {
    RETURN_IF_ERROR(
        WriteFileAtomically(settings_path, absl::StrCat(absl::StrJoin(settings, "\n"), "\n")));
  }
  return directory;
}

SweepDirectory::~SweepDirectory() { close(lock_fd_); }

std::string SweepDirectory::Path(const std::string& name) const {
  return (std::filesystem::path(dir_) / name).string();
}

std::string SweepDirectory::RunDir(const std::string& name) const {
  return (std::filesystem::path(dir_) / "runs" / name).string();
}

}  // namespace gymrpc::sweep
