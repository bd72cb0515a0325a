#include "envs/physics/pendulum_cart_config.h"

#include <numbers>
#include <string>

#include "absl/strings/str_cat.h"

namespace gymrpc::envs {
namespace {

constexpr char kId[] = "PendulumCart-v0";
constexpr double kHalfPi = std::numbers::pi / 2;

KwargSpec Number(std::string name, double default_value, double min, double max,
                 std::string description) {
  return {.name = std::move(name),
          .type = KwargType::kDouble,
          .default_value = Value(default_value),
          .description = std::move(description),
          .min = min,
          .max = max};
}

KwargSpec Choice(std::string name, const char* default_value, std::vector<std::string> choices,
                 std::string description) {
  return {.name = std::move(name),
          .type = KwargType::kString,
          .default_value = Value(default_value),
          .description = std::move(description),
          .choices = std::move(choices)};
}

}  // namespace

std::vector<KwargSpec> PendulumCartKwargs() {
  const PendulumCartConfig d;
  constexpr double kBig = 1e6;
  return {
      Choice("mode", "agent", {"agent", "pid", "residual"},
             "who pushes the cart: the agent alone, the built-in PID alone (the action is "
             "ignored), or the PID plus the agent clamped to +-max_force"),
      Number("max_force", d.max_force, 0.1, 1e4,
             "actuator limit (N): the action space is Box(-max_force, max_force, (1,))"),
      Number("rail_length", d.rail_length, 0.5, 1000,
             "rail length (m), centred on 0; leaving it terminates the episode"),
      Number("angle_limit", d.angle_limit, 0.01, kHalfPi,
             "pole angle (rad) beyond which the episode terminates (default 45 degrees)"),
      Number("cart_mass", d.physics.cart_mass, 0.01, 1000, "cart mass (kg)"),
      Number("rod_mass", d.physics.rod_mass, 0.0, 1000,
             "mass of the uniform rod (kg), the tip mass not included"),
      Number("tip_mass", d.physics.tip_mass, 0.01, 1000,
             "point mass at the pole's tip (kg), where the disturbance pushes"),
      Number("pole_length", d.physics.pole_length, 0.05, 100, "hinge to tip mass (m)"),
      Choice("target", "sine", {"sine", "square", "fixed"},
             "target trajectory: A sin(2 pi t / T); +A then -A each half period; or 0"),
      Number("target_amplitude", d.target_amplitude, 0.0, 1000, "A (m), below rail_length / 2"),
      Number("target_period", d.target_period, 0.1, kBig, "T (s)"),
      Number("disturbance_force", d.disturbance.force, 0.0, 1e4,
             "push on the tip mass (N); 0 disables the disturbance"),
      Number("disturbance_duration", d.disturbance.duration, 0.02, 1000,
             "length of each push (s), rounded to whole 0.02 s control steps"),
      Number("disturbance_interval", d.disturbance.interval, 0.02, kBig,
             "mean time between the starts of successive pushes (s)"),
      Number("disturbance_jitter", d.disturbance.jitter, 0.0, 1.0,
             "each gap is uniform on interval * [1 - jitter, 1 + jitter] (seeded)"),
      Choice("disturbance_sign", "random", {"random", "positive", "alternate"},
             "push direction: seeded coin flip each push, always +x, or +x, -x, +x, ..."),
      Number("pid_angle_kp", d.pid.angle.kp, 0.0, kBig, "angle loop proportional gain (N/rad)"),
      Number("pid_angle_ki", d.pid.angle.ki, 0.0, kBig, "angle loop integral gain (N/(rad s))"),
      Number("pid_angle_kd", d.pid.angle.kd, 0.0, kBig, "angle loop derivative gain (N s/rad)"),
      Number("pid_position_kp", d.pid.position.kp, 0.0, kBig,
             "position loop proportional gain (rad/m)"),
      Number("pid_position_ki", d.pid.position.ki, 0.0, kBig,
             "position loop integral gain (rad/(m s))"),
      Number("pid_position_kd", d.pid.position.kd, 0.0, kBig,
             "position loop derivative gain (rad s/m)"),
      Number("pid_max_angle_reference", d.pid.max_angle_reference, 0.0, kHalfPi,
             "limit of the position loop's output, the pole angle reference (rad)"),
      Choice("reward", "band", {"band", "tracking"},
             "band: +1 per step inside the angle and position bands (the case study's); tracking: "
             "minus weighted squared angle, position error and force"),
      Number("band_angle", d.band_angle, 0.0, std::numbers::pi,
             "band reward: largest |angle| (rad) that scores"),
      Number("band_position", d.band_position, 0.0, 1000,
             "band reward: largest |cart - target| (m) that scores"),
      Number("tracking_angle_weight", d.tracking_angle_weight, 0.0, kBig,
             "tracking reward: weight of angle^2 (per rad^2)"),
      Number("tracking_position_weight", d.tracking_position_weight, 0.0, kBig,
             "tracking reward: weight of (cart - target)^2 (per m^2)"),
      Number("tracking_force_weight", d.tracking_force_weight, 0.0, kBig,
             "tracking reward: weight of (applied force / max_force)^2"),
      Number("tracking_termination_penalty", d.tracking_termination_penalty, 0.0, kBig,
             "tracking reward: extra cost of a terminating step"),
      Number("initial_angle_range", d.initial_angle_range, 0.0, kHalfPi,
             "initial angle (rad) and angular velocity (rad/s) are uniform on +-this; below "
             "angle_limit"),
  };
}

absl::StatusOr<PendulumCartConfig> PendulumCartConfigFromKwargs(const Kwargs& kwargs) {
  PendulumCartConfig c;
  const std::string& mode = kwargs.GetString("mode");
  c.mode = mode == "pid"        ? PendulumCartMode::kPid
           : mode == "residual" ? PendulumCartMode::kResidual
                                : PendulumCartMode::kAgent;
  c.max_force = kwargs.GetDouble("max_force");
  c.rail_length = kwargs.GetDouble("rail_length");
  c.angle_limit = kwargs.GetDouble("angle_limit");
  c.physics.cart_mass = kwargs.GetDouble("cart_mass");
  c.physics.rod_mass = kwargs.GetDouble("rod_mass");
  c.physics.tip_mass = kwargs.GetDouble("tip_mass");
  c.physics.pole_length = kwargs.GetDouble("pole_length");
  const std::string& target = kwargs.GetString("target");
  c.target = target == "square"  ? TargetKind::kSquare
             : target == "fixed" ? TargetKind::kFixed
                                 : TargetKind::kSine;
  c.target_amplitude = kwargs.GetDouble("target_amplitude");
  c.target_period = kwargs.GetDouble("target_period");
  c.disturbance.force = kwargs.GetDouble("disturbance_force");
  c.disturbance.duration = kwargs.GetDouble("disturbance_duration");
  c.disturbance.interval = kwargs.GetDouble("disturbance_interval");
  c.disturbance.jitter = kwargs.GetDouble("disturbance_jitter");
  const std::string& sign = kwargs.GetString("disturbance_sign");
  c.disturbance.sign = sign == "positive"    ? DisturbanceSign::kPositive
                       : sign == "alternate" ? DisturbanceSign::kAlternate
                                             : DisturbanceSign::kRandom;
  c.pid.angle = {kwargs.GetDouble("pid_angle_kp"), kwargs.GetDouble("pid_angle_ki"),
                 kwargs.GetDouble("pid_angle_kd")};
  c.pid.position = {kwargs.GetDouble("pid_position_kp"), kwargs.GetDouble("pid_position_ki"),
                    kwargs.GetDouble("pid_position_kd")};
  c.pid.max_angle_reference = kwargs.GetDouble("pid_max_angle_reference");
  c.reward = kwargs.GetString("reward") == "tracking" ? PendulumCartReward::kTracking
                                                      : PendulumCartReward::kBand;
  c.band_angle = kwargs.GetDouble("band_angle");
  c.band_position = kwargs.GetDouble("band_position");
  c.tracking_angle_weight = kwargs.GetDouble("tracking_angle_weight");
  c.tracking_position_weight = kwargs.GetDouble("tracking_position_weight");
  c.tracking_force_weight = kwargs.GetDouble("tracking_force_weight");
  c.tracking_termination_penalty = kwargs.GetDouble("tracking_termination_penalty");
  c.initial_angle_range = kwargs.GetDouble("initial_angle_range");

  if (c.target_amplitude >= c.rail_length / 2) {
    return absl::InvalidArgumentError(absl::StrCat(
        kId, ": kwarg 'target_amplitude' must be below rail_length / 2 = ", c.rail_length / 2,
        " so the target stays on the rail, got ", c.target_amplitude));
  }
  if (c.disturbance.force > 0 &&
      c.disturbance.interval * (1 - c.disturbance.jitter) < c.disturbance.duration) {
    return absl::InvalidArgumentError(
        absl::StrCat(kId, ": kwargs 'disturbance_interval' * (1 - 'disturbance_jitter') = ",
                     c.disturbance.interval * (1 - c.disturbance.jitter),
                     " s must be at least 'disturbance_duration' = ", c.disturbance.duration,
                     " s, so pushes cannot overlap"));
  }
  if (c.initial_angle_range >= c.angle_limit) {
    return absl::InvalidArgumentError(absl::StrCat(
        kId, ": kwarg 'initial_angle_range' must be below angle_limit = ", c.angle_limit, ", got ",
        c.initial_angle_range));
  }
  return c;
}

}  // namespace gymrpc::envs
