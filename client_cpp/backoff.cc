#include "client_cpp/backoff.h"

#include <algorithm>
#include <cmath>

namespace gymrpc::client {

absl::Status ValidateBackoffPolicy(const BackoffPolicy& policy) {
  if (policy.initial_backoff.count() <= 0) {
    return absl::InvalidArgumentError("BackoffPolicy::initial_backoff must be positive");
  }
  if (!(policy.multiplier >= 1.0) || !std::isfinite(policy.multiplier)) {
    return absl::InvalidArgumentError("BackoffPolicy::multiplier must be a number >= 1");
  }
  if (policy.max_backoff < policy.initial_backoff) {
    return absl::InvalidArgumentError(
        "BackoffPolicy::max_backoff must be at least initial_backoff");
  }
  if (!(policy.jitter >= 0.0 && policy.jitter < 1.0)) {
    return absl::InvalidArgumentError("BackoffPolicy::jitter must be in [0, 1)");
  }
  if (policy.deadline.count() < 0) {
    return absl::InvalidArgumentError("BackoffPolicy::deadline must not be negative");
  }
  return absl::OkStatus();
}

Backoff::Backoff(const BackoffPolicy& policy, uint64_t seed)
    : policy_(policy),
      nominal_ms_(static_cast<double>(policy.initial_backoff.count())),
      random_(seed) {}

std::chrono::milliseconds Backoff::NextDelay() {
  const double nominal = nominal_ms_;
  nominal_ms_ =
      std::min(nominal_ms_ * policy_.multiplier, static_cast<double>(policy_.max_backoff.count()));
  std::uniform_real_distribution<double> factor(1.0 - policy_.jitter, 1.0 + policy_.jitter);
  const double jittered = policy_.jitter > 0.0 ? nominal * factor(random_) : nominal;
  return std::chrono::milliseconds(std::llround(jittered));
}

}  // namespace gymrpc::client
