#include "envs/physics/pendulum_cart.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "envs/registry.h"

namespace gymrpc::envs {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = PendulumCartEnv::kControlPeriod;

absl::StatusOr<std::unique_ptr<Env>> MakeRaw(const Struct& kwargs) {
  absl::StatusOr<Kwargs> parsed = Kwargs::Parse("PendulumCart-v0", PendulumCartKwargs(), kwargs);
  if (!parsed.ok()) return parsed.status();
  return MakePendulumCart(*parsed);
}

std::unique_ptr<PendulumCartEnv> Make(const Struct& kwargs) {
  absl::StatusOr<std::unique_ptr<Env>> env = MakeRaw(kwargs);
  EXPECT_TRUE(env.ok()) << env.status();
  return std::unique_ptr<PendulumCartEnv>(static_cast<PendulumCartEnv*>(env->release()));
}

// PendulumCart-v0 as a user makes it, through the registry and its wrappers.
absl::StatusOr<std::unique_ptr<Env>> MakeRegistered(const Struct& kwargs,
                                                    const std::string& render_mode = "") {
  static const Registry* registry = [] {
    auto* r = new Registry;
    EXPECT_TRUE(r->Register(PendulumCartSpec(), MakePendulumCart).ok());
    return r;
  }();
  return registry->Make("PendulumCart-v0", kwargs, render_mode);
}

void ResetOk(PendulumCartEnv& env, std::optional<uint64_t> seed, const Struct& options) {
  ASSERT_TRUE(env.Reset(seed, options).ok());
}

Tensor Force(double f) { return Tensor(DType::kFloat32, {1}, std::vector<float>{float(f)}); }

double Number(const Struct& info, const char* key) { return info.at(key).number_value(); }

// One episode's summary.
struct Episode {
  int steps = 0;
  bool terminated = false;
  double total_reward = 0.0;
  double max_abs_angle = 0.0;
  double max_abs_x = 0.0;
  double rms_error = 0.0;
  int pushes = 0;
};

Episode RunEpisode(PendulumCartEnv& env, uint64_t seed, int max_steps = 1500, double action = 0.0) {
  Episode run;
  EXPECT_TRUE(env.Reset(seed, {}).ok());
  double sum_squared = 0.0;
  double previous_disturbance = 0.0;
  for (int t = 0; t < max_steps; ++t) {
    StepResult r = *env.Step(Force(action));
    const PendulumCartState s = env.state();
    const double error = s.x - Number(r.info, "target");
    sum_squared += error * error;
    run.max_abs_angle = std::max(run.max_abs_angle, std::abs(s.theta));
    run.max_abs_x = std::max(run.max_abs_x, std::abs(s.x));
    run.total_reward += r.reward;
    const double disturbance = Number(r.info, "disturbance");
    if (disturbance != 0.0 && previous_disturbance == 0.0) ++run.pushes;
    previous_disturbance = disturbance;
    ++run.steps;
    if (r.terminated) {
      run.terminated = true;
      break;
    }
  }
  run.rms_error = std::sqrt(sum_squared / run.steps);
  return run;
}

// ---- The closed-form reference: a cart (mass M) carrying a uniform rod (mass m_r, length L)
// with a point mass m_t at its tip, angle theta from upright (+ towards +x), force F on the cart
// and a horizontal force D on the tip. With m_p = m_r + m_t, S = m_r L / 2 + m_t L (the pole's
// first moment about the hinge) and J = m_r L^2 / 3 + m_t L^2 (its inertia about the hinge),
// Lagrange's equations are
//   (M + m_p) x'' + S cos(theta) theta'' - S sin(theta) theta'^2 = F + D
//   S cos(theta) x'' + J theta'' - g S sin(theta)                = D L cos(theta)
// (D's generalised forces: D on x, D L cos(theta) on theta), solved here for x'' and theta''.
struct RefState {
  double x, x_dot, theta, theta_dot;
};

RefState Derivative(const PendulumCartParams& p, const RefState& s, double f, double d) {
  const double mp = p.rod_mass + p.tip_mass;
  const double first_moment = p.rod_mass * p.pole_length / 2 + p.tip_mass * p.pole_length;
  const double inertia =
      p.rod_mass * p.pole_length * p.pole_length / 3 + p.tip_mass * p.pole_length * p.pole_length;
  const double c = std::cos(s.theta);
  const double sn = std::sin(s.theta);
  const double a11 = p.cart_mass + mp, a12 = first_moment * c, a22 = inertia;
  const double b1 = f + d + first_moment * sn * s.theta_dot * s.theta_dot;
  const double b2 = p.gravity * first_moment * sn + d * p.pole_length * c;
  const double det = a11 * a22 - a12 * a12;
  return {s.x_dot, (b1 * a22 - a12 * b2) / det, s.theta_dot, (a11 * b2 - a12 * b1) / det};
}

RefState Axpy(const RefState& s, const RefState& k, double h) {
  return {s.x + h * k.x, s.x_dot + h * k.x_dot, s.theta + h * k.theta,
          s.theta_dot + h * k.theta_dot};
}

// Classic RK4 over `duration` in steps of `h`, forces held.
RefState Integrate(const PendulumCartParams& p, RefState s, double f, double d, double duration,
                   double h) {
  const int n = static_cast<int>(std::lround(duration / h));
  for (int i = 0; i < n; ++i) {
    const RefState k1 = Derivative(p, s, f, d);
    const RefState k2 = Derivative(p, Axpy(s, k1, h / 2), f, d);
    const RefState k3 = Derivative(p, Axpy(s, k2, h / 2), f, d);
    const RefState k4 = Derivative(p, Axpy(s, k3, h), f, d);
    s = {s.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
         s.x_dot + h / 6 * (k1.x_dot + 2 * k2.x_dot + 2 * k3.x_dot + k4.x_dot),
         s.theta + h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta),
         s.theta_dot + h / 6 * (k1.theta_dot + 2 * k2.theta_dot + 2 * k3.theta_dot + k4.theta_dot)};
  }
  return s;
}

