#include "server/session_store.h"

#include <algorithm>
#include <random>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "common/status_macros.h"
#include "glog/logging.h"

namespace gymrpc::server {
namespace {

// How many closed handles the store remembers for its error messages.
constexpr size_t kRememberedClosedHandles = 4096;

// Echo at most this much of a client's handle in a message.
std::string Shorten(const std::string& handle) {
  constexpr size_t kMax = 64;
  return handle.size() <= kMax ? handle : absl::StrCat(handle.substr(0, kMax), "...");
}

absl::Status NotTheOwner(const std::string& handle) {
  return absl::PermissionDeniedError(
      absl::StrCat("environment ", Shorten(handle),
                   " belongs to another client: only the client that made it (with its token) "
                   "may use it"));
}

}  // namespace

SessionStore::SessionStore(Options options) : options_(options) {
  if (options_.idle_timeout.count() > 0) reaper_ = std::thread([this] { ReaperLoop(); });
}

SessionStore::~SessionStore() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  reaper_wakeup_.notify_all();
  if (reaper_.joinable()) reaper_.join();
}

std::string SessionStore::NewHandle() {
  // 128 bits from the operating system's generator: a handle cannot be guessed from others.
  std::random_device device;
  std::string handle;
  for (int i = 0; i < 4; ++i) absl::StrAppend(&handle, absl::Hex(device(), absl::kZeroPad8));
  return handle;
}

absl::StatusOr<std::string> SessionStore::Add(std::string env_id, std::unique_ptr<envs::Env> env,
                                              std::string owner) {
  auto session = std::make_shared<Session>(std::move(env_id), std::move(env));
  session->owner = std::move(owner);
  return AddSession(std::move(session));
}

absl::StatusOr<std::string> SessionStore::Add(std::string env_id,
                                              std::unique_ptr<envs::VectorEnv> env,
                                              std::string owner, bool pack_infos) {
  auto session = std::make_shared<Session>(std::move(env_id), std::move(env), pack_infos);
  session->owner = std::move(owner);
  return AddSession(std::move(session));
}

absl::StatusOr<std::string> SessionStore::AddSession(std::shared_ptr<Session> session) {
  std::string handle = NewHandle();
  ServerMetrics* const metrics = options_.metrics;
  // Found outside the store's lock: the metrics have a lock of their own.
  if (metrics != nullptr) session->metrics = metrics->ForEnv(session->env_id, session->owner);
  std::lock_guard lock(mu_);
  const size_t wanted = session->copies();
  if (copies_ + wanted > options_.max_sessions) {
    if (metrics != nullptr) metrics->Refused(Refusal::kMaxEnvs, session->owner);
    return absl::ResourceExhaustedError(absl::StrCat(
        "the server would exceed its maximum of ", options_.max_sessions,
        " live environments (--max_envs; a vector environment counts its copies): it holds ",
        copies_, " and this Make asks for ", wanted, "; Close environments you no longer use"));
  }
  const auto owned = copies_by_owner_.find(session->owner);
  const size_t held = owned == copies_by_owner_.end() ? 0 : owned->second;
  if (options_.max_sessions_per_owner > 0 && held + wanted > options_.max_sessions_per_owner) {
    if (metrics != nullptr) metrics->Refused(Refusal::kMaxEnvsPerClient, session->owner);
    return absl::ResourceExhaustedError(
        absl::StrCat("this client would exceed its maximum of ", options_.max_sessions_per_owner,
                     " live environments (--max_envs_per_client): it holds ", held,
                     " and this Make asks for ", wanted, "; Close environments you no longer use"));
  }
  copies_by_owner_[session->owner] = held + wanted;
  copies_ += wanted;
  if (session->metrics != nullptr)
    session->metrics->environments.Increment(static_cast<double>(wanted));
  sessions_.emplace(handle, Entry{std::move(session), options_.now()});
  return handle;
}

