// SweepDirectory: the --out directory of a sweep. One gymrpc-sweep at a time holds it (an flock
// on DIR/.lock, which the kernel releases however the process ends), and DIR/settings.txt says
// what all its runs share (environment, agent, fixed hyperparameters, budget, ...: one
// "name=value" line each), so that resuming with other settings, which would mix runs that
// cannot be compared, is refused instead.
#ifndef GYMRPC_RL_SWEEP_SWEEP_DIRECTORY_H_
#define GYMRPC_RL_SWEEP_SWEEP_DIRECTORY_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::sweep {

class SweepDirectory {
 public:
  // Creates `dir` (and dir/runs) if needed and locks it; writes `settings` to settings.txt, or
  // checks that the file already there holds the same lines. FailedPrecondition when another
  // process holds the directory or its settings differ (naming the first difference);
  // Unavailable when it or its lock file cannot be created; WriteFileAtomically's errors when
  // settings.txt cannot be written.
  static absl::StatusOr<std::unique_ptr<SweepDirectory>> Open(
      const std::string& dir, const std::vector<std::string>& settings);
  ~SweepDirectory();
  SweepDirectory(const SweepDirectory&) = delete;
  SweepDirectory& operator=(const SweepDirectory&) = delete;

  const std::string& dir() const { return dir_; }
  // `name` in the directory.
  std::string Path(const std::string& name) const;
  // The directory of run `name` (under runs/).
  std::string RunDir(const std::string& name) const;

 private:
  SweepDirectory(std::string dir, int lock_fd) : dir_(std::move(dir)), lock_fd_(lock_fd) {}

  std::string dir_;
  int lock_fd_;
};

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_SWEEP_DIRECTORY_H_