struct Deviation {
  double x = 0, x_dot = 0, theta = 0, theta_dot = 0;
};

// Bullet against the reference for 1 s from a tilted, moving start: a varying cart force and a
// 20 N push on the tip from 0.2 s to 0.3 s; the pole falls to ~2.5 rad, well into the nonlinear
// range.
Deviation CompareWithReference(double internal_time_step) {
  PendulumCartParams p;
  p.internal_time_step = internal_time_step;
  PendulumCartModel model(p);
  RefState ref{0.0, 0.3, 0.2, -0.5};
  model.SetState({ref.x, ref.x_dot, ref.theta, ref.theta_dot});
  Deviation dev;
  for (int k = 0; k < 50; ++k) {
    const double f = 5.0 * std::sin(0.1 * k);
    const double d = (k >= 10 && k < 15) ? 20.0 : 0.0;
    model.Step(kDt, f, d);
    ref = Integrate(p, ref, f, d, kDt, 1e-5);
    const PendulumCartState s = model.State();
    dev.x = std::max(dev.x, std::abs(s.x - ref.x));
    dev.x_dot = std::max(dev.x_dot, std::abs(s.x_dot - ref.x_dot));
    dev.theta = std::max(dev.theta, std::abs(s.theta - ref.theta));
    dev.theta_dot = std::max(dev.theta_dot, std::abs(s.theta_dot - ref.theta_dot));
  }
  std::printf(
      "[measured] internal step %g s: max |dx| %.2e m, |dx'| %.2e m/s, |dtheta| %.2e "
      "rad, |dtheta'| %.2e rad/s\n",
      internal_time_step, dev.x, dev.x_dot, dev.theta, dev.theta_dot);
  return dev;
}

TEST(PendulumCartModelTest, BulletAgreesWithClosedFormEquations) {
  // Bullet integrates semi-implicitly (velocities, then positions with the new velocities), a
  // first-order method: its error over 1 s is about c * dt, with c set by the motion's
  // accelerations (up to ~30 rad/s^2 here). At 1 ms it stays below 0.02 rad and 0.01 m; a
  // modelling error (a wrong inertia, sign or lever arm) would be of order 0.1-1.
  const Deviation fine = CompareWithReference(0.001);
  EXPECT_LT(fine.x, 0.01);
  EXPECT_LT(fine.x_dot, 0.02);
  EXPECT_LT(fine.theta, 0.02);
  EXPECT_LT(fine.theta_dot, 0.05);
  // And it is discretisation error: halving the step halves it (first order), which a
  // difference in the equations would not do.
  const Deviation finer = CompareWithReference(0.0005);
  EXPECT_NEAR(fine.theta / finer.theta, 2.0, 0.3);
  EXPECT_NEAR(fine.x / finer.x, 2.0, 0.3);
  // The env's internal step, 10 ms, is still in that first-order range: ten times the step,
  // ten times the error (0.09 rad by the end of this fall to 2.5 rad). Under control the error
  // is far smaller (OneControlStepUnderThePidMatchesClosedFormEquations).
  const double env_step = PendulumCartParams{}.internal_time_step;
  ASSERT_EQ(env_step, 0.01);
  const Deviation coarse = CompareWithReference(env_step);
  EXPECT_NEAR(coarse.theta / fine.theta, 10.0, 1.0);
  EXPECT_NEAR(coarse.x / fine.x, 10.0, 1.0);
}

