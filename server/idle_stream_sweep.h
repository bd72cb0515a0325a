// IdleStreamSweep: every quarter of the Session streams' idle timeout, ends the streams of one
// io thread that have waited longer than the timeout for a request (SessionCall::EndIfIdleSince),
// so a stream ends between 1x and 1.25x the timeout after its last request, never sooner. One
// alarm per io thread rather than one per stream: a step's path then only reads the clock.
// Runs on its io thread; its pending alarm counts as a call of the queue, so the queue does not
// shut down under it.
#ifndef GYMRPC_SERVER_IDLE_STREAM_SWEEP_H_
#define GYMRPC_SERVER_IDLE_STREAM_SWEEP_H_

#include <grpcpp/alarm.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "server/completion_event.h"
#include "server/io_queue.h"
#include "server/session_call.h"

namespace gymrpc::server {

class IdleStreamSweep final : public CompletionEvent {
 public:
  // Sweeps nothing with a zero `timeout`.
  IdleStreamSweep(IoQueue& io, std::chrono::milliseconds timeout) : io_(io), timeout_(timeout) {}

  // Sets the first alarm; on the io thread, before it completes events.
  void Start() {
    if (timeout_.count() > 0) Arm();
  }
  // Cancels the pending alarm, once the queue is stopping.
  void Stop() {
    if (alarm_ != nullptr) alarm_->Cancel();
  }

  void Complete(bool ok) override {
    if (ok && !io_.stopping()) {
      // Over a copy, since a stream that ends may leave the set.
      const std::vector<SessionCall*> sessions(io_.sessions().begin(), io_.sessions().end());
      const SessionCall::Clock::time_point now = SessionCall::Clock::now();
      for (SessionCall* session : sessions) session->EndIfIdleSince(now);
      Arm();
    }
    io_.CallEnds();
  }

 private:
  void Arm() {
    const auto period =
        std::max<std::chrono::milliseconds>(timeout_ / 4, std::chrono::milliseconds(10));
    io_.CallBegins();
    // A fresh alarm each time: this one has fired.
    alarm_ = std::make_unique<grpc::Alarm>();
    alarm_->Set(io_.queue(), std::chrono::system_clock::now() + period, tag());
  }

  IoQueue& io_;
  const std::chrono::milliseconds timeout_;
  std::unique_ptr<grpc::Alarm> alarm_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_IDLE_STREAM_SWEEP_H_