void SessionStore::Uncount(const Session& session) {
  copies_ -= session.copies();
  auto owned = copies_by_owner_.find(session.owner);
  owned->second -= session.copies();
  if (owned->second == 0) copies_by_owner_.erase(owned);
  if (session.metrics != nullptr)
    session.metrics->environments.Decrement(static_cast<double>(session.copies()));
}

absl::StatusOr<std::shared_ptr<Session>> SessionStore::Get(const std::string& handle,
                                                           const std::string& caller) {
  if (handle.empty()) {
    return absl::InvalidArgumentError("handle is empty: pass the handle that Make returned");
  }
  std::lock_guard lock(mu_);
  if (auto it = sessions_.find(handle); it != sessions_.end()) {
    if (it->second.session->owner != caller) return NotTheOwner(handle);
    it->second.last_used = options_.now();
    return it->second.session;
  }
  if (auto it = closed_.find(handle); it != closed_.end()) {
    return absl::NotFoundError(
        it->second ? absl::StrCat("environment ", Shorten(handle), " was closed after ",
                                  absl::FormatDuration(absl::FromChrono(options_.idle_timeout)),
                                  " without a call (--idle_timeout_seconds); Make a new one")
                   : absl::StrCat("environment ", Shorten(handle), " is closed"));
  }
  return absl::NotFoundError(absl::StrCat("no environment has handle '", Shorten(handle),
                                          "': use a handle that Make returned"));
}

absl::Status SessionStore::Remove(const std::string& handle, const std::string& caller) {
  std::shared_ptr<Session> removed;  // Destroyed outside the lock, after a call using it ends.
  {
    std::lock_guard lock(mu_);
    auto it = sessions_.find(handle);
    if (it == sessions_.end()) {
      if (closed_.contains(handle)) {
        return absl::NotFoundError(
            absl::StrCat("environment ", Shorten(handle), " is already closed"));
      }
      return absl::NotFoundError(absl::StrCat("no environment has handle '", Shorten(handle),
                                              "': use a handle that Make returned"));
    }
    if (it->second.session->owner != caller) return NotTheOwner(handle);
    removed = std::move(it->second.session);
    Uncount(*removed);
    sessions_.erase(it);
    Remember(handle, /*idle=*/false);
  }
  // Wait for a call in progress on it to finish before the environment is destroyed.
  std::lock_guard in_use(removed->mu);
  return absl::OkStatus();
}

void SessionStore::Remember(const std::string& handle, bool idle) {
  closed_[handle] = idle;
  closed_order_.push_back(handle);
  if (closed_order_.size() > kRememberedClosedHandles) {
    closed_.erase(closed_order_.front());
    closed_order_.pop_front();
  }
}

size_t SessionStore::CloseIdle() {
  const Clock::time_point now = options_.now();
  std::vector<std::shared_ptr<Session>> idle;
  {
    std::lock_guard lock(mu_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      if (now - it->second.last_used > options_.idle_timeout) {
        LOG(INFO) << "closing idle environment " << it->second.session->env_id << " " << it->first;
        Uncount(*it->second.session);
        idle.push_back(std::move(it->second.session));
        Remember(it->first, /*idle=*/true);
        it = sessions_.erase(it);
      } else {
        ++it;
      }
    }
  }
  if (options_.metrics != nullptr && !idle.empty()) options_.metrics->IdleReaped(idle.size());
  return idle.size();
}

size_t SessionStore::size() const {
  std::lock_guard lock(mu_);
  return sessions_.size();
}

size_t SessionStore::copies() const {
  std::lock_guard lock(mu_);
  return copies_;
}

void SessionStore::ReaperLoop() {
  // Checking four times per timeout closes an idle environment at most 25% late.
  const auto period =
      std::max<std::chrono::milliseconds>(options_.idle_timeout / 4, std::chrono::milliseconds(10));
  std::unique_lock lock(mu_);
  while (!reaper_wakeup_.wait_for(lock, period, [this] { return stopping_; })) {
    lock.unlock();
    CloseIdle();
    lock.lock();
  }
}

}  // namespace gymrpc::server
