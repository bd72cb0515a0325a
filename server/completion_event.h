// CompletionEvent: what a tag on the server's completion queues points to. The io thread that
// takes an event off its queue calls Complete with the operation's `ok`, so every call is
// driven by one thread, the one that polls its queue, with no hand-over between threads.
#ifndef GYMRPC_SERVER_COMPLETION_EVENT_H_
#define GYMRPC_SERVER_COMPLETION_EVENT_H_

#include <functional>
#include <utility>

namespace gymrpc::server {

class CompletionEvent {
 public:
  virtual ~CompletionEvent() = default;
  virtual void Complete(bool ok) = 0;

  // The tag to give gRPC for this event.
  void* tag() { return this; }
};

// An event that calls a member function of its owner: a call with several operations in
// flight needs one tag per operation.
template <typename Owner>
class MemberEvent final : public CompletionEvent {
 public:
  MemberEvent(Owner* owner, void (Owner::*on_complete)(bool ok))
      : owner_(owner), on_complete_(on_complete) {}
  void Complete(bool ok) override { (owner_->*on_complete_)(ok); }

 private:
  Owner* owner_;
  void (Owner::*on_complete_)(bool ok);
};

// An event that runs a function: what an alarm on a queue makes its io thread do.
class FunctionEvent final : public CompletionEvent {
 public:
  explicit FunctionEvent(std::function<void()> run) : run_(std::move(run)) {}
  void Complete(bool) override { run_(); }

 private:
  std::function<void()> run_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_COMPLETION_EVENT_H_
