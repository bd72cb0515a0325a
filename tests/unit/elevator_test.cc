#include "envs/physics/elevator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/rng.h"
#include "envs/physics/elevator_model.h"
#include "envs/physics/elevator_render.h"
#include "envs/physics/floor_schedule.h"
#include "envs/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gymrpc::envs {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = ElevatorEnv::kControlPeriod;
constexpr int kEpisodeSteps = 700;

absl::StatusOr<std::unique_ptr<Env>> TryMake(const Struct& kwargs, bool discrete = false) {
  const EnvSpec spec = discrete ? ElevatorDiscreteSpec() : ElevatorSpec();
  absl::StatusOr<Kwargs> parsed = Kwargs::Parse(spec.id, spec.kwargs, kwargs);
  if (!parsed.ok()) return parsed.status();
  return discrete ? MakeElevatorDiscrete(*parsed) : MakeElevator(*parsed);
}

std::unique_ptr<ElevatorEnv> MakeEnv(const Struct& kwargs = {}, bool discrete = false) {
  absl::StatusOr<std::unique_ptr<Env>> env = TryMake(kwargs, discrete);
  EXPECT_TRUE(env.ok()) << env.status();
  if (!env.ok()) return nullptr;
  return std::unique_ptr<ElevatorEnv>(static_cast<ElevatorEnv*>(env->release()));
}

// Elevator-v0 as a user makes it, through the registry and its wrappers.
absl::StatusOr<std::unique_ptr<Env>> MakeRegistered(const Struct& kwargs = {},
                                                    const std::string& render_mode = "") {
  static const Registry* registry = [] {
    auto* r = new Registry;
    EXPECT_TRUE(r->Register(ElevatorSpec(), MakeElevator).ok());
    return r;
  }();
  return registry->Make("Elevator-v0", kwargs, render_mode);
}

Tensor Torque(double torque) {
  return Tensor(DType::kFloat32, {1}, std::vector<float>{static_cast<float>(torque)});
}

StepResult StepOrDie(Env& env, const Tensor& action) {
  absl::StatusOr<StepResult> result = env.Step(action);
  EXPECT_TRUE(result.ok()) << result.status();
  return *std::move(result);
}

ResetResult ResetOrDie(Env& env, uint64_t seed, const Struct& options = {}) {
  absl::StatusOr<ResetResult> result = env.Reset(seed, options);
  EXPECT_TRUE(result.ok()) << result.status();
  return *std::move(result);
}

double Obs(const Tensor& observation, int i) { return observation.AsDouble(i); }

// The reduced one-degree-of-freedom model, written independently of the Bullet one.
struct Reduced {
  ElevatorDriveTrain drive;
  double EquivalentMass(double load) const {
    const double k = drive.gear_ratio / drive.sheave_radius;
    return drive.car_mass + load + drive.counterweight_mass + drive.motor_inertia * k * k +
           drive.sheave_inertia / (drive.sheave_radius * drive.sheave_radius);
  }
  double Acceleration(double torque, double load) const {
    const double force = torque * drive.gear_ratio / drive.sheave_radius;
    const double weight = (drive.car_mass + load - drive.counterweight_mass) * drive.gravity;
    return (force - weight) / EquivalentMass(load);
  }
  double HoldingTorque(double load) const {
    return (drive.car_mass + load - drive.counterweight_mass) * drive.gravity *
           drive.sheave_radius / drive.gear_ratio;
  }
};

TEST(ElevatorTest, SpecsAndSpaces) {
  const EnvSpec continuous = ElevatorSpec();
  const EnvSpec discrete = ElevatorDiscreteSpec();
  EXPECT_EQ(continuous.id, "Elevator-v0");
  EXPECT_EQ(discrete.id, "ElevatorDiscrete-v0");
  EXPECT_EQ(continuous.max_episode_steps, 700);
  EXPECT_EQ(discrete.max_episode_steps, 700);
  EXPECT_EQ(continuous.render_modes, std::vector<std::string>{"rgb_array"});
  EXPECT_EQ(discrete.kwargs.size(), continuous.kwargs.size() + 1);
  EXPECT_EQ(discrete.kwargs.back().name, "torque_step");

  auto env = MakeEnv();
  EXPECT_EQ(env->action_space(), Space::Box(-50, 50, {1}));
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(env->observation_space(), Space::Box({0, -1.5, -inf, -inf, -50, 50, 20, 0},
                                                 {12, 13.5, inf, inf, -50, 50, 20, 12}, {8}));
  const ResetResult reset = ResetOrDie(*env, 0);
  EXPECT_TRUE(env->observation_space().Contains(reset.observation));
  EXPECT_EQ(reset.observation.dtype(), DType::kFloat32);
  for (const char* key :
       {"pid_torque", "torque", "load", "passengers", "floor_index", "target_floor", "time"}) {
    EXPECT_TRUE(reset.info.count(key)) << key;
  }
  EXPECT_EQ(MakeEnv({}, true)->action_space(), Space::Discrete(11));
}