// The env's own steps against the closed form: from the state Bullet reached, one control step
// with the force and push the env applied, integrated exactly (RK4 at 10 us), through a PID
// episode with pushes. Semi-implicit Euler's positions lead the exact ones by 0.5 h (v - v0)
// over a step: at h = 10 ms and the PID's speed changes of up to ~0.5 (m/s, rad/s) per control
// step, a few millimetres, against the reward band's 0.1 rad and 0.25 m.
TEST(PendulumCartModelTest, OneControlStepUnderThePidMatchesClosedFormEquations) {
  auto env = Make({{"mode", "pid"}});
  const PendulumCartParams& p = env->config().physics;
  ResetOk(*env, 0, {});
  Deviation dev;
  for (int t = 0; t < 1500; ++t) {
    const PendulumCartState before = env->state();
    const StepResult r = *env->Step(Force(0));
    ASSERT_FALSE(r.terminated);
    const RefState ref =
        Integrate(p, {before.x, before.x_dot, before.theta, before.theta_dot},
                  Number(r.info, "applied_force"), Number(r.info, "disturbance"), kDt, 1e-5);
    const PendulumCartState s = env->state();
    dev.x = std::max(dev.x, std::abs(s.x - ref.x));
    dev.x_dot = std::max(dev.x_dot, std::abs(s.x_dot - ref.x_dot));
    dev.theta = std::max(dev.theta, std::abs(s.theta - ref.theta));
    dev.theta_dot = std::max(dev.theta_dot, std::abs(s.theta_dot - ref.theta_dot));
  }
  std::printf(
      "[measured] one control step under the pid: max |dx| %.2e m, |dx'| %.2e m/s, |dtheta| "
      "%.2e rad, |dtheta'| %.2e rad/s\n",
      dev.x, dev.x_dot, dev.theta, dev.theta_dot);
  EXPECT_LT(dev.x, 5e-3);
  EXPECT_LT(dev.x_dot, 5e-3);
  EXPECT_LT(dev.theta, 5e-3);
  EXPECT_LT(dev.theta_dot, 5e-3);
}

TEST(PendulumCartModelTest, SignConventions) {
  PendulumCartModel model(PendulumCartParams{});
  model.SetState({0, 0, 0, 0});
  model.Step(0.1, 10.0, 0.0);  // Push the cart towards +x: the pole falls back, towards -x.
  EXPECT_GT(model.State().x, 0.0);
  EXPECT_LT(model.State().theta, 0.0);
  model.SetState({0, 0, 0, 0});
  model.Step(0.1, 0.0, 10.0);  // Push the tip towards +x: the pole leans towards +x.
  EXPECT_GT(model.State().theta, 0.0);
  model.SetState({0, 0, 0.1, 0});
  model.Step(0.1, 0.0, 0.0);  // Gravity makes a lean grow.
  EXPECT_GT(model.State().theta, 0.1);
}

// ---- The built-in PID.

class PidHoldsTest : public ::testing::TestWithParam<const char*> {};

TEST_P(PidHoldsTest, HoldsThePoleThroughThePushesAndFollowsTheTarget) {
  auto env = Make({{"mode", "pid"}, {"target", GetParam()}});
  const double limit = env->config().angle_limit;
  double worst_rms = 0.0, worst_angle = 0.0, worst_x = 0.0, mean_rms = 0.0;
  const int seeds = 8;
  for (uint64_t seed = 0; seed < seeds; ++seed) {
    const Episode run = RunEpisode(*env, seed);
    EXPECT_FALSE(run.terminated) << "seed " << seed;
    EXPECT_EQ(run.steps, 1500);
    EXPECT_LT(run.max_abs_angle, limit);
    EXPECT_GE(run.pushes, 6) << "30 s of pushes every 1.5-4.5 s";
    worst_rms = std::max(worst_rms, run.rms_error);
    worst_angle = std::max(worst_angle, run.max_abs_angle);
    worst_x = std::max(worst_x, run.max_abs_x);
    mean_rms += run.rms_error / seeds;
  }
  std::printf(
      "[measured] pid, target %s, %d seeds: RMS position error mean %.3f m, worst %.3f "
      "m; max |angle| %.3f rad (%.1f deg); max |x| %.2f m\n",
      GetParam(), seeds, mean_rms, worst_rms, worst_angle, worst_angle * 180 / std::numbers::pi,
      worst_x);
  EXPECT_LT(worst_angle, 0.4);  // 23 degrees, against the 45 degree limit.
  EXPECT_LT(worst_x, 2.6);      // The rail ends at 3 m.
  // A square target jumps 2 m every 5 s, so its error is mostly the response to the jumps.
  const double rms_bound = std::string(GetParam()) == "square" ? 1.0 : 0.4;
  EXPECT_LT(worst_rms, rms_bound);
}

