// LeaseTable: the open leases (EnvService.Lease) and the environments made with each, so that
// the environments of a client that went away are closed when its Lease call ends, not after the
// idle timeout. A lease is an opaque, unguessable id that belongs to the client identity that
// opened it, as a handle does.
#ifndef GYMRPC_SERVER_LEASE_TABLE_H_
#define GYMRPC_SERVER_LEASE_TABLE_H_

#include <cstddef>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/session_store.h"

namespace gymrpc::server {

class LeaseTable {
 public:
  // `sessions` (which closes the leased environments) must outlive the table. At most
  // `max_leases` are open at once: a lease is worth holding only with environments in it, and
  // the server holds at most --max_envs of those.
  LeaseTable(SessionStore& sessions, size_t max_leases);

  // A new lease of `owner`; ResourceExhausted when max_leases are open.
  absl::StatusOr<std::string> Open(const std::string& owner);
  // OK when `lease_id` is open and `owner`'s: NotFound for an unknown or ended lease,
  // PermissionDenied for another owner's.
  absl::Status Check(const std::string& lease_id, const std::string& owner) const;
  // Adds the environment of `handle` to the lease, after Check's checks (the same errors; then
  // nothing is added).
  absl::Status Bind(const std::string& lease_id, const std::string& owner,
                    const std::string& handle);
  // Takes `handle` out of its lease, if any (its environment was closed by its client).
  void Unbind(const std::string& handle);
  // Ends the lease: closes every environment bound to it that is still open, and returns how
  // many. An unknown lease ends nothing.
  size_t End(const std::string& lease_id);

  size_t size() const;

 private:
  struct Lease {
    std::string owner;
    std::vector<std::string> handles;
  };

  // Needs mu_.
  absl::Status CheckLocked(const std::string& lease_id, const std::string& owner) const;

  SessionStore& sessions_;
  const size_t max_leases_;
  mutable std::mutex mu_;
  std::unordered_map<std::string, Lease> leases_;
  std::unordered_map<std::string, std::string> lease_of_handle_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_LEASE_TABLE_H_