TEST(ElevatorTest, DiscreteTorqueLevels) {
  auto levels = [](double step) {
    auto env = MakeEnv({{"torque_step", Value(step)}, {"capacity", Value(0)}}, true);
    std::vector<double> torques;
    for (int64_t i = 0; i < env->action_space().n(); ++i) {
      ResetOrDie(*env, 0);
      torques.push_back(StepOrDie(*env, Tensor::Scalar(i)).info.at("torque").number_value());
    }
    return torques;
  };
  EXPECT_EQ(levels(10), (std::vector<double>{-50, -40, -30, -20, -10, 0, 10, 20, 30, 40, 50}));
  const std::vector<double> fine = levels(5);
  ASSERT_EQ(fine.size(), 21u);
  for (size_t i = 0; i < fine.size(); ++i) EXPECT_EQ(fine[i], -50.0 + 5.0 * i);
  EXPECT_EQ(levels(2.5).size(), 41u);
  EXPECT_EQ(levels(50), (std::vector<double>{-50, 0, 50}));

  for (double bad : {7.0, 20.0, 3.0}) {
    absl::Status status = TryMake({{"torque_step", Value(bad)}}, true).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_THAT(status.message(), HasSubstr("torque_step")) << bad;
  }
  absl::Status below = TryMake({{"torque_step", Value(0.1)}}, true).status();
  EXPECT_EQ(below.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(below.message(), HasSubstr("torque_step"));
  // A smaller action limit: the levels span it, and the step must divide it.
  auto limited = MakeEnv({{"torque_step", Value(1.0)}, {"action_limit", Value(5.0)}}, true);
  EXPECT_EQ(limited->action_space(), Space::Discrete(11));
  ResetOrDie(*limited, 0);
  EXPECT_EQ(StepOrDie(*limited, Tensor::Scalar(int64_t{0})).info.at("torque").number_value(), -5);
  absl::Status indivisible =
      TryMake({{"torque_step", Value(2.0)}, {"action_limit", Value(5.0)}}, true).status();
  EXPECT_EQ(indivisible.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(indivisible.message(), HasSubstr("action_limit"));
  // The continuous environment has no torque_step.
  EXPECT_THAT(TryMake({{"torque_step", Value(10.0)}}).status().message(),
              HasSubstr("unknown kwarg 'torque_step'"));
}

// Bullet's drive train against the reduced equation, integrated exactly (torque and load are
// constant over each 0.1 s period, so the motion is a parabola in each).
TEST(ElevatorModelTest, MatchesReducedEquationOverAWholeEpisode) {
  Reduced reduced;
  reduced.drive.lower_buffer = -1e4;  // Out of the way: this test is about the gearing.
  reduced.drive.upper_buffer = 1e4;
  const ElevatorDriveTrain& d = reduced.drive;
  ElevatorModel model(d, 0.0, 0.0);
  const double h = ElevatorModel::kInternalTimeStep;
  double x = 0.0, v = 0.0;
  double max_deviation = 0.0, max_residual = 0.0, max_velocity_error = 0.0, max_speed = 0.0;
  double max_rotor_drift = 0.0, max_sheave_drift = 0.0;
  for (int k = 0; k < kEpisodeSteps; ++k) {
    const double t = k * kDt;
    const double load = t < 20 ? 0.0 : t < 40 ? 600.0 : t < 55 ? 300.0 : 150.0;
    if (load != model.load()) model.SetLoad(load);
    // Holding torque plus a 10 s cosine and a 3 s square wave: speeds up to ~3 m/s both ways.
    const double torque = reduced.HoldingTorque(load) +
                          25.0 * std::cos(2 * std::numbers::pi * t / 10) +
                          ((k / 15) % 2 == 0 ? 8.0 : -8.0);
    model.Step(torque, kDt);
    const double a = reduced.Acceleration(torque, load);
    x += v * kDt + 0.5 * a * kDt * kDt;
    v += a * kDt;
    const double deviation = model.car_position() - x;
    max_deviation = std::max(max_deviation, std::abs(deviation));
    // Semi-implicit Euler (Bullet's integrator) sums the end-of-step velocities, which puts it
    // exactly 0.5 * h * (v - v0) ahead of the true motion when accelerations change only at
    // step boundaries; what is left is the constraint solver's error.
    max_residual = std::max(max_residual, std::abs(deviation - 0.5 * h * v));
    max_velocity_error = std::max(max_velocity_error, std::abs(model.car_velocity() - v));
    max_speed = std::max(max_speed, std::abs(v));
    max_rotor_drift = std::max(
        max_rotor_drift,
        std::abs(model.rotor_angle() * d.sheave_radius / d.gear_ratio - model.car_position()));
    max_sheave_drift = std::max(
        max_sheave_drift, std::abs(model.sheave_angle() * d.sheave_radius - model.car_position()));
  }
  std::printf(
      "reduced equation, 70 s: max |x - x_ref| %.3e m (max speed %.2f m/s), after removing "
      "Euler's 0.5 h v: %.3e m, max |v - v_ref| %.3e m/s; gear drift (as car metres): "
      "rotor %.3e, sheave %.3e\n",
      max_deviation, max_speed, max_residual, max_velocity_error, max_rotor_drift,
      max_sheave_drift);
  EXPECT_GT(max_speed, 2.0);  // The schedule really drives the car.
  // The tolerance is Euler's bound 0.5 h max|v| (8.3 mm here, at h = 5 ms) plus 0.1 mm for the
  // solver.
  EXPECT_LT(max_deviation, 0.5 * h * max_speed + 1e-4);
  EXPECT_LT(max_residual, 1e-5);
  EXPECT_LT(max_velocity_error, 1e-5);
  EXPECT_LT(max_rotor_drift, 1e-5);
  EXPECT_LT(max_sheave_drift, 1e-5);
}

TEST(ElevatorTest, FullTorqueAccelerationsNearOneMeterPerSecondSquared) {
  Reduced reduced;
  auto env = MakeEnv();
  for (int passengers : {0, 4, 8}) {
    for (double torque : {50.0, -50.0}) {
      ResetOrDie(*env, 0, {{"passengers", Value(passengers)}});
      const double a = Obs(StepOrDie(*env, Torque(torque)).observation, 3);
      std::printf("passengers %d, torque %+.0f N m: acceleration %+.4f m/s^2 (reduced %+.4f)\n",
                  passengers, torque, a, reduced.Acceleration(torque, passengers * 75.0));
      EXPECT_NEAR(a, reduced.Acceleration(torque, passengers * 75.0), 1e-4);
    }
  }
  // The design point: a full car lifted at +50 N m, an empty one lowered at -50 N m.
  ResetOrDie(*env, 0, {{"passengers", Value(8)}});
  EXPECT_NEAR(Obs(StepOrDie(*env, Torque(50)).observation, 3), 1.016, 0.01);
  ResetOrDie(*env, 0, {{"passengers", Value(0)}});
  EXPECT_NEAR(Obs(StepOrDie(*env, Torque(-50)).observation, 3), -1.444, 0.01);
}

TEST(ElevatorModelTest, LoadChangesTakeEffect) {
  Reduced reduced;
  ElevatorModel light(reduced.drive, 0.0, 0.0);
  ElevatorModel heavy(reduced.drive, 0.0, 450.0);
  light.Step(20.0, kDt);
  heavy.Step(20.0, kDt);
  EXPECT_NEAR(light.car_velocity() / kDt, reduced.Acceleration(20.0, 0.0), 1e-6);
  EXPECT_NEAR(heavy.car_velocity() / kDt, reduced.Acceleration(20.0, 450.0), 1e-6);
  EXPECT_GT(light.car_velocity() - heavy.car_velocity(), 0.1);
  // Loading the light car mid-motion gives it the heavy car's acceleration from then on.
  const double v = light.car_velocity();
  light.SetLoad(450.0);
  light.Step(20.0, kDt);
  EXPECT_NEAR((light.car_velocity() - v) / kDt, reduced.Acceleration(20.0, 450.0), 1e-6);
  EXPECT_EQ(light.load(), 450.0);
}

TEST(ElevatorTest, PassengersChangeAtEachStopAsDrawnFromTheSeed) {
  // boarding_time 2 (the default): the load moves linearly to the stop's over 2 s; 0: at once.
  for (double boarding_time : {2.0, 0.0}) {
    auto env = MakeEnv({{"boarding_time", Value(boarding_time)}});
    for (uint64_t seed : {0u, 1u, 7u}) {
      // The documented draws: n0, then per later stop leaving and boarding.
      Rng rng(seed);
      std::vector<int> expected = {static_cast<int>(rng.Integers(0, 9))};
      for (int stop = 1; stop < 5; ++stop) {
        int n = expected.back();
        n -= static_cast<int>(rng.Integers(0, n + 1));
        n += static_cast<int>(rng.Integers(0, 8 - n + 1));
        expected.push_back(n);
      }
      const ResetResult reset = ResetOrDie(*env, seed);
      EXPECT_EQ(env->passengers().counts(), expected);
      EXPECT_EQ(reset.info.at("passengers").number_value(), expected[0]);
      // Boarding starts halfway through each dwell: 21.5, 40.5, 50.5 and 63.5 s.
      const std::vector<double> boarding = {21.5, 40.5, 50.5, 63.5};
      for (int i = 1; i < 5; ++i) {
        EXPECT_NEAR(env->schedule().BoardingTime(i), boarding[i - 1], 1e-9);
      }
      for (int k = 1; k <= kEpisodeSteps; ++k) {
        const StepResult step = StepOrDie(*env, Torque(0));
        const double t = k * kDt;
        const int stops = static_cast<int>(std::count_if(boarding.begin(), boarding.end(),
                                                         [&](double b) { return b <= t + 1e-9; }));
        double aboard = expected[stops];
        if (stops > 0 && t < boarding[stops - 1] + boarding_time - 1e-9) {
          const double fraction = (t - boarding[stops - 1]) / boarding_time;
          aboard = expected[stops - 1] + (expected[stops] - expected[stops - 1]) * fraction;
        }
        ASSERT_EQ(step.info.at("passengers").number_value(), expected[stops]) << "t " << t;
        ASSERT_NEAR(step.info.at("load").number_value(), aboard * 75.0, 1e-9) << "t " << t;
        ASSERT_NEAR(env->model().load(), aboard * 75.0, 1e-9) << "t " << t;
      }
    }
    EXPECT_EQ(ResetOrDie(*env, 5, {{"passengers", Value(3)}}).info.at("load").number_value(),
              225.0);
  }
}

TEST(ElevatorTest, StopPassengersFixTheLoadsOfEveryEpisode) {
  const Struct fixed = {
      {"stop_passengers", Value(List{Value(2.0), Value(6.0), Value(1.0), Value(8.0), Value(4.0)})}};
  auto run = [&](uint64_t seed) {
    auto env = MakeEnv(fixed);
    const ResetResult reset = ResetOrDie(*env, seed);
    EXPECT_EQ(env->passengers().counts(), (std::vector<int>{2, 6, 1, 8, 4}));
    EXPECT_EQ(reset.info.at("load").number_value(), 150.0);
    std::vector<StepResult> steps;
    for (int k = 0; k < kEpisodeSteps; ++k) steps.push_back(StepOrDie(*env, Torque(-14.7)));
    return steps;
  };
  // Nothing is drawn: every seed gives the same episode.
  const std::vector<StepResult> a = run(0);
  const std::vector<StepResult> b = run(123);
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].observation, b[k].observation) << k;
    ASSERT_EQ(a[k].info, b[k].info) << k;
  }
  // The counts apply from each stop's boarding (21.5, 40.5, 50.5, 63.5 s), after the 2 s
  // crossing: 6 aboard at 24 s, 1 at 43 s, 8 at 53 s, 4 at 66 s.
  for (const auto& [step, passengers] :
       std::vector<std::pair<int, double>>{{200, 2}, {240, 6}, {430, 1}, {530, 8}, {660, 4}}) {
    EXPECT_EQ(a[static_cast<size_t>(step - 1)].info.at("load").number_value(), passengers * 75.0)
        << "step " << step;
  }
}