INSTANTIATE_TEST_SUITE_P(Targets, PidHoldsTest, ::testing::Values("sine", "square", "fixed"));

TEST(PendulumCartTest, PidFollowsASineWithASmallLagWithoutPushes) {
  auto env = Make({{"mode", "pid"}, {"disturbance_force", 0.0}});
  const Episode run = RunEpisode(*env, 1);
  std::printf("[measured] pid, sine, no pushes: RMS position error %.3f m, max |angle| %.3f\n",
              run.rms_error, run.max_abs_angle);
  EXPECT_FALSE(run.terminated);
  EXPECT_LT(run.rms_error, 0.2);
  EXPECT_GT(run.rms_error, 0.01);  // The PID's small lag is real: room for an agent.
}

TEST(PendulumCartTest, PidBandBaseline) {
  auto env = Make({{"mode", "pid"}});
  double mean = 0.0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const Episode run = RunEpisode(*env, seed);
    EXPECT_FALSE(run.terminated);
    std::printf("[measured] pid band return, seed %d: %.0f\n", static_cast<int>(seed),
                run.total_reward);
    mean += run.total_reward / 10;
  }
  std::printf("[measured] pid band return, mean over seeds 0-9: %.1f of 1500\n", mean);
  EXPECT_GT(mean, 600);
  EXPECT_LT(mean, 1500);
}

TEST(PendulumCartTest, AgentWithZeroForceLetsThePoleFall) {
  auto env = Make({{"mode", "agent"}, {"disturbance_force", 0.0}});
  for (uint64_t seed = 0; seed < 3; ++seed) {
    const Episode run = RunEpisode(*env, seed);
    EXPECT_TRUE(run.terminated);
    EXPECT_GT(run.max_abs_angle, env->config().angle_limit);
    EXPECT_LT(run.steps, 250) << "an unstable pole falls within seconds";
    std::printf("[measured] agent, zero force, seed %d: falls after %d steps\n",
                static_cast<int>(seed), run.steps);
  }
  // Exactly upright and at rest it stays up (no push, no force): the fall is physics, not noise.
  ASSERT_TRUE(env->Reset(0, {{"initial_angle", 0.0}, {"initial_angular_velocity", 0.0}}).ok());
  for (int t = 0; t < 100; ++t) ASSERT_FALSE(env->Step(Force(0)).value().terminated);
  EXPECT_EQ(env->state().theta, 0.0);
}

TEST(PendulumCartTest, ResidualWithZeroAgentForceEqualsPid) {
  auto pid = Make({{"mode", "pid"}, {"target", "square"}});
  auto residual = Make({{"mode", "residual"}, {"target", "square"}});
  ResetResult a = *pid->Reset(7, {});
  ResetResult b = *residual->Reset(7, {});
  EXPECT_EQ(a.observation, b.observation);
  for (int t = 0; t < 1500; ++t) {
    StepResult sa = *pid->Step(Force(0));
    StepResult sb = *residual->Step(Force(0));
    ASSERT_EQ(sa.observation, sb.observation) << "step " << t;
    ASSERT_EQ(sa.reward, sb.reward);
    ASSERT_EQ(sa.info, sb.info);
  }
  // With an agent force the sum is applied, clamped to the actuator limit.
  ResetOk(*residual, 7, {});
  for (double agent : {3.0, -50.0, 50.0}) {
    StepResult r = *residual->Step(Force(agent));
    EXPECT_DOUBLE_EQ(Number(r.info, "applied_force"),
                     std::clamp(Number(r.info, "pid_force") + agent, -50.0, 50.0));
  }
  // In "pid" mode the action is ignored.
  ResetOk(*pid, 7, {});
  StepResult p = *pid->Step(Force(40));
  EXPECT_EQ(Number(p.info, "applied_force"), Number(p.info, "pid_force"));
}

