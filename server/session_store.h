// SessionStore: the live environments of the server, each behind an opaque, unguessable
// handle. One lock per environment, so different environments step in parallel on different
// threads, while the map itself is locked only to look a handle up.
#ifndef GYMRPC_SERVER_SESSION_STORE_H_
#define GYMRPC_SERVER_SESSION_STORE_H_

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "absl/status/statusor.h"
#include "envs/env.h"

namespace gymrpc::server {

// One live environment. Hold `mu` while using `env`.
struct Session {
  Session(std::string id, std::unique_ptr<envs::Env> e)
      : env_id(std::move(id)), env(std::move(e)) {}

  const std::string env_id;
  std::mutex mu;
  std::unique_ptr<envs::Env> env;
};

class SessionStore {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    // Live environments at most; Add beyond it is refused.
    size_t max_sessions = 1024;
    // An environment that no call has touched for this long is closed. Zero: never.
    std::chrono::milliseconds idle_timeout{0};
    // The clock that marks use; tests replace it.
    std::function<Clock::time_point()> now = Clock::now;
  };

  // Starts the thread that closes idle environments when `options.idle_timeout` is set.
  explicit SessionStore(Options options);
  ~SessionStore();
  SessionStore(const SessionStore&) = delete;
  SessionStore& operator=(const SessionStore&) = delete;

  // Stores `env` and returns its new handle; ResourceExhausted when the store is full.
  absl::StatusOr<std::string> Add(std::string env_id, std::unique_ptr<envs::Env> env);
  // The session of `handle`, marked as used now; NotFound for a handle never made, closed, or
  // closed for being idle (the message says which, as far as the store remembers).
  absl::StatusOr<std::shared_ptr<Session>> Get(const std::string& handle);
  // Closes the environment of `handle` (a call using it at that moment finishes first).
  absl::Status Remove(const std::string& handle);

  // Closes every environment idle for longer than the timeout; returns how many. The reaper
  // thread calls this.
  size_t CloseIdle();

  size_t size() const;

 private:
  struct Entry {
    std::shared_ptr<Session> session;
    Clock::time_point last_used;
  };

  std::string NewHandle();
  // Keeps `handle` among the recently closed ones. Needs mu_.
  void Remember(const std::string& handle, bool idle);
  void ReaperLoop();

  const Options options_;
  mutable std::mutex mu_;
  std::unordered_map<std::string, Entry> sessions_;
  // Recently closed handles (bounded), so a late call gets "closed" rather than "unknown".
  std::deque<std::string> closed_order_;
  std::unordered_map<std::string, bool> closed_;  // handle -> closed for being idle
  bool stopping_ = false;
  std::condition_variable reaper_wakeup_;
  std::thread reaper_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_SESSION_STORE_H_