TEST(ElevatorTest, StopPassengersAreCheckedAgainstTheFloorsAndTheCapacity) {
  const std::vector<std::pair<Struct, std::string>> cases = {
      {{{"stop_passengers", Value(List{Value(2.0), Value(6.0)})}},
       "kwarg 'stop_passengers' needs one count per floor (5 for 'floors'), got 2"},
      {{{"stop_passengers", Value(List(5, Value(2.5)))}},
       "kwarg 'stop_passengers' takes whole numbers in [0, capacity = 8], got 2.5"},
      {{{"stop_passengers", Value(List(5, Value(9.0)))}},
       "kwarg 'stop_passengers' takes whole numbers in [0, capacity = 8], got 9"},
      {{{"stop_passengers", Value(List(5, Value(-1.0)))}}, "stop_passengers"},
  };
  for (const auto& [kwargs, message] : cases) {
    const absl::Status status = TryMake(kwargs).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(status.message(), HasSubstr(message));
  }
  // The start's count is the list's: the reset option that would set it is refused.
  std::unique_ptr<Env> env = *MakeRegistered({{"stop_passengers", Value(List(5, Value(3.0)))}});
  const absl::Status refused = env->Reset(0, {{"passengers", Value(2)}}).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.message(),
              HasSubstr("reset option 'passengers' cannot be given when kwarg 'stop_passengers'"));
}