// The disturbance schedule predicted from the documented draws: Rng(seed) draws the initial
// angle and angular velocity, then the first gap; each push draws its sign (random only), then
// the next gap. Starts are rounded to steps; a push lasts 5 steps.
std::vector<double> PredictedDisturbance(uint64_t seed, const std::string& sign_mode, int steps) {
  Rng rng(seed);
  rng.Uniform(-0.05, 0.05);
  rng.Uniform(-0.05, 0.05);
  std::vector<double> force(steps, 0.0);
  double start = rng.Uniform(1.5, 4.5);
  for (int push = 0;; ++push) {
    const int64_t k = std::llround(start / kDt);
    if (k >= steps) break;
    double sign = 1.0;
    if (sign_mode == "random") sign = rng.Uniform() < 0.5 ? 1.0 : -1.0;
    if (sign_mode == "alternate" && push % 2 == 1) sign = -1.0;
    for (int64_t i = k; i < std::min<int64_t>(k + 5, steps); ++i) force[i] = 20.0 * sign;
    start += rng.Uniform(1.5, 4.5);
  }
  return force;
}

TEST(PendulumCartTest, DisturbanceHappensAtTheSeededTimes) {
  for (const char* sign : {"random", "positive", "alternate"}) {
    auto env = Make({{"mode", "pid"}, {"disturbance_sign", sign}});
    for (uint64_t seed : {3, 11}) {
      const std::vector<double> expected = PredictedDisturbance(seed, sign, 1500);
      ResetOk(*env, seed, {});
      std::vector<double> seen;
      for (int t = 0; t < 1500; ++t)
        seen.push_back(Number(env->Step(Force(0))->info, "disturbance"));
      EXPECT_EQ(seen, expected) << sign << " seed " << seed;
      const auto negative = std::count_if(seen.begin(), seen.end(), [](double f) { return f < 0; });
      if (std::string(sign) == "positive") {
        EXPECT_EQ(negative, 0);
      } else {
        EXPECT_GT(negative, 0);
      }
    }
  }
  // Magnitude 0 disables it.
  auto quiet = Make({{"mode", "pid"}, {"disturbance_force", 0.0}});
  ResetOk(*quiet, 3, {});
  for (int t = 0; t < 1500; ++t) ASSERT_EQ(Number(quiet->Step(Force(0))->info, "disturbance"), 0);
  // Without jitter the pushes are periodic: steps 150-154, 300-304, ...
  auto periodic = Make({{"mode", "pid"}, {"disturbance_jitter", 0.0}, {"disturbance_force", 5.0}});
  ResetOk(*periodic, 0, {});
  for (int t = 0; t < 600; ++t) {
    const double f = std::abs(Number(periodic->Step(Force(0))->info, "disturbance"));
    ASSERT_EQ(f, t >= 150 && t % 150 < 5 ? 5.0 : 0.0) << "step " << t;
  }
}

TEST(PendulumCartTest, DisturbancePushesTheTip) {
  // The same start with and without a push: the push leans the pole its way.
  auto env = Make({{"mode", "agent"},
                   {"disturbance_sign", "positive"},
                   {"disturbance_jitter", 0.0},
                   {"disturbance_interval", 0.2}});
  auto quiet = Make({{"mode", "agent"}, {"disturbance_force", 0.0}});
  const Struct upright = {{"initial_angle", 0.0}, {"initial_angular_velocity", 0.0}};
  ResetOk(*env, 0, upright);
  ResetOk(*quiet, 0, upright);
  for (int t = 0; t < 15; ++t) {
    ASSERT_TRUE(env->Step(Force(0)).ok());
    ASSERT_TRUE(quiet->Step(Force(0)).ok());
  }
  EXPECT_EQ(quiet->state().theta, 0.0);
  EXPECT_GT(env->state().theta, 0.05);
}

TEST(PendulumCartTest, BandRewardAsDocumented) {
  auto env = Make({{"mode", "pid"}, {"band_angle", 0.05}, {"band_position", 0.2}});
  ResetOk(*env, 5, {});
  int ones = 0, zeros = 0;
  for (int t = 0; t < 1500; ++t) {
    StepResult r = *env->Step(Force(0));
    const PendulumCartState s = env->state();
    const bool inside =
        std::abs(s.theta) <= 0.05 && std::abs(s.x - Number(r.info, "target")) <= 0.2;
    ASSERT_EQ(r.reward, inside ? 1.0 : 0.0) << "step " << t;
    (inside ? ones : zeros)++;
  }
  EXPECT_GT(ones, 0);
  EXPECT_GT(zeros, 0);  // Both branches were exercised.
}

