// CallTracker: what the server's drain needs to know about calls, and the open Session streams
// against their limits. gRPC's Shutdown cancels the calls that arrive while it runs (clients
// see CANCELLED, which they cannot tell from their own cancellation), so the server drains
// first: from StartDraining on, new calls are refused with UNAVAILABLE while the calls in
// flight finish (EnvServer ends the idle Session streams).
#ifndef GYMRPC_SERVER_CALL_TRACKER_H_
#define GYMRPC_SERVER_CALL_TRACKER_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <unordered_map>

#include "server/metrics.h"

namespace gymrpc::server {

class CallTracker {
 public:
  // What a refused call gets once draining has started.
  static grpc::Status Unavailable();

  // Counts a call in; false, counting nothing, once draining has started.
  bool Begin();
  // Counts a call that Begin let in out.
  void End();

  // Refuses new calls from now on.
  void StartDraining() { draining_ = true; }
  bool draining() const { return draining_; }
  // At most `max_streams` Session streams open at once, and `max_streams_per_client` of one
  // client identity (zero: only the total applies); refusals are counted in `metrics` (null:
  // nowhere), which must outlive the tracker.
  explicit CallTracker(int max_streams = 1024, int max_streams_per_client = 0,
                       ServerMetrics* metrics = nullptr)
      : max_streams_(max_streams),
        max_streams_per_client_(max_streams_per_client),
        metrics_(metrics) {}

  // Counts a Session stream of `client` in; RESOURCE_EXHAUSTED naming the flag, counting the
  // refusal by that flag and nothing else, when max_streams are open, or max_streams_per_client
  // of the client's. Streams count as in flight: from the drain on, each one ends within its
  // current request.
  grpc::Status StreamOpened(const std::string& client);
  // Counts a stream that StreamOpened let in out (its final status sent).
  void StreamClosed(const std::string& client);

  // Waits until no call is in flight and no stream is open, or `deadline` passes; true when
  // none is.
  bool WaitForCallsInFlight(std::chrono::system_clock::time_point deadline) const;

 private:
  std::atomic<bool> draining_ = false;
  std::atomic<int> calls_in_flight_ = 0;
  std::atomic<int> open_streams_ = 0;
  const int max_streams_;
  const int max_streams_per_client_;
  ServerMetrics* const metrics_;
  std::mutex clients_mu_;
  std::unordered_map<std::string, int> streams_by_client_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_CALL_TRACKER_H_