TEST(ElevatorTest, TheTrackingObservationAddsTheErrorsAndTheLastTorque) {
  auto interface = MakeEnv();
  auto tracking = MakeEnv({{"observation", Value("tracking")}});
  const Space& space = tracking->observation_space();
  ASSERT_EQ(space.shape(), (std::vector<int64_t>{11}));
  EXPECT_EQ(space.low()[8], 0.0 - 13.5);  // Lowest setpoint - highest position.
  EXPECT_EQ(space.high()[8], 12.0 + 1.5);
  EXPECT_EQ(space.low()[10], -50.0);
  EXPECT_EQ(space.high()[10], 50.0);
  const ResetResult a = ResetOrDie(*interface, 5);
  const ResetResult b = ResetOrDie(*tracking, 5);
  EXPECT_EQ(Obs(b.observation, 10), 0.0);
  Rng actions(8);
  for (int k = 0; k < 300; ++k) {
    const Tensor torque = interface->action_space().Sample(actions);
    const StepResult plain = StepOrDie(*interface, torque);
    const StepResult step = StepOrDie(*tracking, torque);
    ASSERT_TRUE(space.Contains(step.observation)) << k;
    for (int i = 0; i < 8; ++i) ASSERT_EQ(Obs(step.observation, i), Obs(plain.observation, i));
    const double time = (k + 1) * kDt;
    const SetpointSample setpoint = tracking->schedule().At(time);
    EXPECT_FLOAT_EQ(Obs(step.observation, 8),
                    static_cast<float>(setpoint.position - tracking->model().car_position()));
    EXPECT_FLOAT_EQ(Obs(step.observation, 9),
                    static_cast<float>(setpoint.velocity - tracking->model().car_velocity()));
    EXPECT_FLOAT_EQ(Obs(step.observation, 10), torque.AsDouble(0));
    EXPECT_EQ(step.reward, plain.reward);
  }
}

TEST(ElevatorTest, TheRoundedRewardIsTheContinuousOneRounded) {
  auto continuous = MakeEnv();
  auto rounded = MakeEnv({{"reward", Value("rounded")},
                          {"acceleration_penalty", Value(5.0)},
                          {"acceleration_limit", Value(1.0)}});
  ResetOrDie(*continuous, 4);
  ResetOrDie(*rounded, 4);
  std::set<double> seen;
  for (int k = 0; k < 200; ++k) {
    // Full torque for a while drives the car far from the setpoint, then back.
    const Tensor torque = Torque(k < 60 ? 50.0 : (k < 120 ? -50.0 : 0.0));
    const StepResult a = StepOrDie(*continuous, torque);
    const StepResult b = StepOrDie(*rounded, torque);
    ASSERT_EQ(a.observation, b.observation);
    const double penalty = std::abs(Obs(b.observation, 3)) > 1.0 ? 5.0 : 0.0;
    ASSERT_EQ(b.reward, std::round(a.reward) - penalty) << k;
    seen.insert(b.reward + penalty);
  }
  EXPECT_GT(seen.size(), 10u);  // The errors spanned many whole numbers.
}

