#include "envs/physics/cart_pole.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "common/rng.h"
#include "envs/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gymrpc::envs {
namespace {

using ::testing::HasSubstr;

constexpr double kThetaThreshold = 12 * 2 * std::numbers::pi / 360;

std::unique_ptr<CartPoleEnv> MakeEnv(const Struct& kwargs = {}) {
  absl::StatusOr<Kwargs> parsed = Kwargs::Parse("CartPole-v1", CartPoleSpec().kwargs, kwargs);
  EXPECT_TRUE(parsed.ok()) << parsed.status();
  absl::StatusOr<std::unique_ptr<Env>> env = MakeCartPole(*parsed);
  EXPECT_TRUE(env.ok()) << env.status();
  EXPECT_NE(dynamic_cast<CartPoleEnv*>(env->get()), nullptr);
  return std::unique_ptr<CartPoleEnv>(static_cast<CartPoleEnv*>(env->release()));
}

// CartPole-v1 as a user makes it, through the registry and its wrappers.
std::unique_ptr<Env> MakeRegistered(const std::string& render_mode = "") {
  static const Registry* registry = [] {
    auto* r = new Registry;
    EXPECT_TRUE(r->Register(CartPoleSpec(), MakeCartPole).ok());
    return r;
  }();
  absl::StatusOr<std::unique_ptr<Env>> env = registry->Make("CartPole-v1", {}, render_mode);
  EXPECT_TRUE(env.ok()) << env.status();
  return std::move(*env);
}

ResetResult ResetOrDie(CartPoleEnv& env, std::optional<uint64_t> seed, const Struct& options = {}) {
  absl::StatusOr<ResetResult> r = env.Reset(seed, options);
  EXPECT_TRUE(r.ok()) << r.status();
  return *std::move(r);
}

StepResult StepOrDie(CartPoleEnv& env, const Tensor& action) {
  absl::StatusOr<StepResult> r = env.Step(action);
  EXPECT_TRUE(r.ok()) << r.status();
  return *std::move(r);
}

Tensor Push(int64_t action) { return Tensor::Scalar(action); }
Tensor Continuous(float a) { return Tensor(DType::kFloat32, {1}, std::vector<float>{a}); }

std::array<double, 4> AsArray(const CartPoleState& s) {
  return {s.x, s.x_dot, s.theta, s.theta_dot};
}

// Gymnasium's CartPoleEnv.step, transcribed in its order of operations (np.square(v) is v * v):
// the closed-form reference the Bullet model is held against, and that physics="gymnasium"
// equals bit for bit.
std::array<double, 4> GymnasiumStep(const std::array<double, 4>& state, double force,
                                    bool semi_implicit) {
  const double gravity = 9.8, masscart = 1.0, masspole = 0.1, length = 0.5, tau = 0.02;
  const double total_mass = masspole + masscart;
  const double polemass_length = masspole * length;
  auto [x, x_dot, theta, theta_dot] = state;
  const double costheta = std::cos(theta);
  const double sintheta = std::sin(theta);
  const double temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass;
  const double thetaacc = (gravity * sintheta - costheta * temp) /
                          (length * (4.0 / 3.0 - masspole * (costheta * costheta) / total_mass));
  const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
  if (!semi_implicit) {
    x = x + tau * x_dot;
    x_dot = x_dot + tau * xacc;
    theta = theta + tau * theta_dot;
    theta_dot = theta_dot + tau * thetaacc;
  } else {
    x_dot = x_dot + tau * xacc;
    x = x + tau * x_dot;
    theta_dot = theta_dot + tau * thetaacc;
    theta = theta + tau * theta_dot;
  }
  return {x, x_dot, theta, theta_dot};
}

bool GymnasiumTerminated(const std::array<double, 4>& s) {
  return s[0] < -2.4 || s[0] > 2.4 || s[2] < -kThetaThreshold || s[2] > kThetaThreshold;
}

TEST(CartPoleTest, SpecAndSpaces) {
  const EnvSpec spec = CartPoleSpec();
  EXPECT_EQ(spec.id, "CartPole-v1");
  EXPECT_EQ(spec.max_episode_steps, 500);
  EXPECT_EQ(spec.reward_threshold, 475.0);
  EXPECT_EQ(spec.render_modes, std::vector<std::string>{"rgb_array"});
  EXPECT_EQ(spec.render_fps, 50.0);
  ASSERT_EQ(spec.kwargs.size(), 4u);
  EXPECT_EQ(spec.kwargs[0].name, "kinematics_integrator");
  EXPECT_EQ(spec.kwargs[0].default_value, Value("euler"));
  EXPECT_EQ(spec.kwargs[1].name, "continuous");
  EXPECT_EQ(spec.kwargs[2].name, "sutton_barto_reward");
  EXPECT_EQ(spec.kwargs[3].name, "physics");
  EXPECT_EQ(spec.kwargs[3].default_value, Value("bullet"));
  EXPECT_EQ(spec.kwargs[3].choices, (std::vector<std::string>{"bullet", "gymnasium"}));

  // Gymnasium 1.x's bounds, infinite for the velocities, so the spaces compare equal.
  auto env = MakeEnv();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(env->observation_space(), Space::Box({-4.8, -inf, -2 * kThetaThreshold, -inf},
                                                 {4.8, inf, 2 * kThetaThreshold, inf}, {4}));
  EXPECT_EQ(env->observation_space().high()[1], std::numeric_limits<float>::infinity());
  EXPECT_EQ(env->observation_space().high()[2], static_cast<float>(0.41887902047863906));
  EXPECT_EQ(env->action_space(), Space::Discrete(2));
  EXPECT_EQ(MakeEnv({{"continuous", true}})->action_space(), Space::Box(-1.0, 1.0, {1}));
}

TEST(CartPoleTest, KwargsAndRenderModeErrors) {
  const std::vector<KwargSpec> specs = CartPoleSpec().kwargs;
  absl::StatusOr<Kwargs> bad_integrator =
      Kwargs::Parse("CartPole-v1", specs, {{"kinematics_integrator", "rk4"}});
  ASSERT_FALSE(bad_integrator.ok());
  EXPECT_NE(bad_integrator.status().message().find("kinematics_integrator"), std::string::npos);
  EXPECT_NE(bad_integrator.status().message().find("semi-implicit euler"), std::string::npos);
  absl::StatusOr<Kwargs> bad_type = Kwargs::Parse("CartPole-v1", specs, {{"continuous", 1}});
  ASSERT_FALSE(bad_type.ok());
  EXPECT_NE(bad_type.status().message().find("continuous"), std::string::npos);
  absl::StatusOr<Kwargs> unknown = Kwargs::Parse("CartPole-v1", specs, {{"gravity", 9.81}});
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("gravity"), std::string::npos);
  EXPECT_FALSE(Kwargs::Parse("CartPole-v1", specs, {{"sutton_barto_reward", "yes"}}).ok());

