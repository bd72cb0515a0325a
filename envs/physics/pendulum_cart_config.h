// The keyword arguments of PendulumCart-v0 (declared with type, default, bounds and meaning) and
// their translation into a validated PendulumCartConfig, cross-field rules included.
#ifndef GYMRPC_ENVS_PHYSICS_PENDULUM_CART_CONFIG_H_
#define GYMRPC_ENVS_PHYSICS_PENDULUM_CART_CONFIG_H_

#include <vector>

#include "absl/status/statusor.h"
#include "envs/kwargs.h"
#include "envs/physics/cart_target.h"
#include "envs/physics/pendulum_cart_model.h"
#include "envs/physics/pendulum_cart_pid.h"

namespace gymrpc::envs {

enum class PendulumCartMode { kAgent, kPid, kResidual };
enum class PendulumCartReward { kBand, kTracking };

// Everything PendulumCart-v0 reads from its kwargs; the defaults are the kwargs' defaults.
struct PendulumCartConfig {
  PendulumCartParams physics;
  PendulumCartMode mode = PendulumCartMode::kAgent;
  double max_force = 50.0;                  // N
  double rail_length = 6.0;                 // m
  double angle_limit = 0.7853981633974483;  // rad (45 degrees)
  TargetKind target = TargetKind::kSine;
  double target_amplitude = 1.0;  // m
  double target_period = 10.0;    // s
  DisturbanceParams disturbance;
  CascadePidGains pid = {.position = {.kp = 0.19, .ki = 0.0, .kd = 0.18},
                         .angle = {.kp = 230.0, .ki = 0.0, .kd = 58.0},
                         .max_angle_reference = 0.3};
  PendulumCartReward reward = PendulumCartReward::kBand;
  double band_angle = 0.1;      // rad
  double band_position = 0.25;  // m
  double tracking_angle_weight = 1.0;
  double tracking_position_weight = 1.0;
  double tracking_force_weight = 0.01;
  double tracking_termination_penalty = 100.0;
  double initial_angle_range = 0.05;  // rad and rad/s
};

// The declared kwargs, with PendulumCartConfig's defaults.
std::vector<KwargSpec> PendulumCartKwargs();

// The config of parsed kwargs; InvalidArgument naming the kwargs for a cross-field rule broken.
absl::StatusOr<PendulumCartConfig> PendulumCartConfigFromKwargs(const Kwargs& kwargs);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_PENDULUM_CART_CONFIG_H_