TEST(PendulumCartTest, TrackingRewardAsDocumented) {
  auto env = Make({{"mode", "residual"},
                   {"reward", "tracking"},
                   {"tracking_angle_weight", 2.0},
                   {"tracking_position_weight", 3.0},
                   {"tracking_force_weight", 0.5},
                   {"tracking_termination_penalty", 40.0}});
  ResetOk(*env, 2, {});
  Rng actions(9);
  for (int t = 0; t < 200; ++t) {
    StepResult r = *env->Step(env->action_space().Sample(actions));
    const PendulumCartState s = env->state();
    const double e = s.x - Number(r.info, "target");
    const double u = Number(r.info, "applied_force") / 50.0;
    const double expected =
        -(2.0 * s.theta * s.theta + 3.0 * e * e + 0.5 * u * u) - (r.terminated ? 40.0 : 0.0);
    ASSERT_NEAR(r.reward, expected, 1e-12) << "step " << t;
    if (r.terminated) break;
  }
  // A fall pays the termination penalty.
  auto falling = Make({{"mode", "agent"}, {"reward", "tracking"}});
  ResetOk(*falling, 0, {{"initial_angle", 0.5}});
  StepResult r;
  do r = *falling->Step(Force(0));
  while (!r.terminated);
  EXPECT_LT(r.reward, -100.0);
  EXPECT_GT(r.reward, -101.0);
}

TEST(PendulumCartTest, ObservationAsDocumented) {
  auto env = Make({{"mode", "pid"}, {"target", "sine"}});
  ResetResult reset = *env->Reset(4, {{"initial_angle", 0.03}});
  EXPECT_TRUE(env->observation_space().Contains(reset.observation));
  EXPECT_FLOAT_EQ(reset.observation.values<float>()[0], 0.03f);
  EXPECT_EQ(reset.observation.values<float>()[2], 0.0f);  // At the target.
  EXPECT_FLOAT_EQ(reset.observation.values<float>()[5], 2 * std::numbers::pi / 10);
  const double pi32 = static_cast<float>(std::numbers::pi);  // Box bounds are float32.
  EXPECT_EQ(env->observation_space().low(),
            (std::vector<double>{-pi32, -20.0, -6.0, -20.0, -3.0, -20.0}));
  EXPECT_EQ(env->observation_space().high(),
            (std::vector<double>{pi32, 20.0, 6.0, 20.0, 3.0, 20.0}));
  EXPECT_EQ(env->observation_space().dtype(), DType::kFloat32);
  for (int t = 0; t < 300; ++t) {
    StepResult r = *env->Step(Force(0));
    ASSERT_TRUE(env->observation_space().Contains(r.observation));
    const PendulumCartState s = env->state();
    const std::vector<float>& o = r.observation.values<float>();
    const double target = Number(r.info, "target");
    const double time = (t + 1) * kDt;
    ASSERT_EQ(o[0], float(s.theta));
    ASSERT_EQ(o[1], float(s.theta_dot));
    ASSERT_EQ(o[2], float(s.x - target));
    ASSERT_EQ(o[3], float(s.x_dot));
    ASSERT_EQ(o[4], float(target));
    ASSERT_NEAR(target, std::sin(2 * std::numbers::pi * time / 10), 1e-12);
    ASSERT_FLOAT_EQ(o[5],
                    float(2 * std::numbers::pi / 10 * std::cos(2 * std::numbers::pi * time / 10)));
  }
  // Square: +A for the first half period, then -A; fixed: 0.
  auto square = Make(
      {{"target", "square"}, {"target_amplitude", 0.5}, {"target_period", 2.0}, {"mode", "pid"}});
  EXPECT_EQ(Number(square->Reset(0, {})->info, "target"), 0.5);
  for (int t = 1; t <= 100; ++t) {
    const double expected = std::fmod(t * kDt, 2.0) < 1.0 ? 0.5 : -0.5;
    ASSERT_EQ(Number(square->Step(Force(0))->info, "target"), expected) << t;
  }
}

TEST(PendulumCartTest, LeavingTheRailTerminates) {
  auto env = Make({{"mode", "agent"},
                   {"disturbance_force", 0.0},
                   {"rail_length", 1.0},
                   {"target_amplitude", 0.2},
                   {"target", "fixed"},
                   {"angle_limit", 1.5}});
  ResetOk(*env, 0, {{"initial_angle", 0.0}, {"initial_angular_velocity", 0.0}});
  StepResult r;
  int steps = 0;
  do {
    r = *env->Step(Force(50));
    ++steps;
  } while (!r.terminated && steps < 100);
  EXPECT_TRUE(r.terminated);
  EXPECT_GT(env->state().x, 0.5);
  EXPECT_LT(std::abs(env->state().theta), 1.5);  // The rail, not the angle, ended it.
}

