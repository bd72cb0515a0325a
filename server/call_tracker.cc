#include "server/call_tracker.h"

#include <thread>

#include "absl/strings/str_cat.h"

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

grpc::Status CallTracker::StreamOpened(const std::string& client) {
  if (++open_streams_ > max_streams_) {
    --open_streams_;
    if (metrics_ != nullptr) metrics_->Refused(Refusal::kMaxStreams, client);
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        absl::StrCat("the server has its maximum of ", max_streams_,
                                     " Session streams open (--max_streams); end streams you no "
                                     "longer use, or use unary calls"));
  }
  std::lock_guard lock(clients_mu_);
  int& mine = streams_by_client_[client];
  if (max_streams_per_client_ > 0 && mine >= max_streams_per_client_) {
    --open_streams_;
    if (metrics_ != nullptr) metrics_->Refused(Refusal::kMaxStreamsPerClient, client);
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        absl::StrCat("this client has its maximum of ", max_streams_per_client_,
                                     " Session streams open (--max_streams_per_client); end "
                                     "streams you no longer use, or use unary calls"));
  }
  ++mine;
  return grpc::Status::OK;
}

void CallTracker::StreamClosed(const std::string& client) {
  {
    std::lock_guard lock(clients_mu_);
    auto mine = streams_by_client_.find(client);
    if (--mine->second == 0) streams_by_client_.erase(mine);
  }
  --open_streams_;
}

bool CallTracker::WaitForCallsInFlight(std::chrono::system_clock::time_point deadline) const {
  while (calls_in_flight_ > 0 || open_streams_ > 0) {
    if (std::chrono::system_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace gymrpc::server
