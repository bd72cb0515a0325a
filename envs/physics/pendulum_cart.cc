#include "envs/physics/pendulum_cart.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "envs/render/canvas.h"

namespace gymrpc::envs {
namespace {

constexpr char kId[] = "PendulumCart-v0";
constexpr double kMaxAngularSpeed = 20.0;  // rad/s, observation bound
constexpr double kMaxSpeed = 20.0;         // m/s, observation bound
constexpr int kWidth = 600;
constexpr int kHeight = 400;

double WrapAngle(double angle) { return std::remainder(angle, 2 * std::numbers::pi); }

Space ObservationSpace(double rail_length) {
  const double pi = std::numbers::pi;
  const double half = rail_length / 2;
  return Space::Box({-pi, -kMaxAngularSpeed, -rail_length, -kMaxSpeed, -half, -kMaxSpeed},
                    {pi, kMaxAngularSpeed, rail_length, kMaxSpeed, half, kMaxSpeed}, {6});
}

Struct Info(double pid_force, double applied_force, double target, double angle_reference,
            double disturbance) {
  return {{"pid_force", Value(pid_force)},
          {"applied_force", Value(applied_force)},
          {"target", Value(target)},
          {"angle_reference", Value(angle_reference)},
          {"disturbance", Value(disturbance)}};
}

}  // namespace

PendulumCartEnv::PendulumCartEnv(const PendulumCartConfig& config)
    : EnvBase(PendulumCartSpec().reset_options),
      config_(config),
      observation_space_(ObservationSpace(config.rail_length)),
      action_space_(Space::Box(-config.max_force, config.max_force, {1})),
      model_(config.physics),
      trajectory_(config.target, config.target_amplitude, config.target_period),
      disturbance_(config.disturbance, kControlPeriod),
      pid_(config.pid, kControlPeriod, config.max_force) {}

Tensor PendulumCartEnv::Observation(const PendulumCartState& s, const Target& target) const {
  const double half = config_.rail_length / 2;
  auto clip = [](double v, double bound) {
    return static_cast<float>(std::clamp(v, -bound, bound));
  };
  return Tensor(DType::kFloat32, {6},
                std::vector<float>{
                    clip(WrapAngle(s.theta), std::numbers::pi), clip(s.theta_dot, kMaxAngularSpeed),
                    clip(s.x - target.position, config_.rail_length), clip(s.x_dot, kMaxSpeed),
                    clip(target.position, half), clip(target.velocity, kMaxSpeed)});
}

double PendulumCartEnv::Reward(const PendulumCartState& s, const Target& target, double force,
                               bool terminated) const {
  const double error = s.x - target.position;
  if (config_.reward == PendulumCartReward::kBand) {
    return std::abs(s.theta) <= config_.band_angle && std::abs(error) <= config_.band_position
               ? 1.0
               : 0.0;
  }
  const double u = force / config_.max_force;
  double reward =
      -(config_.tracking_angle_weight * s.theta * s.theta +
        config_.tracking_position_weight * error * error + config_.tracking_force_weight * u * u);
  if (terminated) reward -= config_.tracking_termination_penalty;
  return reward;
}

absl::Status PendulumCartEnv::CheckResetOptions(const Kwargs& options) const {
  if (!options.WasGiven("initial_angle") ||
      std::abs(options.GetDouble("initial_angle")) < config_.angle_limit) {
    return absl::OkStatus();
  }
  return absl::InvalidArgumentError(absl::StrCat(
      kId, ": reset option 'initial_angle' must be inside (-angle_limit, angle_limit) = (",
      -config_.angle_limit, ", ", config_.angle_limit, "), got ",
      options.GetDouble("initial_angle")));
}

ResetResult PendulumCartEnv::StartEpisode(const Kwargs& options) {
  const double range = config_.initial_angle_range;
  PendulumCartState s;
  s.theta = rng().Uniform(-range, range);
  s.theta_dot = rng().Uniform(-range, range);
  // The options replace the drawn values, which are still drawn so the pushes stay the seed's.
  if (options.WasGiven("initial_angle")) s.theta = options.GetDouble("initial_angle");
  if (options.WasGiven("initial_angular_velocity")) {
    s.theta_dot = options.GetDouble("initial_angular_velocity");
  }
  const Target target = trajectory_.At(0.0);
  s.x = target.position;
  model_.SetState(s);
  disturbance_.Reset(rng());
  pid_.Reset();
  step_ = 0;
  last_disturbance_ = 0.0;
  return ResetResult{Observation(s, target), Info(0.0, 0.0, target.position, 0.0, 0.0)};
}

absl::StatusOr<StepResult> PendulumCartEnv::Step(const Tensor& action) {
  const double limit = config_.max_force;
  const double agent_force = std::clamp(action.AsDouble(0), -limit, limit);
  const PendulumCartState before = model_.State();
  const double pid_force = pid_.Update(before, trajectory_.At(step_ * kControlPeriod));
  double force = agent_force;
  if (config_.mode == PendulumCartMode::kPid) force = pid_force;
  if (config_.mode == PendulumCartMode::kResidual) {
    force = std::clamp(pid_force + agent_force, -limit, limit);
  }
  last_disturbance_ = disturbance_.ForceAt(step_, rng());
  model_.Step(kControlPeriod, force, last_disturbance_);
  ++step_;

  const PendulumCartState s = model_.State();
  const Target target = trajectory_.At(step_ * kControlPeriod);
  const bool terminated =
      std::abs(s.theta) > config_.angle_limit || std::abs(s.x) > config_.rail_length / 2;
  return StepResult{
      Observation(s, target), Reward(s, target, force, terminated), terminated, false,
      Info(pid_force, force, target.position, pid_.angle_reference(), last_disturbance_)};
}

absl::StatusOr<RenderFrame> PendulumCartEnv::Render() {
  const PendulumCartState s = model_.State();
  const double half = config_.rail_length / 2;
  const double length = config_.physics.pole_length;
  const Viewport view(-half - 0.3, -0.6, half + 0.3, length + 0.6, kWidth, kHeight);
  Canvas canvas(kWidth, kHeight, Color{255, 255, 255});
  const Color rail_color{90, 90, 90};
  // Rail and end stops.
  canvas.DrawLine(view.ToPixels(-half, 0), view.ToPixels(half, 0), 3, rail_color);
  for (double end : {-half, half}) {
    canvas.FillRect(view.ToPixels(end - 0.03, -0.1), view.ToPixels(end + 0.03, 0.15), rail_color);
  }
  // Target: a triangle under the rail pointing up at the target position.
  const double target = trajectory_.At(step_ * kControlPeriod).position;
  canvas.FillPolygon({view.ToPixels(target, -0.15), view.ToPixels(target - 0.12, -0.4),
                      view.ToPixels(target + 0.12, -0.4)},
                     Color{30, 160, 60});
  // Cart, pole and tip mass.
  canvas.FillRect(view.ToPixels(s.x - 0.25, -0.1), view.ToPixels(s.x + 0.25, 0.1),
                  Color{40, 70, 160});
  const double tip_x = s.x + length * std::sin(s.theta);
  const double tip_y = length * std::cos(s.theta);
  canvas.DrawLine(view.ToPixels(s.x, 0), view.ToPixels(tip_x, tip_y), view.Scale(0.04),
                  Color{200, 150, 90});
  const double tip_radius = 0.1;
  canvas.FillCircle(view.ToPixels(tip_x, tip_y), view.Scale(tip_radius), Color{60, 60, 60});
  // The push: an arrow pointing at the tip from the side it comes from.
  if (last_disturbance_ != 0.0) {
    const double side = last_disturbance_ > 0 ? -1.0 : 1.0;
    canvas.DrawArrow(view.ToPixels(tip_x + side * (tip_radius + 0.6), tip_y),
                     view.ToPixels(tip_x + side * (tip_radius + 0.05), tip_y), 4, 14,
                     Color{220, 30, 30});
  }
  return RenderFrame(canvas.ToTensor());
}

EnvSpec PendulumCartSpec() {
  return EnvSpec{
      .id = kId,
      .description =
          "An inverted pendulum on a cart (Bullet), after the first case study of Reinforcement "
          "Learning for Control of Mechatronic Systems (master's thesis, Università Politecnica "
          "delle Marche): a cart on a finite rail carries a pole with a tip mass and must follow "
          "a moving target (sine, square or fixed) while 20 N pushes hit the tip every few "
          "seconds. The force on the cart comes from the agent (Box(-max_force, max_force, "
          "(1,))), a built-in cascade PID, or both (residual). Observation: angle, angular "
          "velocity, position error, cart velocity, target position and velocity. Reward: +1 per "
          "step inside an angle and position band (the case study's), or a continuous tracking "
          "cost. Terminates when the pole passes 45 degrees or the cart leaves the rail; 1500 "
          "steps of 0.02 s.",
      .max_episode_steps = 1500,
      .reward_threshold = std::nullopt,
      .render_modes = {"rgb_array"},
      .render_fps = 50.0,  // One frame per 0.02 s control step.
      .kwargs = PendulumCartKwargs(),
      .reset_options =
          {
              {.name = "initial_angle",
               .type = KwargType::kDouble,
               .default_value = Value(),
               .description = "start pole angle (rad) instead of the drawn one, inside "
                              "(-angle_limit, angle_limit)"},
              {.name = "initial_angular_velocity",
               .type = KwargType::kDouble,
               .default_value = Value(),
               .description = "start angular velocity (rad/s) instead of the drawn one"},
          },
  };
}

absl::StatusOr<std::unique_ptr<Env>> MakePendulumCart(const Kwargs& kwargs) {
  ASSIGN_OR_RETURN(const PendulumCartConfig config, PendulumCartConfigFromKwargs(kwargs));
  return std::make_unique<PendulumCartEnv>(config);
}

}  // namespace gymrpc::envs
