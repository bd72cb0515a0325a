#include "envs/physics/elevator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "envs/physics/elevator_render.h"

namespace gymrpc::envs {
namespace {

constexpr char kContinuousId[] = "Elevator-v0";
constexpr char kDiscreteId[] = "ElevatorDiscrete-v0";
constexpr int kMaxEpisodeSteps = 700;
// The observation allows this far beyond the buffers for the buffer constraint's compliance.
constexpr double kPositionHeadroom = 0.5;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

Space ObservationSpace(const ElevatorConfig& config, const ElevatorDriveTrain& drive) {
  const auto [lowest, highest] = std::minmax_element(config.floors.begin(), config.floors.end());
  const double low_setpoint = *lowest * config.floor_height;
  const double high_setpoint = *highest * config.floor_height;
  const double m = kElevatorMaxTorque;
  const double low_position = drive.lower_buffer - kPositionHeadroom;
  const double high_position = drive.upper_buffer + kPositionHeadroom;
  std::vector<double> low = {low_setpoint,      low_position, -kInfinity, -kInfinity, -m, m,
                             config.gear_ratio, low_setpoint};
  std::vector<double> high = {high_setpoint,     high_position, kInfinity, kInfinity, -m, m,
                              config.gear_ratio, high_setpoint};
  if (config.observation == ElevatorObservation::kTracking) {
    low.insert(low.end(), {low_setpoint - high_position, -kInfinity, -m});
    high.insert(high.end(), {high_setpoint - low_position, kInfinity, m});
  }
  const auto size = static_cast<int64_t>(low.size());
  return Space::Box(std::move(low), std::move(high), {size});
}

Space ActionSpace(const ElevatorConfig& config) {
  if (!config.torque_levels.empty()) {
    return Space::Discrete(static_cast<int64_t>(config.torque_levels.size()));
  }
  return Space::Box(-config.action_limit, config.action_limit, {1});
}

}  // namespace

ElevatorEnv::ElevatorEnv(ElevatorConfig config)
    : EnvBase(ElevatorSpec().reset_options),
      config_(std::move(config)),
      drive_(ElevatorDriveTrainFor(config_)),
      schedule_(config_.floors, config_.floor_height, config_.dwell_time, config_.setpoint_speed,
                config_.setpoint_acceleration, config_.profile),
      observation_space_(ObservationSpace(config_, drive_)),
      action_space_(ActionSpace(config_)),
      pid_(config_.pid, kControlPeriod, kElevatorMaxTorque) {}

std::string ElevatorEnv::id() const {
  return config_.torque_levels.empty() ? kContinuousId : kDiscreteId;
}

absl::Status ElevatorEnv::CheckResetOptions(const Kwargs& options) const {
  if (!options.WasGiven("passengers")) return absl::OkStatus();
  if (!config_.stop_passengers.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        id(),
        ": reset option 'passengers' cannot be given when kwarg 'stop_passengers' fixes "
        "the passengers of every stop"));
  }
  if (options.GetInt("passengers") <= config_.capacity) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(id(), ": reset option 'passengers' must be an integer in [0, ", config_.capacity,
                   "] (the capacity), got ", options.GetInt("passengers")));
}

ResetResult ElevatorEnv::StartEpisode(const Kwargs& options) {
  const std::optional<int> initial =
      options.WasGiven("passengers")
          ? std::optional<int>(static_cast<int>(options.GetInt("passengers")))
          : std::nullopt;
  if (config_.stop_passengers.empty()) {
    passengers_.emplace(static_cast<int>(config_.floors.size()), config_.capacity, initial, rng());
  } else {
    passengers_.emplace(config_.stop_passengers);
  }
  model_ = std::make_unique<ElevatorModel>(drive_, schedule_.Height(0), LoadAt(0.0));
  // The drive weighs the load before the brake lifts and pre-torques with what holds it, as
  // elevator drives do: without it the car would drop or rise at up to 2.1 m/s^2 in the first
  // period, before any controller could answer.
  pid_.Reset(HoldingTorque(model_->load()));
  steps_ = 0;
  acceleration_ = 0.0;
  last_torque_ = 0.0;
  return ResetResult{Observation(), Info(0.0, 0.0)};
}

absl::StatusOr<StepResult> ElevatorEnv::Step(const Tensor& action) {
  const double time = static_cast<double>(steps_) * kControlPeriod;
  const SetpointSample setpoint = schedule_.At(time);
  const double velocity = model_->car_velocity();
  const double pid_torque =
      pid_.Update(setpoint.position - model_->car_position(), setpoint.velocity - velocity);
  double torque = 0.0;
  if (config_.mode == ElevatorMode::kPid) {
    torque = pid_torque;
  } else {
    const double commanded = config_.torque_levels.empty()
                                 ? action.AsDouble(0)
                                 : config_.torque_levels[static_cast<size_t>(action.AsInt64(0))];
    torque = config_.mode == ElevatorMode::kResidual
                 ? std::clamp(pid_torque + commanded, -kElevatorMaxTorque, kElevatorMaxTorque)
                 : commanded;
  }

  model_->Step(torque, kControlPeriod);
  ++steps_;
  acceleration_ = (model_->car_velocity() - velocity) / kControlPeriod;
  last_torque_ = torque;
  const double next_time = static_cast<double>(steps_) * kControlPeriod;
  // Passengers move at control-step boundaries: from the first one at or after boarding time.
  if (const double load = LoadAt(next_time); load != model_->load()) model_->SetLoad(load);

  const double error = std::abs(model_->car_position() - schedule_.At(next_time).position);
  double reward = -config_.position_weight * error;
  if (config_.reward == ElevatorReward::kRounded) reward = std::round(reward);
  if (std::abs(acceleration_) > config_.acceleration_limit) reward -= config_.acceleration_penalty;
  return StepResult{Observation(), reward, false, false, Info(pid_torque, torque)};
}

