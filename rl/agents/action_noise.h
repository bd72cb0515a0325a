// ActionNoise: the exploration of the deterministic continuous-action agents (DDPG, TD3), added
// to the actor's action in the [-1, 1] scaled action space, times a scale that decays by a
// Schedule over steps.
//
//   gaussian  n_t = sigma * N(0, 1), independent each step (Stable-Baselines3's
//             NormalActionNoise, the zoo's choice for DDPG and TD3)
//   ou        Ornstein-Uhlenbeck, as SB3's OrnsteinUhlenbeckActionNoise (mu = 0):
//             x_t = x_{t-1} - theta * x_{t-1} * dt + sigma * sqrt(dt) * N(0, 1), n_t = x_t;
//             temporally correlated, reverting to 0 at rate theta (the DDPG paper's noise).
//             E[x_t | x_0] = x_0 (1 - theta dt)^t; the stationary variance is
//             sigma^2 dt / (1 - (1 - theta dt)^2) ~ sigma^2 / (2 theta).
//   what the agent adds: scale(t) * n_t.
//
// Hyperparameters:
//   noise                      gaussian   gaussian or ou
//   noise_sigma                0.1        in units of half the action range
//   noise_theta                0.15       ou only
//   noise_dt                   0.01       ou only
//   noise_scale                1.0        the scale's initial value, schedule.h names:
//   noise_scale_min            0          its floor
//   noise_scale_schedule       constant   (constant, linear, exponential, polynomial)
//   noise_scale_decay          0          exponential rate per step
//   noise_scale_decay_steps    10000      linear: steps to reach the floor
#ifndef GYMRPC_RL_AGENTS_ACTION_NOISE_H_
#define GYMRPC_RL_AGENTS_ACTION_NOISE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/rng.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/schedule.h"

namespace gymrpc::agents {

enum class NoiseKind { kGaussian, kOrnsteinUhlenbeck };

struct ActionNoiseConfig {
  NoiseKind kind = NoiseKind::kGaussian;
  double sigma = 0.1;
  double theta = 0.15;
  double dt = 0.01;
  ScheduleConfig scale = {.name = "noise_scale",
                          .kind = ScheduleKind::kConstant,
                          .initial = 1.0,
                          .floor = 0.0,
                          .decay = 0.0,
                          .decay_duration = 10000,
                          .unit = "steps"};
};

// Reads the names above (parse errors go to `hyperparameters`' Finish()).
ActionNoiseConfig ReadActionNoiseConfig(Hyperparameters& hyperparameters);

class ActionNoise {
 public:
  // InvalidArgument for sigma < 0, theta < 0, dt <= 0, theta * dt > 1, size < 1 or an invalid
  // scale schedule.
  static absl::StatusOr<ActionNoise> Make(const ActionNoiseConfig& config, int size);

  // Writes scale(t) * n_t to out[0 .. size), drawing `size` normals from `rng`.
  void Sample(int64_t t, Rng& rng, float* out);
  // Ornstein-Uhlenbeck state back to 0 (call at each episode start); no-op for Gaussian.
  void Reset();

  double Scale(int64_t t) const { return scale_.Value(t); }
  // The unscaled OU state x (zeros for Gaussian).
  const std::vector<double>& state() const { return state_; }
  // Sets the OU state of element i (for tests and for starting away from 0).
  void set_state(int i, double x) { state_[static_cast<size_t>(i)] = x; }
  const ActionNoiseConfig& config() const { return config_; }
  int size() const { return static_cast<int>(state_.size()); }

 private:
  ActionNoise(const ActionNoiseConfig& config, Schedule scale, int size)
      : config_(config), scale_(std::move(scale)), state_(size, 0.0) {}

  ActionNoiseConfig config_;
  Schedule scale_;
  std::vector<double> state_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_ACTION_NOISE_H_
