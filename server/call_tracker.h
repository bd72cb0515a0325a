// CallTracker: what the server's drain needs to know about calls. gRPC's Shutdown cancels the
// calls that arrive while it runs (clients see CANCELLED, which they cannot tell from their
// own cancellation), so the server drains first: from StartDraining on, new calls are refused
// with UNAVAILABLE while the calls in flight finish, and live Session streams are ended.
#ifndef GYMRPC_SERVER_CALL_TRACKER_H_
#define GYMRPC_SERVER_CALL_TRACKER_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <unordered_set>

namespace gymrpc::server {

class SessionReactor;

class CallTracker {
 public:
  // What a refused call gets once draining has started.
  static grpc::Status Unavailable();

  // Counts a call in; false, counting nothing, once draining has started.
  bool Begin();
  // Counts a call that Begin let in out.
  void End();

  // Refuses new calls from now on and ends the idle Session streams.
  void StartDraining();
  bool draining() const { return draining_; }
  // Waits until no call is in flight or `deadline` passes; true when none is.
  bool WaitForCallsInFlight(std::chrono::system_clock::time_point deadline) const;

  // The live Session streams, for StartDraining.
  void AddSession(SessionReactor* session);
  void RemoveSession(SessionReactor* session);

 private:
  std::atomic<bool> draining_ = false;
  std::atomic<int> calls_in_flight_ = 0;
  std::mutex sessions_mu_;
  std::unordered_set<SessionReactor*> sessions_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_CALL_TRACKER_H_
