// CallTracker: what the server's drain needs to know about calls. gRPC's Shutdown cancels the
// calls that arrive while it runs (clients see CANCELLED, which they cannot tell from their
// own cancellation), so the server drains first: from StartDraining on, new calls are refused
// with UNAVAILABLE while the calls in flight finish (EnvServer ends the idle Session streams).
#ifndef GYMRPC_SERVER_CALL_TRACKER_H_
#define GYMRPC_SERVER_CALL_TRACKER_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>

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
  // At most `max_streams` Session streams open at once.
  explicit CallTracker(int max_streams = 1024) : max_streams_(max_streams) {}

  // Counts a Session stream in; false, counting nothing, when max_streams are open. Streams
  // count as in flight: from the drain on, each one ends within its current request.
  bool StreamOpened();
  // Counts a stream that StreamOpened let in out (its final status sent).
  void StreamClosed() { --open_streams_; }
  int max_streams() const { return max_streams_; }

  // Waits until no call is in flight and no stream is open, or `deadline` passes; true when
  // none is.
  bool WaitForCallsInFlight(std::chrono::system_clock::time_point deadline) const;

 private:
  std::atomic<bool> draining_ = false;
  std::atomic<int> calls_in_flight_ = 0;
  std::atomic<int> open_streams_ = 0;
  const int max_streams_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_CALL_TRACKER_H_
