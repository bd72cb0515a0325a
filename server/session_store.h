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
#include "envs/vector_env.h"
#include "server/metrics.h"

namespace gymrpc::server {

// One live environment, or one vector environment (then `env` is null). Hold `mu` while
// using either.
struct Session {
  Session(std::string id, std::unique_ptr<envs::Env> e)
      : env_id(std::move(id)), env(std::move(e)) {}
  Session(std::string id, std::unique_ptr<envs::VectorEnv> v, bool pack)
      : env_id(std::move(id)), pack_infos(pack), vector_env(std::move(v)) {}

  // The environments it holds, against --max_envs.
  size_t copies() const { return vector_env ? static_cast<size_t>(vector_env->num_envs()) : 1; }

  const std::string env_id;
  // What its environments cost, in bytes (EnvSpec::held_bytes, times the copies), against
  // --max_env_bytes.
  int64_t held_bytes = 0;
  // The identity of the client that made it (authenticator.h); only that client may use it.
  std::string owner;
  // A vector environment's answers carry its copies' infos packed per key
  // (MakeRequest.pack_infos, wire/packed_infos.h).
  const bool pack_infos = false;
  std::mutex mu;
  std::unique_ptr<envs::Env> env;
  std::unique_ptr<envs::VectorEnv> vector_env;
  // Its env_id's and owner's counters, found once when it is stored; null without metrics.
  EnvMetrics* metrics = nullptr;
};

class SessionStore {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    // Live environments at most, a vector environment counting its copies; Add beyond it is
    // refused.
    size_t max_sessions = 1024;
    // The same limit per owner (per client identity); zero: only the total applies. Without
    // authentication every client is the same owner.
    size_t max_sessions_per_owner = 0;
    // The bytes the live environments may cost together (Session::held_bytes), and per owner;
    // zero: no budget of that kind.
    int64_t max_bytes = 0;
    int64_t max_bytes_per_owner = 0;
    // An environment that no call has touched for this long is closed. Zero: never.
    std::chrono::milliseconds idle_timeout{0};
    // The clock that marks use; tests replace it.
    std::function<Clock::time_point()> now = Clock::now;
    // Where live environments, idle reaps and refusals are counted; null: nowhere. Must outlive
    // the store.
    ServerMetrics* metrics = nullptr;
  };

  // Starts the thread that closes idle environments when `options.idle_timeout` is set.
  explicit SessionStore(Options options);
  ~SessionStore();
  SessionStore(const SessionStore&) = delete;
  SessionStore& operator=(const SessionStore&) = delete;

  // Stores `env`, owned by `owner` and costing `held_bytes`, and returns its new handle;
  // ResourceExhausted, naming the limit's flag, when the store would hold more environments
  // or bytes than its limits allow, in total or for the owner. A vector environment's
  // `pack_infos` is Session::pack_infos.
  absl::StatusOr<std::string> Add(std::string env_id, std::unique_ptr<envs::Env> env,
                                  std::string owner = "", int64_t held_bytes = 0);
  absl::StatusOr<std::string> Add(std::string env_id, std::unique_ptr<envs::VectorEnv> env,
                                  std::string owner = "", bool pack_infos = false,
                                  int64_t held_bytes = 0);
  // What Add would say now about `copies` environments costing `held_bytes` for `owner`, so
  // that a Make over a limit is refused before anything is built; a refusal is counted in the
  // metrics as Add's is.
  absl::Status CheckRoom(const std::string& owner, size_t copies, int64_t held_bytes) const;
  // The session of `handle`, marked as used now; NotFound for a handle never made, closed, or
  // closed for being idle (the message says which, as far as the store remembers);
  // PermissionDenied, marking nothing, when `caller` is not its owner.
  absl::StatusOr<std::shared_ptr<Session>> Get(const std::string& handle,
                                               const std::string& caller = "");
  // Closes the environment of `handle` (a call using it at that moment finishes first); the
  // same errors as Get.
  absl::Status Remove(const std::string& handle, const std::string& caller = "");

  // Closes every environment idle for longer than the timeout; returns how many. The reaper
  // thread calls this.
  size_t CloseIdle();

  // Live handles, and the environments behind them (vector copies counted one by one).
  size_t size() const;
  size_t copies() const;
  size_t max_sessions() const { return options_.max_sessions; }
  // What the live environments cost together (Session::held_bytes).
  int64_t held_bytes() const;

 private:
  struct Entry {
    std::shared_ptr<Session> session;
    Clock::time_point last_used;
  };
  // What an owner's live environments hold.
  struct Held {
    size_t copies = 0;
    int64_t bytes = 0;
  };

  std::string NewHandle();
  absl::StatusOr<std::string> AddSession(std::shared_ptr<Session> session);
  // CheckRoom's answer. Needs mu_.
  absl::Status CheckRoomLocked(const std::string& owner, size_t copies, int64_t held_bytes) const;
  // Takes `session` out of the counts. Needs mu_.
  void Uncount(const Session& session);
  // Keeps `handle` among the recently closed ones. Needs mu_.
  void Remember(const std::string& handle, bool idle);
  void ReaperLoop();

  const Options options_;
  mutable std::mutex mu_;
  std::unordered_map<std::string, Entry> sessions_;
  Held held_;  // the sum over sessions_
  std::unordered_map<std::string, Held> held_by_owner_;
  // Recently closed handles (bounded), so a late call gets "closed" rather than "unknown".
  std::deque<std::string> closed_order_;
  std::unordered_map<std::string, bool> closed_;  // handle -> closed for being idle
  bool stopping_ = false;
  std::condition_variable reaper_wakeup_;
  std::thread reaper_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_SESSION_STORE_H_
