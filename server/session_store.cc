#include "server/session_store.h"

#include <algorithm>
#include <random>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/time.h"
#include "common/message_text.h"
#include "common/status_macros.h"
#include "glog/logging.h"

namespace gymrpc::server {
namespace {

// How many closed handles the store remembers for its error messages.
constexpr size_t kRememberedClosedHandles = 4096;

// "6.6 MiB", "512 KiB", "300 bytes": a budget and what holds it, for a person to compare.
std::string ByteText(int64_t bytes) {
  if (bytes >= (int64_t{1} << 30)) return absl::StrFormat("%.3g GiB", bytes / 1073741824.0);
  if (bytes >= (int64_t{1} << 20)) return absl::StrFormat("%.3g MiB", bytes / 1048576.0);
  if (bytes >= (int64_t{1} << 10)) return absl::StrFormat("%.3g KiB", bytes / 1024.0);
  return absl::StrCat(bytes, " bytes");
}

absl::Status NotTheOwner(const std::string& handle) {
  return absl::PermissionDeniedError(
      absl::StrCat("environment ", ShortForMessage(handle),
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
                                              std::string owner, int64_t held_bytes) {
  auto session = std::make_shared<Session>(std::move(env_id), std::move(env));
  session->owner = std::move(owner);
  session->held_bytes = held_bytes;
  return AddSession(std::move(session));
}

absl::StatusOr<std::string> SessionStore::Add(std::string env_id,
                                              std::unique_ptr<envs::VectorEnv> env,
                                              std::string owner, bool pack_infos,
                                              int64_t held_bytes) {
  auto session = std::make_shared<Session>(std::move(env_id), std::move(env), pack_infos);
  session->owner = std::move(owner);
  session->held_bytes = held_bytes;
  return AddSession(std::move(session));
}

absl::Status SessionStore::CheckRoom(const std::string& owner, size_t copies,
                                     int64_t held_bytes) const {
  std::lock_guard lock(mu_);
  return CheckRoomLocked(owner, copies, held_bytes);
}

absl::Status SessionStore::CheckRoomLocked(const std::string& owner, size_t copies,
                                           int64_t held_bytes) const {
  ServerMetrics* const metrics = options_.metrics;
  if (held_.copies + copies > options_.max_sessions) {
    if (metrics != nullptr) metrics->Refused(Refusal::kMaxEnvs, owner);
    return absl::ResourceExhaustedError(absl::StrCat(
        "the server would exceed its maximum of ", options_.max_sessions,
        " live environments (--max_envs; a vector environment counts its copies): it holds ",
        held_.copies, " and this Make asks for ", copies,
        "; Close environments you no longer use"));
  }
  const auto owned = held_by_owner_.find(owner);
  const Held mine = owned == held_by_owner_.end() ? Held{} : owned->second;
  if (options_.max_sessions_per_owner > 0 &&
      mine.copies + copies > options_.max_sessions_per_owner) {
    if (metrics != nullptr) metrics->Refused(Refusal::kMaxEnvsPerClient, owner);
    return absl::ResourceExhaustedError(
        absl::StrCat("this client would exceed its maximum of ", options_.max_sessions_per_owner,
                     " live environments (--max_envs_per_client): it holds ", mine.copies,
                     " and this Make asks for ", copies, "; Close environments you no longer use"));
  }
  if (options_.max_bytes > 0 && held_.bytes + held_bytes > options_.max_bytes) {
    if (metrics != nullptr) metrics->Refused(Refusal::kMaxEnvBytes, owner);
    return absl::ResourceExhaustedError(absl::StrCat(
        "the server's environments would exceed their budget of ", ByteText(options_.max_bytes),
        " (--max_env_bytes): they hold ", ByteText(held_.bytes), " and this Make asks for ",
        ByteText(held_bytes),
        " (what its environments cost: cells, copies, transition model); Close environments "
        "you no longer use, or make smaller ones"));
  }
  if (options_.max_bytes_per_owner > 0 && mine.bytes + held_bytes > options_.max_bytes_per_owner) {
    if (metrics != nullptr) metrics->Refused(Refusal::kMaxEnvBytesPerClient, owner);
    return absl::ResourceExhaustedError(absl::StrCat(
        "this client's environments would exceed their budget of ",
        ByteText(options_.max_bytes_per_owner), " (--max_env_bytes_per_client): they hold ",
        ByteText(mine.bytes), " and this Make asks for ", ByteText(held_bytes),
        " (what its environments cost: cells, copies, transition model); Close environments "
        "you no longer use, or make smaller ones"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> SessionStore::AddSession(std::shared_ptr<Session> session) {
  std::string handle = NewHandle();
  ServerMetrics* const metrics = options_.metrics;
  // Found outside the store's lock: the metrics have a lock of their own.
  if (metrics != nullptr) session->metrics = metrics->ForEnv(session->env_id, session->owner);
  std::lock_guard lock(mu_);
  const size_t copies = session->copies();
  RETURN_IF_ERROR(CheckRoomLocked(session->owner, copies, session->held_bytes));
  Held& mine = held_by_owner_[session->owner];
  mine.copies += copies;
  mine.bytes += session->held_bytes;
  held_.copies += copies;
  held_.bytes += session->held_bytes;
  if (session->metrics != nullptr) {
    session->metrics->environments.Increment(static_cast<double>(copies));
  }
  sessions_.emplace(handle, Entry{std::move(session), options_.now()});
  return handle;
}

void SessionStore::Uncount(const Session& session) {
  held_.copies -= session.copies();
  held_.bytes -= session.held_bytes;
  auto owned = held_by_owner_.find(session.owner);
  owned->second.copies -= session.copies();
  owned->second.bytes -= session.held_bytes;
  if (owned->second.copies == 0) held_by_owner_.erase(owned);
  if (session.metrics != nullptr) {
    session.metrics->environments.Decrement(static_cast<double>(session.copies()));
  }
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
        it->second ? absl::StrCat("environment ", ShortForMessage(handle), " was closed after ",
                                  absl::FormatDuration(absl::FromChrono(options_.idle_timeout)),
                                  " without a call (--idle_timeout_seconds); Make a new one")
                   : absl::StrCat("environment ", ShortForMessage(handle), " is closed"));
  }
  return absl::NotFoundError(absl::StrCat("no environment has handle '", ShortForMessage(handle),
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
            absl::StrCat("environment ", ShortForMessage(handle), " is already closed"));
      }
      return absl::NotFoundError(absl::StrCat("no environment has handle '",
                                              ShortForMessage(handle),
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
  return held_.copies;
}

int64_t SessionStore::held_bytes() const {
  std::lock_guard lock(mu_);
  return held_.bytes;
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