TEST(PendulumCartTest, SameSeedSameTrajectory) {
  auto run = [](PendulumCartEnv& env, uint64_t seed) {
    std::vector<Tensor> observations{env.Reset(seed, {})->observation};
    Rng actions(seed);
    for (int t = 0; t < 400; ++t) {
      StepResult r = *env.Step(env.action_space().Sample(actions));
      observations.push_back(r.observation);
      if (r.terminated) break;
    }
    return observations;
  };
  auto a = Make({{"mode", "residual"}});
  auto b = Make({{"mode", "residual"}});
  const auto first = run(*a, 42);
  run(*a, 5);  // Another episode in between changes nothing.
  EXPECT_EQ(run(*a, 42), first);
  EXPECT_EQ(run(*b, 42), first);
  EXPECT_NE(run(*b, 43), first);
}

TEST(PendulumCartTest, KwargErrorsNameTheKwarg) {
  struct Case {
    Struct kwargs;
    const char* needle;
  };
  const std::vector<Case> cases = {
      {{{"mass", 1.0}}, "unknown kwarg 'mass'"},
      {{{"mode", "manual"}}, "'mode' must be one of agent, pid, residual"},
      {{{"max_force", -1.0}}, "'max_force'"},
      {{{"tip_mass", 0.0}}, "'tip_mass'"},
      {{{"angle_limit", 2.0}}, "'angle_limit'"},
      {{{"target", "triangle"}}, "'target'"},
      {{{"disturbance_sign", "up"}}, "'disturbance_sign'"},
      {{{"disturbance_jitter", 1.5}}, "'disturbance_jitter'"},
      {{{"reward", "dense"}}, "'reward'"},
      {{{"target_amplitude", 3.0}}, "'target_amplitude' must be below rail_length / 2 = 3"},
      {{{"disturbance_interval", 0.1}, {"disturbance_jitter", 0.5}},
       "'disturbance_interval' * (1 - 'disturbance_jitter')"},
      {{{"initial_angle_range", 0.2}, {"angle_limit", 0.1}}, "'initial_angle_range'"},
  };
  for (const Case& c : cases) {
    absl::StatusOr<std::unique_ptr<Env>> env = MakeRaw(c.kwargs);
    ASSERT_FALSE(env.ok()) << c.needle;
    EXPECT_EQ(env.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(env.status().message(), HasSubstr(c.needle));
  }
  const absl::Status human = MakeRegistered({}, "human").status();
  EXPECT_EQ(human.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(human.message(), HasSubstr("PendulumCart-v0: render_mode 'human' is not declared"));
  // The same disturbance settings are fine when the disturbance is off.
  EXPECT_TRUE(MakeRaw({{"disturbance_interval", 0.1}, {"disturbance_force", 0.0}}).ok());
}

TEST(PendulumCartTest, ResetOptions) {
  std::unique_ptr<Env> registered = *MakeRegistered({{"mode", "pid"}});
  EXPECT_THAT(registered->Reset(1, {{"angle", 0.1}}).status().message(),
              HasSubstr("PendulumCart-v0: unknown reset option 'angle'; accepted reset options: "
                        "initial_angle, initial_angular_velocity"));
  EXPECT_THAT(registered->Reset(1, {{"initial_angle", 1.0}}).status().message(),
              HasSubstr("PendulumCart-v0: reset option 'initial_angle' must be inside"));
  EXPECT_THAT(registered->Reset(1, {{"initial_angular_velocity", "fast"}}).status().message(),
              HasSubstr("PendulumCart-v0: reset option 'initial_angular_velocity' must be a "
                        "double"));
  EXPECT_THAT(registered->Reset(1, {{"initial_angle", Value()}}).status().message(),
              HasSubstr("reset option 'initial_angle' must be a double, got null"));
  // A refused reset did not reseed: the generator goes on as if it never happened, whether the
  // wrapper refused the options or the environment did.
  std::unique_ptr<Env> fresh = *MakeRegistered({{"mode", "pid"}});
  ASSERT_TRUE(registered->Reset(1, {}).ok());
  ASSERT_TRUE(fresh->Reset(1, {}).ok());
  EXPECT_FALSE(registered->Reset(std::nullopt, {{"nope", 1.0}}).ok());
  EXPECT_FALSE(registered->Reset(std::nullopt, {{"initial_angle", -1.0}}).ok());
  EXPECT_EQ(registered->Reset(std::nullopt, {})->observation,
            fresh->Reset(std::nullopt, {})->observation);
  auto env = Make({{"mode", "pid"}});
  // The options replace the draws, which still happen: the pushes stay the seed's.
  ResetResult r = *env->Reset(3, {{"initial_angle", -0.2}, {"initial_angular_velocity", 0.4}});
  EXPECT_EQ(env->state().theta, -0.2);
  EXPECT_EQ(env->state().theta_dot, 0.4);
  EXPECT_EQ(r.info.at("disturbance").number_value(), 0.0);
  const std::vector<double> expected = PredictedDisturbance(3, "random", 1500);
  for (int t = 0; t < 1500; ++t) {
    ASSERT_EQ(Number(env->Step(Force(0))->info, "disturbance"), expected[t]) << t;
  }
}

TEST(PendulumCartTest, RegisteredWithTimeLimit) {
  Registry registry;
  ASSERT_TRUE(registry.Register(PendulumCartSpec(), MakePendulumCart).ok());
  auto env = registry.Make("PendulumCart-v0", {{"mode", "pid"}});
  ASSERT_TRUE(env.ok()) << env.status();
  EXPECT_EQ((*env)->action_space().low(), std::vector<double>{-50.0});
  EXPECT_EQ((*env)->action_space().high(), std::vector<double>{50.0});
  EXPECT_EQ((*env)->action_space().shape(), std::vector<int64_t>{1});
  ASSERT_TRUE((*env)->Reset(0, {}).ok());
  EXPECT_FALSE((*env)->Step(Force(60)).ok()) << "outside the action space, even in pid mode";
  StepResult r;
  int steps = 0;
  do {
    r = *(*env)->Step(Force(0));
    ++steps;
  } while (!r.terminated && !r.truncated);
  EXPECT_EQ(steps, 1500);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
}

int CountColor(const Tensor& frame, uint8_t r, uint8_t g, uint8_t b) {
  const std::vector<uint8_t>& v = frame.values<uint8_t>();
  int n = 0;
  for (size_t i = 0; i + 2 < v.size(); i += 3) n += v[i] == r && v[i + 1] == g && v[i + 2] == b;
  return n;
}

TEST(PendulumCartTest, RenderShowsTheScene) {
  auto env = Make({{"mode", "pid"}, {"disturbance_jitter", 0.0}, {"disturbance_interval", 1.0}});
  ResetOk(*env, 0, {});
  int frames_with_arrow = 0;
  for (int t = 0; t < 120; ++t) {
    StepResult r = *env->Step(Force(0));
    const Tensor frame = std::get<Tensor>(*env->Render());
    ASSERT_EQ(frame.shape(), (std::vector<int64_t>{400, 600, 3}));
    ASSERT_EQ(frame.dtype(), DType::kUint8);
    const bool pushing = Number(r.info, "disturbance") != 0.0;
    const int red = CountColor(frame, 220, 30, 30);
    ASSERT_EQ(red > 0, pushing) << "step " << t << ": " << red << " arrow pixels";
    frames_with_arrow += pushing;
    EXPECT_GT(CountColor(frame, 40, 70, 160), 500) << "the cart";
    EXPECT_GT(CountColor(frame, 30, 160, 60), 50) << "the target marker";
    EXPECT_GT(CountColor(frame, 60, 60, 60), 100) << "the tip mass";
  }
  EXPECT_EQ(frames_with_arrow, 10);  // Pushes at steps 50-54 and 100-104.
}

// As a user makes it: no frame before a Reset, nor from an environment made without a render
// mode; the messages name the id and what to do.
TEST(PendulumCartTest, RenderNeedsAResetAndARenderMode) {
  std::unique_ptr<Env> env = *MakeRegistered({}, "rgb_array");
  const absl::Status early = env->Render().status();
  EXPECT_EQ(early.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(early.message(), HasSubstr("PendulumCart-v0: Render called before Reset"));
  ASSERT_TRUE(env->Reset(0, {}).ok());
  EXPECT_TRUE(env->Render().ok());
  std::unique_ptr<Env> no_render = *MakeRegistered({});
  ASSERT_TRUE(no_render->Reset(0, {}).ok());
  const absl::Status none = no_render->Render().status();
  EXPECT_EQ(none.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(none.message(), HasSubstr("PendulumCart-v0: the environment was made without a "
                                        "render_mode"));
  EXPECT_THAT(none.message(), HasSubstr("make it with render_mode one of: rgb_array"));
}

}  // namespace
}  // namespace gymrpc::envs
