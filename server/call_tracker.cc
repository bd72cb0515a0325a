#include "server/call_tracker.h"

#include <thread>

namespace gymrpc::server {

grpc::Status CallTracker::Unavailable() {
  return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                      "gymrpc-server is shutting down; retry on another server or once it is "
                      "back");
}

bool CallTracker::Begin() {
  // Counted before the draining check, so WaitForCallsInFlight cannot miss a call that passed
  // it.
  ++calls_in_flight_;
  if (draining_) {
    --calls_in_flight_;
    return false;
  }
  return true;
}

void CallTracker::End() { --calls_in_flight_; }

bool CallTracker::StreamOpened() {
  if (++open_streams_ > max_streams_) {
    --open_streams_;
    return false;
  }
  return true;
}

bool CallTracker::WaitForCallsInFlight(std::chrono::system_clock::time_point deadline) const {
  while (calls_in_flight_ > 0 || open_streams_ > 0) {
    if (std::chrono::system_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace gymrpc::server