TEST(ElevatorTest, BoardingTakesAtMostHalfTheDwell) {
  // A 1 s dwell leaves 0.5 s for boarding: every load is whole 0.5 s after its boarding time.
  auto env = MakeEnv({{"dwell_time", Value(1.0)}, {"boarding_time", Value(10.0)}});
  ResetOrDie(*env, 3);
  const FloorSchedule& schedule = env->schedule();
  const std::vector<int>& counts = env->passengers().counts();
  ASSERT_NE(counts, std::vector<int>(counts.size(), counts[0]));  // Some stop changes the load.
  for (int k = 1; k <= kEpisodeSteps; ++k) {
    const StepResult step = StepOrDie(*env, Torque(0));
    const double t = k * kDt;
    for (int i = 1; i < 5; ++i) {
      if (t >= schedule.BoardingTime(i) + 0.5 - 1e-9 && t < schedule.DepartureTime(i) + 1e-9) {
        ASSERT_NEAR(step.info.at("load").number_value(), counts[i] * 75.0, 1e-9) << "t " << t;
      }
    }
  }
}

TEST(ElevatorTest, PidVisitsEveryFloorAndSetsTheBaseline) {
  auto env = MakeEnv({{"mode", Value("pid")}});
  const FloorSchedule& schedule = env->schedule();
  double total = 0.0, worst = 0.0, peak_acceleration = 0.0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    ResetOrDie(*env, seed);
    double episode_return = 0.0;
    std::vector<int> samples(5, 0);
    for (int k = 1; k <= kEpisodeSteps; ++k) {
      // The action is ignored in pid mode.
      const StepResult step = StepOrDie(*env, Torque(k % 2 ? 50 : -50));
      episode_return += step.reward;
      peak_acceleration = std::max(peak_acceleration, std::abs(Obs(step.observation, 3)));
      const double t = k * kDt;
      for (int i = 0; i < 5; ++i) {
        if (t < schedule.ArrivalTime(i) || t > schedule.DepartureTime(i)) continue;
        const double error = std::abs(Obs(step.observation, 1) - schedule.Height(i));
        worst = std::max(worst, error);
        ++samples[i];
        EXPECT_LT(error, 0.1) << "seed " << seed << " floor " << i << " t " << t;
      }
    }
    for (int i = 0; i < 5; ++i) EXPECT_GE(samples[i], 40) << "floor " << i;
    std::printf("pid seed %d: return %.3f\n", static_cast<int>(seed), episode_return);
    total += episode_return;
  }
  std::printf(
      "pid baseline: mean return over seeds 0-9 %.3f, worst dwell error %.4f m, peak "
      "acceleration %.3f m/s^2\n",
      total / 10, worst, peak_acceleration);
  EXPECT_NEAR(total / 10, -15.78, 0.05);  // The documented baseline.
  // Pre-torque at the start and passengers crossing one after another keep the ride smooth.
  EXPECT_LT(peak_acceleration, 1.0);
}

TEST(ElevatorTest, TheDrivePreTorquesWithTheHoldingTorque) {
  // Empty, the car is 300 kg lighter than the counterweight; full, 300 kg heavier: holding it
  // takes -+300 g r / N = -+29.43 N m, which the PID commands from its first step on.
  auto env = MakeEnv({{"mode", Value("pid")}});
  for (int passengers : {0, 8}) {
    ResetOrDie(*env, 0, {{"passengers", Value(passengers)}});
    const StepResult step = StepOrDie(*env, Torque(0));
    const double holding = (passengers == 0 ? -1 : 1) * 300 * 9.81 * 0.2 / 20;
    EXPECT_NEAR(step.info.at("pid_torque").number_value(), holding, 0.01) << passengers;
    EXPECT_LT(std::abs(Obs(step.observation, 3)), 0.01) << passengers;
  }
}

