// BackoffPolicy and Backoff: how long a client waits between attempts to reach a server that
// went away. Exponential backoff with jitter, as gRPC's own connection backoff
// (doc/connection-backoff.md), within a deadline for all the attempts together; RemoteEnv and
// RemoteVectorEnv use it to make their environments again (Reconnect).
#ifndef GYMRPC_CLIENT_CPP_BACKOFF_H_
#define GYMRPC_CLIENT_CPP_BACKOFF_H_

#include <chrono>
#include <cstdint>
#include <random>

#include "absl/status/status.h"

namespace gymrpc::client {

struct BackoffPolicy {
  // The wait after the first failed attempt.
  std::chrono::milliseconds initial_backoff{250};
  // Each wait is this many times the one before (at least 1)...
  double multiplier = 1.6;
  // ...up to this.
  std::chrono::milliseconds max_backoff{5'000};
  // Each wait is drawn uniformly from [1 - jitter, 1 + jitter] times its nominal length, in
  // [0, 1): the clients of a restarted server then do not all come back at the same instant.
  double jitter = 0.2;
  // How long the attempts may take together, from the first; then the client gives up.
  std::chrono::milliseconds deadline{60'000};
};

// InvalidArgument, naming the field and what is allowed, for a policy that cannot be followed.
absl::Status ValidateBackoffPolicy(const BackoffPolicy& policy);

// The waits of one series of attempts: initial_backoff, then multiplied by `multiplier` each
// time up to max_backoff, each with its jitter. The policy must be valid.
class Backoff {
 public:
  explicit Backoff(const BackoffPolicy& policy, uint64_t seed = std::random_device()());

  // The wait before the next attempt; each call moves on to the next wait.
  std::chrono::milliseconds NextDelay();

 private:
  BackoffPolicy policy_;
  double nominal_ms_;
  std::mt19937_64 random_;
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_BACKOFF_H_
