// IoQueue: one of the server's completion queues and what its io thread keeps about the calls
// on it. Everything here is touched by that thread only, so it needs no lock, except the count
// of calls and the stopping flag: a call answered on the SlowCallPool awaits its method's next
// call from that pool's thread.
#ifndef GYMRPC_SERVER_IO_QUEUE_H_
#define GYMRPC_SERVER_IO_QUEUE_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <unordered_set>

#include "server/completion_event.h"

namespace gymrpc::server {

class LeaseCall;
class SessionCall;

class IoQueue {
 public:
  explicit IoQueue(std::unique_ptr<grpc::ServerCompletionQueue> queue) : queue_(std::move(queue)) {}

  grpc::ServerCompletionQueue* queue() const { return queue_.get(); }

  // A call object was made (to await a call of its method, or to serve one), or deleted. The
  // queue is shut down once it is stopping and no call is left: gRPC forbids adding an
  // operation to a queue that is shut down, and every call ends with one (its Finish).
  void CallBegins() { ++live_calls_; }
  void CallEnds() {
    if (--live_calls_ == 0 && stopping_) queue_->Shutdown();
  }
  // The server has shut down: no new call is awaited from now on.
  void Stop() {
    stopping_ = true;
    if (live_calls_ == 0) queue_->Shutdown();
  }
  bool stopping() const { return stopping_; }

  // The live Session streams on this queue, which the drain ends.
  std::unordered_set<SessionCall*>& sessions() { return sessions_; }
  // The live Lease calls on this queue, which the drain ends too.
  std::unordered_set<LeaseCall*>& leases() { return leases_; }

  // Takes the next event off the queue and completes it; false once the queue is shut down and
  // empty.
  bool CompleteNext() {
    void* tag = nullptr;
    bool ok = false;
    if (!queue_->Next(&tag, &ok)) return false;
    static_cast<CompletionEvent*>(tag)->Complete(ok);
    return true;
  }

 private:
  std::unique_ptr<grpc::ServerCompletionQueue> queue_;
  // A call begins only while another call of the queue is live (the one it follows) or before
  // the io thread starts, so the count never drops to zero between a stopping() check and the
  // CallBegins after it.
  std::atomic<int> live_calls_ = 0;
  std::atomic<bool> stopping_ = false;
  std::unordered_set<SessionCall*> sessions_;
  std::unordered_set<LeaseCall*> leases_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_IO_QUEUE_H_