TEST(ElevatorTest, PidAndResidualModes) {
  auto pid = MakeEnv({{"mode", Value("pid")}});
  auto residual = MakeEnv({{"mode", Value("residual")}});
  auto agent = MakeEnv();
  ResetOrDie(*pid, 4);
  ResetOrDie(*residual, 4);
  ResetOrDie(*agent, 4);
  for (int k = 0; k < 250; ++k) {
    const StepResult p = StepOrDie(*pid, Torque(-50));
    // The agent replaying the PID's commands follows it exactly; so does residual with 0.
    const StepResult a = StepOrDie(*agent, Torque(p.info.at("torque").number_value()));
    const StepResult r = StepOrDie(*residual, Torque(0));
    ASSERT_EQ(p.info.at("torque").number_value(), p.info.at("pid_torque").number_value());
    ASSERT_EQ(r.observation, p.observation) << k;
    ASSERT_NEAR(Obs(a.observation, 1), Obs(p.observation, 1), 1e-6) << k;
  }
  // A residual is added to the PID torque and the sum clipped.
  const StepResult r = StepOrDie(*residual, Torque(10));
  EXPECT_DOUBLE_EQ(r.info.at("torque").number_value(),
                   std::clamp(r.info.at("pid_torque").number_value() + 10.0, -50.0, 50.0));
  const StepResult clipped = StepOrDie(*residual, Torque(50));
  EXPECT_LE(clipped.info.at("torque").number_value(), 50.0);

  // action_limit bounds the correction (and, in agent mode, the torque).
  auto small = MakeEnv({{"mode", Value("residual")}, {"action_limit", Value(5.0)}});
  EXPECT_EQ(small->action_space(), Space::Box(-5, 5, {1}));
  EXPECT_EQ(TryMake({{"action_limit", Value(60.0)}}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ElevatorTest, RewardWithAndWithoutTheAccelerationPenalty) {
  auto plain = MakeEnv();
  auto penalised =
      MakeEnv({{"acceleration_penalty", Value(10.0)}, {"acceleration_limit", Value(1.0)}});
  const Struct empty = {{"passengers", Value(0)}};
  ResetOrDie(*plain, 2, empty);
  ResetOrDie(*penalised, 2, empty);
  Reduced reduced;
  const double hold = reduced.HoldingTorque(0.0);
  int penalised_steps = 0, free_steps = 0;
  // Full torque accelerates the empty car at 5.6 m/s^2; the holding torque +- 5 N m at 0.35.
  for (double torque : {50.0, hold, hold + 5, -50.0, hold - 5, hold, 50.0}) {
    const StepResult a = StepOrDie(*plain, Torque(torque));
    const StepResult b = StepOrDie(*penalised, Torque(torque));
    ASSERT_EQ(a.observation, b.observation);
    const double error = std::abs(Obs(a.observation, 1) - Obs(a.observation, 0));
    EXPECT_NEAR(a.reward, -10.0 * error, 1e-5);
    const bool over = std::abs(Obs(a.observation, 3)) > 1.0;
    EXPECT_DOUBLE_EQ(b.reward, a.reward - (over ? 10.0 : 0.0));
    (over ? penalised_steps : free_steps)++;
  }
  EXPECT_GT(penalised_steps, 0);
  EXPECT_GT(free_steps, 0);
  // position_weight scales the position term.
  auto weighted = MakeEnv({{"position_weight", Value(1.0)}});
  ResetOrDie(*weighted, 2, empty);
  const StepResult w = StepOrDie(*weighted, Torque(50));
  EXPECT_NEAR(w.reward, -std::abs(Obs(w.observation, 1) - Obs(w.observation, 0)), 1e-6);
}

TEST(ElevatorTest, SameSeedSameTrajectory) {
  auto run = [](uint64_t seed) {
    auto env = MakeEnv({{"mode", Value("residual")}});
    std::vector<StepResult> steps;
    ResetOrDie(*env, seed);
    Rng actions(99);
    for (int k = 0; k < 300; ++k)
      steps.push_back(StepOrDie(*env, env->action_space().Sample(actions)));
    // Resetting the same environment with the seed again replays it too.
    ResetOrDie(*env, seed);
    Rng again(99);
    for (int k = 0; k < 300; ++k) {
      const StepResult s = StepOrDie(*env, env->action_space().Sample(again));
      EXPECT_EQ(s.observation, steps[k].observation);
      EXPECT_EQ(s.reward, steps[k].reward);
    }
    return steps;
  };
  const std::vector<StepResult> a = run(11);
  const std::vector<StepResult> b = run(11);
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].observation, b[k].observation) << k;
    ASSERT_EQ(a[k].reward, b[k].reward) << k;
    ASSERT_EQ(a[k].info, b[k].info) << k;
  }
  // Another seed draws other passengers.
  auto env = MakeEnv();
  ResetOrDie(*env, 11);
  const std::vector<int> counts = env->passengers().counts();
  ResetOrDie(*env, 12);
  EXPECT_NE(env->passengers().counts(), counts);
}

TEST(ElevatorTest, KwargErrorsNameTheKwarg) {
  const std::vector<std::pair<Struct, std::string>> cases = {
      {{{"mode", Value("manual")}}, "mode"},
      {{{"floors", Value(List{})}}, "floors"},
      {{{"floors", Value(List(101, Value(1.0)))}}, "floors"},
      {{{"floors", Value(List{Value(0.0), Value(500.0)})}}, "floors"},
      {{{"floor_height", Value(0.5)}}, "floor_height"},
      {{{"dwell_time", Value(-1.0)}}, "dwell_time"},
      {{{"setpoint_profile", Value("ramp")}}, "setpoint_profile"},
      {{{"setpoint_speed", Value(0.0)}}, "setpoint_speed"},
      {{{"capacity", Value(2.5)}}, "capacity"},
      {{{"capacity", Value(21)}}, "capacity"},
      {{{"capacity", Value(20)}, {"gear_ratio", Value(5.0)}}, "gear_ratio"},
      {{{"passenger_mass", Value(-75.0)}}, "passenger_mass"},
      {{{"acceleration_penalty", Value(true)}}, "acceleration_penalty"},
      {{{"pid_kp", Value(-1.0)}}, "pid_kp"},
      {{{"gravity", Value(9.81)}}, "gravity"},
  };
  for (const auto& [kwargs, name] : cases) {
    absl::Status status = TryMake(kwargs).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << name;
    EXPECT_THAT(status.message(), HasSubstr(name)) << status;
  }
  const absl::Status ansi = MakeRegistered({}, "ansi").status();
  EXPECT_EQ(ansi.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(ansi.message(), HasSubstr("Elevator-v0: render_mode 'ansi' is not declared"));
  // Custom sequences are fine, negative floors included.
  auto custom =
      MakeEnv({{"floors", Value(List{Value(-1.0), Value(2.0)})}, {"floor_height", Value(4.0)}});
  EXPECT_EQ(Obs(ResetOrDie(*custom, 0).observation, 1), -4.0);
  EXPECT_EQ(custom->observation_space().high()[0], 8.0);
}

// Refused options change nothing, whether the registry's wrapper refuses them (unknown, not an
// integer, negative) or the environment itself (above this capacity).
TEST(ElevatorTest, RefusedResetChangesNothing) {
  std::unique_ptr<Env> env = *MakeRegistered();
  std::unique_ptr<Env> twin = *MakeRegistered();
  ResetOrDie(*env, 3);
  ResetOrDie(*twin, 3);
  StepOrDie(*env, Torque(10));
  StepOrDie(*twin, Torque(10));
  const std::vector<std::pair<Struct, std::string>> refused = {
      {{{"bogus", Value(1)}},
       "Elevator-v0: unknown reset option 'bogus'; accepted reset options: passengers"},
      {{{"passengers", Value(9)}},
       "Elevator-v0: reset option 'passengers' must be an integer in [0, 8] (the capacity), got 9"},
      {{{"passengers", Value(2.5)}}, "Elevator-v0: reset option 'passengers' must be an int"},
      {{{"passengers", Value("two")}}, "Elevator-v0: reset option 'passengers' must be an int"},
      {{{"passengers", Value(-1)}}, "Elevator-v0: reset option 'passengers' must be >= 0, got -1"},
  };
  for (const auto& [options, message] : refused) {
    absl::Status status = env->Reset(4, options).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(status.message(), HasSubstr(message));
  }
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(StepOrDie(*env, Torque(5)).observation, StepOrDie(*twin, Torque(5)).observation);
  }
}

