#include "client_cpp/reconnect.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "client_cpp/unary_call.h"
#include "common/status_macros.h"

namespace gymrpc::client {
namespace {

// The server is not there (yet): worth another attempt.
bool ServerAway(const absl::Status& status) {
  return status.code() == absl::StatusCode::kUnavailable ||
         status.code() == absl::StatusCode::kDeadlineExceeded;
}

}  // namespace

absl::StatusOr<v1::MakeResponse> RemakeWhenServerAnswers(grpc::Channel& channel,
                                                         v1::EnvService::Stub& stub,
                                                         const std::string& old_handle,
                                                         const v1::MakeRequest& request,
                                                         std::chrono::milliseconds call_timeout,
                                                         const BackoffPolicy& policy) {
  RETURN_IF_ERROR(ValidateBackoffPolicy(policy));
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline = Clock::now() + policy.deadline;
  Backoff backoff(policy);
  bool old_released = old_handle.empty();
  absl::Status last;
  for (int attempt = 1;; ++attempt) {
    // gRPC waits 1 s after a failed connection before it tries again, growing to 2 min; the
    // policy decides here, so the channel tries again now.
    grpc::experimental::ChannelResetConnectionBackoff(&channel);
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    const std::chrono::milliseconds timeout =
        std::max(std::chrono::milliseconds(1), std::min(call_timeout, left));
    if (!old_released) {
      last = CloseHandle(stub, old_handle, timeout);
      old_released = !ServerAway(last);
    }
    if (old_released) {
      absl::StatusOr<v1::MakeResponse> made = CallMake(stub, request, timeout);
      if (made.ok()) return made;
      last = made.status();
    }
    if (!ServerAway(last)) return last;
    const Clock::time_point now = Clock::now();
    if (now >= deadline) {
      return absl::DeadlineExceededError(absl::StrCat(
          "the server did not answer within ", policy.deadline.count() / 1000.0, " s (", attempt,
          " attempts; the last: ", absl::StatusCodeToString(last.code()), ": ", last.message(),
          "); start it again, or allow a longer wait (BackoffPolicy::deadline; gymrpc-train "
          "--reconnect_seconds)"));
    }
    // The wait watches the channel: a connection attempt completes only while a thread polls
    // for it (a fail-fast call that failed polls no more; gRPC's backup poller looks every 5 s),
    // and a server that is back ends the wait early. The last attempt is at the deadline.
    const Clock::duration wait = std::min<Clock::duration>(backoff.NextDelay(), deadline - now);
    channel.WaitForConnected(std::chrono::system_clock::now() + wait);
  }
}

}  // namespace gymrpc::client