  absl::StatusOr<Kwargs> defaults = Kwargs::Parse("CartPole-v1", specs, {});
  ASSERT_TRUE(defaults.ok());
  EXPECT_TRUE(MakeCartPole(*defaults).ok());

  Registry registry;
  ASSERT_TRUE(registry.Register(CartPoleSpec(), MakeCartPole).ok());
  const absl::Status ansi = registry.Make("CartPole-v1", {}, "ansi").status();
  EXPECT_EQ(ansi.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(ansi.message(), HasSubstr("CartPole-v1: render_mode 'ansi' is not declared"));
  EXPECT_THAT(ansi.message(), HasSubstr("declared render modes: rgb_array"));
}

// The numbers of /usr/bin/python3 -c "import numpy as np;
//   print(np.random.default_rng(SEED).uniform(-0.05, 0.05, size=4).tolist())".
TEST(CartPoleTest, StartStateIsNumpys) {
  const std::vector<std::pair<uint64_t, std::array<double, 4>>> expected = {
      {0,
       {0.013696168732145436, -0.02302132862361297, -0.045902647606380534, -0.04834723644714709}},
      {1, {0.0011821624700256717, 0.045046369632593536, -0.03558403872803663, 0.04486494471372439}},
      {42,
       {0.027395604855596334, -0.006112156024794771, 0.03585979199113824, 0.019736802905936393}},
      {123,
       {0.018235186324814343, -0.04461789811977773, -0.027964012722738865, -0.03156281893013303}},
  };
  auto env = MakeEnv();
  for (const auto& [seed, state] : expected) {
    const ResetResult reset = ResetOrDie(*env, seed);
    EXPECT_EQ(AsArray(env->state()), state) << "seed " << seed;
    const std::vector<float> obs = reset.observation.values<float>();
    ASSERT_EQ(reset.observation.shape(), (std::vector<int64_t>{4}));
    for (int i = 0; i < 4; ++i) EXPECT_EQ(obs[i], static_cast<float>(state[i]));
    EXPECT_TRUE(reset.info.empty());
  }
}

TEST(CartPoleTest, ResetOptionsLowAndHigh) {
  auto env = MakeEnv();
  // Gymnasium's docstring: env.reset(seed=123, options={"low": 0, "high": 1}) gives
  // array([0.6823519 , 0.05382102, 0.22035988, 0.18437181], dtype=float32).
  const ResetResult reset = ResetOrDie(*env, 123, {{"low", 0}, {"high", 1}});
  EXPECT_EQ(reset.observation.values<float>(),
            (std::vector<float>{0.6823518872261047f, 0.05382101982831955f, 0.22035987675189972f,
                                0.18437181413173676f}));
  // np.random.default_rng(7).uniform(-0.2, 0.3, size=4).tolist()
  ResetOrDie(*env, 7, {{"low", -0.2}, {"high", 0.3}});
  EXPECT_EQ(AsArray(env->state()),
            (std::array<double, 4>{0.11254773330233347, 0.24860690048478773, 0.18784284512259675,
                                   -0.08739640500470408}));
  // Only one bound given: the other keeps its default.
  ResetOrDie(*env, 7, {{"high", 0.05}});
  const CartPoleState s = env->state();
  EXPECT_EQ(s.x, Rng(7).Uniform(-0.05, 0.05));
  // low == high is allowed, as in Gymnasium: a fixed start.
  ResetOrDie(*env, 3, {{"low", 0.01}, {"high", 0.01}});
  EXPECT_EQ(AsArray(env->state()), (std::array<double, 4>{0.01, 0.01, 0.01, 0.01}));
}

// Refused options change nothing, whether the registry's wrapper refuses them (unknown, of the
// wrong type, not finite, null) or the environment itself (low above high): the episode and the
// generator go on as a twin's that was never asked.
TEST(CartPoleTest, BadResetOptionsAreRefusedAndChangeNothing) {
  const std::vector<std::pair<Struct, std::string>> bad = {
      {{{"low", 0.1}, {"high", -0.1}}, "reset option low (0.1) must not exceed high (-0.1)"},
      {{{"low", 0.06}}, "reset option low (0.06) must not exceed high (0.05)"},
      {{{"lo", 0.0}}, "unknown reset option 'lo'; accepted reset options: low, high"},
      {{{"low", "0.1"}}, "reset option 'low' must be a double, got \"0.1\" (string)"},
      {{{"high", std::numeric_limits<double>::infinity()}},
       "reset option 'high' must be a finite number, got inf"},
      {{{"low", Value()}}, "reset option 'low' must be a double, got null"},
  };
  for (const auto& [options, message] : bad) {
    std::unique_ptr<Env> env = MakeRegistered();
    std::unique_ptr<Env> twin = MakeRegistered();
    ASSERT_TRUE(env->Reset(5, {}).ok());
    ASSERT_TRUE(twin->Reset(5, {}).ok());
    const absl::Status refused = env->Reset(99, options).status();
    EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument) << message;
    EXPECT_THAT(refused.message(), HasSubstr("CartPole-v1: " + message));
    for (int i = 0; i < 5; ++i) {
      ASSERT_EQ(env->Step(Push(i % 2))->observation, twin->Step(Push(i % 2))->observation);
    }
    ASSERT_EQ(env->Reset(std::nullopt, {})->observation,
              twin->Reset(std::nullopt, {})->observation);
  }
  // The environment's own check, on the raw environment, with the state read back exactly.
  auto env = MakeEnv();
  ResetOrDie(*env, 5);
  const CartPoleState before = env->state();
  EXPECT_EQ(env->Reset(99, {{"low", 0.1}, {"high", -0.1}}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(AsArray(env->state()), AsArray(before));
  // Not reseeded: the generator goes on from seed 5's first four draws.
  ResetOrDie(*env, std::nullopt);
  Rng rng(5);
  for (int i = 0; i < 4; ++i) rng.Uniform();
  EXPECT_EQ(env->state().x, rng.Uniform(-0.05, 0.05));
}

// Bullet against Gymnasium's equations: both integrators, 5 seeds, the default start and a
// wider one, 50 random pushes each.
TEST(CartPoleTest, TrajectoriesFollowGymnasiumsEquations) {
  for (const std::string integrator : {"euler", "semi-implicit euler"}) {
    const bool semi_implicit = integrator != "euler";
    double max_deviation = 0.0;
    for (const Struct& options : {Struct{}, Struct{{"low", -0.2}, {"high", 0.2}}}) {
      for (uint64_t seed = 0; seed < 5; ++seed) {
        auto env = MakeEnv({{"kinematics_integrator", integrator}});
        ResetOrDie(*env, seed, options);
        std::array<double, 4> reference = AsArray(env->state());
        Rng actions(1000 + seed);
        for (int step = 0; step < 50; ++step) {
          const int64_t action = actions.Integers(0, 2);
          reference = GymnasiumStep(reference, action == 1 ? 10.0 : -10.0, semi_implicit);
          const StepResult r = StepOrDie(*env, Push(action));
          const std::array<double, 4> got = AsArray(env->state());
          for (int i = 0; i < 4; ++i) {
            max_deviation = std::max(max_deviation, std::abs(got[i] - reference[i]));
            EXPECT_NEAR(r.observation.values<float>()[i], got[i], 1e-6 * (1 + std::abs(got[i])));
          }
          EXPECT_EQ(r.terminated, GymnasiumTerminated(reference))
              << integrator << " seed " << seed << " step " << step;
        }
      }
    }
    std::cout << "CartPole " << integrator
              << ": max deviation from Gymnasium's equations over 50 steps: " << max_deviation
              << "\n";
    EXPECT_LT(max_deviation, 1e-6) << integrator;
  }
}

// A policy that keeps the pole up for whole 500-step episodes: push towards where the pole is
// falling.
int64_t Balance(const CartPoleState& s) { return s.theta + 0.5 * s.theta_dot > 0 ? 1 : 0; }

// physics="gymnasium" against the transcription of Gymnasium's step: equal bit for bit, state
// and observation, over balanced 500-step episodes (where Bullet's rounding would have drifted
// into another episode) with both integrators.
TEST(CartPoleTest, GymnasiumPhysicsEqualsGymnasiumsArithmeticBitForBit) {
  for (const std::string integrator : {"euler", "semi-implicit euler"}) {
    const bool semi_implicit = integrator != "euler";
    for (uint64_t seed = 0; seed < 5; ++seed) {
      auto env = MakeEnv({{"kinematics_integrator", integrator}, {"physics", "gymnasium"}});
      ResetOrDie(*env, seed);
      std::array<double, 4> reference = AsArray(env->state());
      int steps = 0;
      for (bool terminated = false; !terminated && steps < 500; ++steps) {
        const int64_t action = Balance(env->state());
        reference = GymnasiumStep(reference, action == 1 ? 10.0 : -10.0, semi_implicit);
        const StepResult r = StepOrDie(*env, Push(action));
        ASSERT_EQ(AsArray(env->state()), reference)
            << integrator << " seed " << seed << " step " << steps;
        for (int i = 0; i < 4; ++i) {
          ASSERT_EQ(r.observation.values<float>()[i], static_cast<float>(reference[i]));
        }
        terminated = r.terminated;
        ASSERT_EQ(terminated, GymnasiumTerminated(reference));
      }
      EXPECT_EQ(steps, 500) << integrator << " seed " << seed << ": the policy lost the pole";
    }
  }
}

TEST(CartPoleTest, GymnasiumPhysicsRendersAndSetsItsOwnState) {
  auto env = MakeEnv({{"physics", "gymnasium"}});
  ResetOrDie(*env, 3);
  const CartPoleState placed{0.5, -0.1, 0.05, 0.2};
  env->set_state(placed);
  EXPECT_EQ(AsArray(env->state()), AsArray(placed));
  StepOrDie(*env, Push(1));
  EXPECT_EQ(AsArray(env->state()), GymnasiumStep(AsArray(placed), 10.0, false));
  absl::StatusOr<RenderFrame> frame = env->Render();
  ASSERT_TRUE(frame.ok()) << frame.status();
  EXPECT_EQ(std::get<Tensor>(*frame).shape(), (std::vector<int64_t>{400, 600, 3}));
}

TEST(CartPoleTest, PushingRightAcceleratesTheCartRightAndThePoleLeft) {
  auto env = MakeEnv();
  env->set_state({});
  StepOrDie(*env, Push(1));
  EXPECT_GT(env->state().x_dot, 0.0);
  EXPECT_LT(env->state().theta_dot, 0.0);
  EXPECT_EQ(env->state().x, 0.0);  // Euler: the position moves with the velocity before.
  env->set_state({});
  StepOrDie(*env, Push(0));
  EXPECT_LT(env->state().x_dot, 0.0);
  EXPECT_GT(env->state().theta_dot, 0.0);
  // A pole leaning right falls further right when left alone... with no push at all.
  auto continuous = MakeEnv({{"continuous", true}});
  continuous->set_state({0, 0, 0.1, 0});
  StepOrDie(*continuous, Continuous(0.0f));
  EXPECT_GT(continuous->state().theta_dot, 0.0);
}

TEST(CartPoleTest, ContinuousForceIsTenNewtonsTimesTheAction) {
  auto env = MakeEnv({{"continuous", true}});
  auto discrete = MakeEnv();
  ResetOrDie(*env, 11);
  ResetOrDie(*discrete, 11);
  std::array<double, 4> reference = AsArray(env->state());
  for (float a : {0.5f, -0.25f, 1.0f, -1.0f, 0.0f, 0.75f}) {
    reference = GymnasiumStep(reference, 10.0 * static_cast<double>(a), false);
    StepOrDie(*env, Continuous(a));
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(AsArray(env->state())[i], reference[i], 1e-12);
  }
  // Full push either way is the discrete action, bit for bit.
  env->set_state({0.1, -0.2, 0.03, 0.4});
  discrete->set_state({0.1, -0.2, 0.03, 0.4});
  StepOrDie(*env, Continuous(1.0f));
  StepOrDie(*discrete, Push(1));
  EXPECT_EQ(AsArray(env->state()), AsArray(discrete->state()));
  StepOrDie(*env, Continuous(-1.0f));
  StepOrDie(*discrete, Push(0));
  EXPECT_EQ(AsArray(env->state()), AsArray(discrete->state()));
}

TEST(CartPoleTest, TerminationThresholds) {
  struct Case {
    CartPoleState start;
    bool terminated;
  };
  // Euler moves the positions by tau times the velocity: 0.02 * 0.001 = 2e-5 past the line.
  const std::vector<Case> cases = {
      {{2.4, 0.0, 0.0, 0.0}, false},
      {{2.4, 0.001, 0.0, 0.0}, true},
      {{-2.4, 0.0, 0.0, 0.0}, false},
      {{-2.4, -0.001, 0.0, 0.0}, true},
      {{2.39, 0.0, 0.0, 0.0}, false},
      {{0.0, 0.0, kThetaThreshold, 0.0}, false},
      {{0.0, 0.0, kThetaThreshold, 0.001}, true},
      {{0.0, 0.0, -kThetaThreshold, -0.001}, true},
      {{0.0, 0.0, -kThetaThreshold, 0.0}, false},
  };
  for (const Case& c : cases) {
    auto env = MakeEnv();
    ResetOrDie(*env, 0);
    env->set_state(c.start);
    const StepResult r = StepOrDie(*env, Push(1));
    EXPECT_EQ(r.terminated, c.terminated) << c.start.x << " " << c.start.theta;
    EXPECT_FALSE(r.truncated);
    EXPECT_EQ(r.reward, 1.0);
  }
}

TEST(CartPoleTest, RewardsIncludingSuttonBarto) {
  for (bool sutton_barto : {false, true}) {
    auto env = MakeEnv({{"sutton_barto_reward", sutton_barto}});
    ResetOrDie(*env, 0);
    const StepResult running = StepOrDie(*env, Push(1));
    EXPECT_FALSE(running.terminated);
    EXPECT_EQ(running.reward, sutton_barto ? 0.0 : 1.0);
    env->set_state({2.4, 1.0, 0.0, 0.0});
    const StepResult fell = StepOrDie(*env, Push(1));
    EXPECT_TRUE(fell.terminated);
    EXPECT_EQ(fell.reward, sutton_barto ? -1.0 : 1.0);
    // Beyond the end (OrderEnforcing refuses this; the raw env does what Gymnasium does).
    const StepResult beyond = StepOrDie(*env, Push(1));
    EXPECT_TRUE(beyond.terminated);
    EXPECT_EQ(beyond.reward, sutton_barto ? -1.0 : 0.0);
    // Reset starts counting afresh.
    ResetOrDie(*env, 0);
    env->set_state({2.4, 1.0, 0.0, 0.0});
    EXPECT_EQ(StepOrDie(*env, Push(1)).reward, sutton_barto ? -1.0 : 1.0);
  }
}

TEST(CartPoleTest, SameSeedSameTrajectoryBitForBit) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  EXPECT_EQ(ResetOrDie(*a, 77).observation, ResetOrDie(*b, 77).observation);
  Rng actions(3);
  for (int step = 0; step < 100; ++step) {
    const int64_t action = actions.Integers(0, 2);
    const StepResult ra = StepOrDie(*a, Push(action));
    const StepResult rb = StepOrDie(*b, Push(action));
    EXPECT_EQ(ra.observation, rb.observation);
    EXPECT_EQ(AsArray(a->state()), AsArray(b->state()));
  }
}

// Through the registry: OrderEnforcing refuses a step after termination, and a balancing
// controller is truncated at 500 steps.
TEST(CartPoleTest, RegisteredEpisodeEnds) {
  Registry registry;
  ASSERT_TRUE(registry.Register(CartPoleSpec(), MakeCartPole).ok());
  absl::StatusOr<std::unique_ptr<Env>> env = registry.Make("CartPole-v1");
  ASSERT_TRUE(env.ok()) << env.status();
  ASSERT_TRUE((*env)->Reset(0, {}).ok());
  StepResult r;
  int steps = 0;
  do {
    r = *(*env)->Step(Push(1));
    ++steps;
  } while (!r.terminated && steps < 500);
  EXPECT_TRUE(r.terminated);
  EXPECT_LT(steps, 50);
  EXPECT_EQ((*env)->Step(Push(1)).status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ((*env)->Step(Push(2)).status().code(), absl::StatusCode::kFailedPrecondition);

  absl::StatusOr<ResetResult> reset = (*env)->Reset(1, {});
  ASSERT_TRUE(reset.ok());
  EXPECT_EQ((*env)->Step(Push(2)).status().code(), absl::StatusCode::kInvalidArgument);
  std::vector<float> obs = reset->observation.values<float>();
  steps = 0;
  do {
    // Push towards the side the pole leans to, plus a little cart centring.
    const double u = 10 * obs[2] + 2 * obs[3] + 0.1 * obs[0] + 0.3 * obs[1];
    r = *(*env)->Step(Push(u > 0 ? 1 : 0));
    obs = r.observation.values<float>();
    ++steps;
  } while (!r.terminated && !r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(steps, 500);
}

int CountColor(const Tensor& frame, std::array<uint8_t, 3> rgb) {
  const std::vector<uint8_t>& v = frame.values<uint8_t>();
  int n = 0;
  for (size_t i = 0; i + 2 < v.size(); i += 3) {
    n += v[i] == rgb[0] && v[i + 1] == rgb[1] && v[i + 2] == rgb[2];
  }
  return n;
}

std::array<uint8_t, 3> PixelAt(const Tensor& frame, int x, int y) {
  const std::vector<uint8_t>& v = frame.values<uint8_t>();
  const size_t i = (static_cast<size_t>(y) * 600 + static_cast<size_t>(x)) * 3;
  return {v[i], v[i + 1], v[i + 2]};
}

Tensor RenderOrDie(CartPoleEnv& env) {
  absl::StatusOr<RenderFrame> frame = env.Render();
  EXPECT_TRUE(frame.ok()) << frame.status();
  return std::get<Tensor>(*frame);
}

TEST(CartPoleTest, RendersGymnasiumsFrame) {
  auto env = MakeEnv();
  ResetOrDie(*env, 0);
  constexpr std::array<uint8_t, 3> kWhite = {255, 255, 255}, kBlack = {0, 0, 0},
                                   kPole = {202, 152, 101}, kAxle = {129, 132, 203};
  env->set_state({0, 0, 0, 0});
  const Tensor upright = RenderOrDie(*env);
  EXPECT_EQ(upright.dtype(), DType::kUint8);
  EXPECT_EQ(upright.shape(), (std::vector<int64_t>{400, 600, 3}));
  EXPECT_EQ(PixelAt(upright, 5, 5), kWhite);
  EXPECT_EQ(PixelAt(upright, 10, 299), kBlack);   // The track, 100 px above the bottom.
  EXPECT_EQ(PixelAt(upright, 280, 310), kBlack);  // The cart, 50x30 round (300, 300).
  EXPECT_EQ(PixelAt(upright, 300, 292), kAxle);   // The axle, 7.5 px above its centre.
  // The pole, 125 px long from 5 px below the axle, straight up: rows 173 to 297.
  EXPECT_EQ(PixelAt(upright, 300, 200), kPole);
  EXPECT_EQ(PixelAt(upright, 300, 173), kPole);
  EXPECT_EQ(PixelAt(upright, 300, 171), kWhite);
  EXPECT_EQ(PixelAt(upright, 294, 200), kWhite);  // 10 px wide: columns 295 to 304.
  EXPECT_EQ(PixelAt(upright, 295, 200), kPole);
  EXPECT_EQ(PixelAt(upright, 304, 200), kPole);
  EXPECT_EQ(PixelAt(upright, 305, 200), kWhite);
  EXPECT_GT(CountColor(upright, kPole), 1000);

  env->set_state({0, 0, 0.2, 0});
  const Tensor leaning = RenderOrDie(*env);
  EXPECT_NE(leaning, upright);
  EXPECT_EQ(PixelAt(leaning, 300, 200), kWhite);
  // 100 px up the pole, leaning 0.2 rad to the right: (300 + 100 sin 0.2, 292.5 - 100 cos 0.2).
  EXPECT_EQ(PixelAt(leaning, 319, 194), kPole);
  // The cart moves with x at 125 px per metre.
  env->set_state({1.0, 0, 0, 0});
  const Tensor moved = RenderOrDie(*env);
  EXPECT_EQ(PixelAt(moved, 425, 200), kPole);
  EXPECT_EQ(PixelAt(moved, 300, 200), kWhite);
}

// As a user makes it: no frame before a Reset, nor from an environment made without a render
// mode; the messages name the id and what to do.
TEST(CartPoleTest, RenderNeedsAResetAndARenderMode) {
  std::unique_ptr<Env> env = MakeRegistered("rgb_array");
  const absl::Status early = env->Render().status();
  EXPECT_EQ(early.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(early.message(), HasSubstr("CartPole-v1: Render called before Reset"));
  ASSERT_TRUE(env->Reset(0, {}).ok());
  EXPECT_TRUE(env->Render().ok());
  std::unique_ptr<Env> no_render = MakeRegistered();
  ASSERT_TRUE(no_render->Reset(0, {}).ok());
  const absl::Status none = no_render->Render().status();
  EXPECT_EQ(none.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(none.message(), HasSubstr("CartPole-v1: the environment was made without a "
                                        "render_mode"));
  EXPECT_THAT(none.message(), HasSubstr("make it with render_mode one of: rgb_array"));
}

}  // namespace
}  // namespace gymrpc::envs