TEST(ElevatorScheduleTest, TrapezoidAndStepProfiles) {
  const FloorSchedule trapezoid({0, 4, 0, 1, 3}, 3.0, 5.0, 1.0, 0.5, SetpointProfile::kTrapezoid);
  const std::vector<double> arrivals = {0, 19, 38, 48, 61};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(trapezoid.ArrivalTime(i), arrivals[i], 1e-12);
  EXPECT_NEAR(trapezoid.Duration(), 61.0, 1e-12);
  double previous = 0.0, max_speed = 0.0, max_acceleration = 0.0, previous_v = 0.0;
  for (int k = 1; k <= 7000; ++k) {
    const SetpointSample s = trapezoid.At(k * 0.01);
    EXPECT_LT(std::abs(s.position - previous), 0.0100001) << k;  // Continuous, <= 1 m/s.
    max_speed = std::max(max_speed, std::abs(s.velocity));
    max_acceleration = std::max(max_acceleration, std::abs(s.velocity - previous_v) / 0.01);
    previous = s.position;
    previous_v = s.velocity;
  }
  EXPECT_NEAR(max_speed, 1.0, 1e-9);
  EXPECT_NEAR(max_acceleration, 0.5, 1e-6);
  EXPECT_NEAR(trapezoid.At(12.0).position, 6.0, 1e-12);  // 0 -> 12 m: 1 m ramp, 5 s cruise.
  EXPECT_EQ(trapezoid.At(12.0).floor_index, 1);
  EXPECT_EQ(trapezoid.At(20.0).position, 12.0);
  EXPECT_EQ(trapezoid.At(69.0).position, 9.0);
  // 0 -> 1 is 3 m: 2 s up to speed, 1 s cruising, 2 s down.
  EXPECT_NEAR(trapezoid.At(43.0 + 2.5).position, 1.0 + 0.5, 1e-12);

  const FloorSchedule step({0, 4, 0, 1, 3}, 3.0, 5.0, 1.0, 0.5, SetpointProfile::kStep);
  EXPECT_EQ(step.At(4.99).position, 0.0);
  EXPECT_EQ(step.At(5.0).position, 12.0);
  EXPECT_EQ(step.At(5.0).velocity, 0.0);
  EXPECT_EQ(step.At(24.0).position, 0.0);
  EXPECT_EQ(step.ArrivalTime(4), 61.0);  // The trapezoid's timeline.
  // A triangle when the speed is never reached: 1 m at 0.5 m/s^2 takes 2 sqrt(2) s.
  const FloorSchedule triangle({0, 1}, 1.0, 0.0, 5.0, 0.5, SetpointProfile::kTrapezoid);
  EXPECT_NEAR(triangle.ArrivalTime(1), 2 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(triangle.At(std::sqrt(2.0)).position, 0.5, 1e-12);
}

TEST(ElevatorTest, InfoFollowsTheSchedule) {
  auto env = MakeEnv({{"setpoint_profile", Value("step")}, {"mode", Value("pid")}});
  ResetOrDie(*env, 0);
  std::vector<double> targets;
  for (int k = 1; k <= kEpisodeSteps; ++k) {
    const StepResult s = StepOrDie(*env, Torque(0));
    EXPECT_NEAR(s.info.at("time").number_value(), k * kDt, 1e-9);
    const double target = s.info.at("target_floor").number_value();
    if (targets.empty() || targets.back() != target) targets.push_back(target);
    EXPECT_EQ(Obs(s.observation, 0), target * 3.0);  // A step profile sits on floors.
  }
  EXPECT_EQ(targets, (std::vector<double>{0, 4, 0, 1, 3}));
}

TEST(ElevatorTest, BuffersStopTheCarInsideTheObservationBounds) {
  for (double torque : {50.0, -50.0}) {
    auto env = MakeEnv({{"capacity", Value(0)}});
    ResetOrDie(*env, 0);
    StepResult last;
    for (int k = 0; k < 200; ++k) {
      last = StepOrDie(*env, Torque(torque));
      ASSERT_TRUE(env->observation_space().Contains(last.observation))
          << last.observation.DebugString();
    }
    const double stop = torque > 0 ? env->drive().upper_buffer : env->drive().lower_buffer;
    EXPECT_NEAR(Obs(last.observation, 1), stop, 1e-3);
    EXPECT_NEAR(Obs(last.observation, 2), 0.0, 1e-3);
  }
  // Random torques, which bang the car into both buffers, over a whole episode.
  auto env = MakeEnv();
  ResetOrDie(*env, 8);
  Rng actions(8);
  double lowest = 1e9, highest = -1e9;
  for (int k = 0; k < kEpisodeSteps; ++k) {
    const StepResult s = StepOrDie(*env, env->action_space().Sample(actions));
    ASSERT_TRUE(env->observation_space().Contains(s.observation)) << s.observation.DebugString();
    lowest = std::min(lowest, Obs(s.observation, 1));
    highest = std::max(highest, Obs(s.observation, 1));
  }
  std::printf("random torques: car between %.5f and %.5f m (buffers at -1 and 13)\n", lowest,
              highest);
  // Bullet's limit acts once the car has passed it, so the car overruns a buffer by up to its
  // impact speed times the internal step h before the buffer pushes it back: 2.6 mm here at
  // h = 5 ms. The bound allows an impact at 1 m/s: 5 mm.
  const double overrun = 1.0 * ElevatorModel::kInternalTimeStep;
  EXPECT_GT(lowest, -1.0 - overrun);
  EXPECT_LT(highest, 13.0 + overrun);
}

TEST(ElevatorTest, RegisteredEnvTruncatesAt700Steps) {
  Registry registry;
  ASSERT_TRUE(registry.Register(ElevatorSpec(), MakeElevator).ok());
  ASSERT_TRUE(registry.Register(ElevatorDiscreteSpec(), MakeElevatorDiscrete).ok());
  absl::StatusOr<std::unique_ptr<Env>> env =
      registry.Make("ElevatorDiscrete-v0", {{"mode", Value("pid")}});
  ASSERT_TRUE(env.ok()) << env.status();
  ResetOrDie(**env, 0);
  for (int k = 1; k <= kEpisodeSteps; ++k) {
    const StepResult s = StepOrDie(**env, Tensor::Scalar(int64_t{5}));
    ASSERT_FALSE(s.terminated);
    ASSERT_EQ(s.truncated, k == kEpisodeSteps) << k;
  }
  EXPECT_EQ((*env)->Step(Tensor::Scalar(int64_t{5})).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ((*env)->Step(Tensor::Scalar(int64_t{11})).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

// The mean row of the car's pixels, or -1 when none is drawn.
double CarRow(const Tensor& frame) {
  const std::vector<uint8_t>& rgb = frame.values<uint8_t>();
  double sum = 0.0;
  int count = 0;
  for (int y = 0; y < kElevatorFrameHeight; ++y) {
    for (int x = 0; x < kElevatorFrameWidth; ++x) {
      const size_t i = (static_cast<size_t>(y) * kElevatorFrameWidth + x) * 3;
      if (rgb[i] == kElevatorCarColor.r && rgb[i + 1] == kElevatorCarColor.g &&
          rgb[i + 2] == kElevatorCarColor.b) {
        sum += y;
        ++count;
      }
    }
  }
  return count == 0 ? -1.0 : sum / count;
}

int CountColor(const Tensor& frame, Color color) {
  const std::vector<uint8_t>& rgb = frame.values<uint8_t>();
  int count = 0;
  for (size_t i = 0; i < rgb.size(); i += 3) {
    count += rgb[i] == color.r && rgb[i + 1] == color.g && rgb[i + 2] == color.b;
  }
  return count;
}

TEST(ElevatorTest, RenderDrawsTheCarWhereItIs) {
  auto env = MakeEnv({{"mode", Value("pid")}});
  ResetOrDie(*env, 0);
  absl::StatusOr<RenderFrame> first = env->Render();
  ASSERT_TRUE(first.ok()) << first.status();
  const Tensor& frame = std::get<Tensor>(*first);
  EXPECT_EQ(frame.dtype(), DType::kUint8);
  EXPECT_EQ(frame.shape(), (std::vector<int64_t>{400, 600, 3}));
  const double bottom_row = CarRow(frame);
  ASSERT_GT(bottom_row, 0);
  EXPECT_GT(CountColor(frame, kElevatorSetpointColor), 20);
  for (int k = 0; k < 190; ++k) StepOrDie(*env, Torque(0));  // At floor 4 (12 m) by 19 s.
  const Tensor top = std::get<Tensor>(*env->Render());
  const double top_row = CarRow(top);
  ASSERT_GT(top_row, 0);
  std::printf("car's mean pixel row at 0 m: %.1f, at 12 m: %.1f\n", bottom_row, top_row);
  // 12 m at the frame's scale (400 px for about 21 m) is over 200 px up.
  EXPECT_LT(top_row, bottom_row - 200);
}

// As a user makes it: no frame before a Reset, nor from an environment made without a render
// mode; the messages name the id and what to do.
TEST(ElevatorTest, RenderNeedsAResetAndARenderMode) {
  std::unique_ptr<Env> env = *MakeRegistered({}, "rgb_array");
  const absl::Status early = env->Render().status();
  EXPECT_EQ(early.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(early.message(), HasSubstr("Elevator-v0: Render called before Reset"));
  ResetOrDie(*env, 0);
  EXPECT_TRUE(env->Render().ok());
  std::unique_ptr<Env> no_render = *MakeRegistered();
  ResetOrDie(*no_render, 0);
  const absl::Status none = no_render->Render().status();
  EXPECT_EQ(none.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(none.message(), HasSubstr("Elevator-v0: the environment was made without a "
                                        "render_mode"));
  EXPECT_THAT(none.message(), HasSubstr("make it with render_mode one of: rgb_array"));
}

}  // namespace
}  // namespace gymrpc::envs
