#include "server/lease_table.h"

#include <algorithm>
#include <random>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/message_text.h"
#include "glog/logging.h"

namespace gymrpc::server {
namespace {

// 128 bits from the operating system's generator, as a handle: a lease cannot be guessed.
std::string NewLeaseId() {
  std::random_device device;
  std::string id;
  for (int i = 0; i < 4; ++i) absl::StrAppend(&id, absl::Hex(device(), absl::kZeroPad8));
  return id;
}

}  // namespace

LeaseTable::LeaseTable(SessionStore& sessions, size_t max_leases)
    : sessions_(sessions), max_leases_(max_leases) {}

absl::StatusOr<std::string> LeaseTable::Open(const std::string& owner) {
  std::string id = NewLeaseId();
  std::lock_guard lock(mu_);
  if (leases_.size() >= max_leases_) {
    return absl::ResourceExhaustedError(
        absl::StrCat("the server has its maximum of ", max_leases_,
                     " leases open (one per --max_envs environment); end leases you no longer "
                     "use, or make environments without one"));
  }
  leases_.emplace(id, Lease{owner, {}});
  return id;
}

absl::Status LeaseTable::CheckLocked(const std::string& lease_id, const std::string& owner) const {
  const auto it = leases_.find(lease_id);
  if (it == leases_.end()) {
    return absl::NotFoundError(absl::StrCat("no open lease has id '", ShortForMessage(lease_id),
                                            "': the lease ended (its Lease call is over) or was "
                                            "never opened; open a new one"));
  }
  if (it->second.owner != owner) {
    return absl::PermissionDeniedError(
        absl::StrCat("lease ", ShortForMessage(lease_id),
                     " belongs to another client: only the client that opened it (with its "
                     "token) may make environments with it"));
  }
  return absl::OkStatus();
}

absl::Status LeaseTable::Check(const std::string& lease_id, const std::string& owner) const {
  std::lock_guard lock(mu_);
  return CheckLocked(lease_id, owner);
}

absl::Status LeaseTable::Bind(const std::string& lease_id, const std::string& owner,
                              const std::string& handle) {
  std::lock_guard lock(mu_);
  if (absl::Status status = CheckLocked(lease_id, owner); !status.ok()) return status;
  leases_[lease_id].handles.push_back(handle);
  lease_of_handle_[handle] = lease_id;
  return absl::OkStatus();
}

void LeaseTable::Unbind(const std::string& handle) {
  std::lock_guard lock(mu_);
  const auto bound = lease_of_handle_.find(handle);
  if (bound == lease_of_handle_.end()) return;
  if (auto lease = leases_.find(bound->second); lease != leases_.end()) {
    std::vector<std::string>& handles = lease->second.handles;
    handles.erase(std::remove(handles.begin(), handles.end(), handle), handles.end());
  }
  lease_of_handle_.erase(bound);
}

size_t LeaseTable::End(const std::string& lease_id) {
  Lease ended;
  {
    std::lock_guard lock(mu_);
    const auto it = leases_.find(lease_id);
    if (it == leases_.end()) return 0;
    ended = std::move(it->second);
    leases_.erase(it);
    for (const std::string& handle : ended.handles) lease_of_handle_.erase(handle);
  }
  // Outside the lock: Remove waits for a call using the environment to finish.
  size_t closed = 0;
  for (const std::string& handle : ended.handles) {
    // NotFound: its client closed it, or the idle timeout did.
    if (sessions_.Remove(handle, ended.owner).ok()) ++closed;
  }
  if (closed > 0)
    LOG(INFO) << "lease " << lease_id << " ended: closed " << closed << " environments";
  return closed;
}

size_t LeaseTable::size() const {
  std::lock_guard lock(mu_);
  return leases_.size();
}

}  // namespace gymrpc::server
