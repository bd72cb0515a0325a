#include "rl/agents/action_noise.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace gymrpc::agents {

ActionNoiseConfig ReadActionNoiseConfig(Hyperparameters& h) {
  ActionNoiseConfig c;
  c.kind = h.Choice("noise", "gaussian", {"gaussian", "ou"}) == "ou" ? NoiseKind::kOrnsteinUhlenbeck
                                                                     : NoiseKind::kGaussian;
  c.sigma = h.Double("noise_sigma", c.sigma, 0.0);
  if (c.kind == NoiseKind::kOrnsteinUhlenbeck) {
    c.theta = h.Double("noise_theta", c.theta, 0.0);
    c.dt = h.Double("noise_dt", c.dt, 0.0);
  }
  const ScheduleConfig& s = c.scale;
  c.scale = ReadScheduleConfig(h, "noise_scale",
                               {.initial = s.initial,
                                .floor = s.floor,
                                .kind = s.kind,
                                .decay = s.decay,
                                .decay_duration = s.decay_duration,
                                .min_value = 0.0},
                               "steps");
  return c;
}

absl::StatusOr<ActionNoise> ActionNoise::Make(const ActionNoiseConfig& config, int size) {
  if (size < 1) return absl::InvalidArgumentError("action noise: size must be >= 1");
  if (!(config.sigma >= 0.0) || !std::isfinite(config.sigma)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--noise_sigma=", config.sigma, ": expected a number >= 0"));
  }
  if (!(config.theta >= 0.0) || !(config.dt > 0.0) || !(config.theta * config.dt <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--noise_theta=", config.theta, " --noise_dt=", config.dt,
                     ": expected theta >= 0, dt > 0 and theta * dt <= 1"));
  }
  ASSIGN_OR_RETURN(Schedule scale, Schedule::Make(config.scale));
  return ActionNoise(config, std::move(scale), size);
}

void ActionNoise::Sample(int64_t t, Rng& rng, float* out) {
  const double scale = Scale(t);
  if (config_.kind == NoiseKind::kGaussian) {
    for (size_t i = 0; i < state_.size(); ++i) {
      out[i] = static_cast<float>(scale * config_.sigma * rng.Normal());
    }
    return;
  }
  const double sqrt_dt = std::sqrt(config_.dt);
  for (size_t i = 0; i < state_.size(); ++i) {
    double& x = state_[i];
    x += -config_.theta * x * config_.dt + config_.sigma * sqrt_dt * rng.Normal();
    out[i] = static_cast<float>(scale * x);
  }
}

void ActionNoise::Reset() { std::fill(state_.begin(), state_.end(), 0.0); }

}  // namespace gymrpc::agents