double ElevatorEnv::LoadAt(double time) const {
  const double boarding = std::min(config_.boarding_time, config_.dwell_time / 2);
  return passengers_->AboardAt(schedule_, time, boarding) * config_.passenger_mass;
}

double ElevatorEnv::HoldingTorque(double load) const {
  const double unbalanced = drive_.car_mass + load - drive_.counterweight_mass;
  return unbalanced * drive_.gravity * drive_.sheave_radius / drive_.gear_ratio;
}

Tensor ElevatorEnv::Observation() const {
  const double time = static_cast<double>(steps_) * kControlPeriod;
  const SetpointSample setpoint = schedule_.At(time);
  std::vector<double> values = {
      setpoint.position,      model_->car_position(),
      model_->car_velocity(), acceleration_,
      -kElevatorMaxTorque,    kElevatorMaxTorque,
      config_.gear_ratio,     schedule_.At(time + kControlPeriod).position};
  if (config_.observation == ElevatorObservation::kTracking) {
    values.insert(values.end(), {setpoint.position - model_->car_position(),
                                 setpoint.velocity - model_->car_velocity(), last_torque_});
  }
  const auto size = static_cast<int64_t>(values.size());
  return Tensor(DType::kFloat32, {size}, std::vector<float>(values.begin(), values.end()));
}

Struct ElevatorEnv::Info(double pid_torque, double torque) const {
  const double time = static_cast<double>(steps_) * kControlPeriod;
  const int floor_index = schedule_.At(time).floor_index;
  return {
      {"pid_torque", Value(pid_torque)},
      {"torque", Value(torque)},
      {"load", Value(model_->load())},
      {"passengers", Value(passengers_->PassengersAt(schedule_, time))},
      {"floor_index", Value(floor_index)},
      {"target_floor", Value(config_.floors[static_cast<size_t>(floor_index)])},
      {"time", Value(time)},
  };
}

absl::StatusOr<RenderFrame> ElevatorEnv::Render() {
  ElevatorScene scene;
  scene.floor_heights.reserve(config_.floors.size());
  for (double floor : config_.floors) scene.floor_heights.push_back(floor * config_.floor_height);
  scene.floor_height = config_.floor_height;
  scene.lower_buffer = drive_.lower_buffer;
  scene.upper_buffer = drive_.upper_buffer;
  scene.car_position = model_->car_position();
  scene.sheave_angle = model_->sheave_angle();
  scene.setpoint = schedule_.At(static_cast<double>(steps_) * kControlPeriod).position;
  scene.torque = last_torque_;
  const double rated_load = config_.capacity * config_.passenger_mass;
  scene.load_fraction = rated_load > 0 ? model_->load() / rated_load : 0.0;
  return RenderFrame(RenderElevator(scene));
}

namespace {

EnvSpec Spec(bool discrete) {
  return EnvSpec{
      .id = discrete ? kDiscreteId : kContinuousId,
      .description = absl::StrCat(
          "An electromechanical elevator on Bullet, after the second case study of "
          "Reinforcement Learning for Control of Mechatronic Systems (master's thesis, "
          "Università Politecnica delle Marche): a motor, gearbox and traction sheave move a car "
          "and counterweight; follow the position setpoint through floors 0-4-0-1-3 over 70 s "
          "while the load changes at every stop. Box(8) float32 observations [setpoint, "
          "position, velocity, acceleration, min torque, max torque, gear ratio, next "
          "setpoint]; ",
          discrete ? "Discrete torque levels from -50 to 50 N m (torque_step 10: 11 levels)"
                   : "Box(1) motor torque in [-50, 50] N m (action_limit)",
          ". Reward -10 |position - setpoint| (optionally minus an acceleration penalty); mode "
          "pid runs the reference PID. Never terminates; 700 steps of 0.1 s."),
      .max_episode_steps = kMaxEpisodeSteps,
      .reward_threshold = std::nullopt,
      .render_modes = {"rgb_array"},
      .render_fps = 10.0,  // One frame per 0.1 s control period.
      .kwargs = ElevatorKwargs(discrete),
      .reset_options = {{.name = "passengers",
                         .type = KwargType::kInt,
                         .default_value = Value(),
                         .description = "passengers aboard at the start, in [0, capacity], "
                                        "instead of a uniform draw",
                         .min = 0.0}},
  };
}

absl::StatusOr<std::unique_ptr<Env>> Make(const Kwargs& kwargs, bool discrete) {
  ASSIGN_OR_RETURN(ElevatorConfig config, ElevatorConfigFromKwargs(kwargs, discrete));
  return std::make_unique<ElevatorEnv>(std::move(config));
}

}  // namespace

EnvSpec ElevatorSpec() { return Spec(/*discrete=*/false); }
EnvSpec ElevatorDiscreteSpec() { return Spec(/*discrete=*/true); }

absl::StatusOr<std::unique_ptr<Env>> MakeElevator(const Kwargs& kwargs) {
  return Make(kwargs, /*discrete=*/false);
}

absl::StatusOr<std::unique_ptr<Env>> MakeElevatorDiscrete(const Kwargs& kwargs) {
  return Make(kwargs, /*discrete=*/true);
}

}  // namespace gymrpc::envs
