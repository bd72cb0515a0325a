#include "envs/physics/pendulum.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "common/rng.h"
#include "envs/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gymrpc::envs {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

std::unique_ptr<PendulumEnv> MakeEnv(const Struct& kwargs = {}) {
  absl::StatusOr<Kwargs> parsed = Kwargs::Parse("Pendulum-v1", PendulumSpec().kwargs, kwargs);
  EXPECT_TRUE(parsed.ok()) << parsed.status();
  absl::StatusOr<std::unique_ptr<Env>> env = MakePendulum(*parsed);
  EXPECT_TRUE(env.ok()) << env.status();
  EXPECT_NE(dynamic_cast<PendulumEnv*>(env->get()), nullptr);
  return std::unique_ptr<PendulumEnv>(static_cast<PendulumEnv*>(env->release()));
}

// Pendulum-v1 as a user makes it, through the registry and its wrappers.
absl::StatusOr<std::unique_ptr<Env>> MakeRegistered(const std::string& render_mode = "") {
  static const Registry* registry = [] {
    auto* r = new Registry;
    EXPECT_TRUE(r->Register(PendulumSpec(), MakePendulum).ok());
    return r;
  }();
  return registry->Make("Pendulum-v1", {}, render_mode);
}

ResetResult ResetOrDie(PendulumEnv& env, std::optional<uint64_t> seed, const Struct& options = {}) {
  absl::StatusOr<ResetResult> r = env.Reset(seed, options);
  EXPECT_TRUE(r.ok()) << r.status();
  return *std::move(r);
}

Tensor Torque(float u) { return Tensor(DType::kFloat32, {1}, std::vector<float>{u}); }

StepResult StepOrDie(PendulumEnv& env, float u) {
  absl::StatusOr<StepResult> r = env.Step(Torque(u));
  EXPECT_TRUE(r.ok()) << r.status();
  return *std::move(r);
}

// Gymnasium's angle_normalize and PendulumEnv.step, transcribed: the closed-form reference.
double GymnasiumAngleNormalize(double x) {
  const double mod = std::fmod(x + kPi, 2 * kPi);
  return (mod < 0 ? mod + 2 * kPi : mod) - kPi;
}

struct Reference {
  double theta;
  double theta_dot;
};

// Returns the reward and advances `s`.
double GymnasiumStep(Reference& s, double u, double g = 10.0) {
  const double m = 1.0, l = 1.0, dt = 0.05, max_speed = 8.0;
  u = std::clamp(u, -2.0, 2.0);
  const double th = GymnasiumAngleNormalize(s.theta);
  const double costs = th * th + 0.1 * (s.theta_dot * s.theta_dot) + 0.001 * (u * u);
  double newthdot =
      s.theta_dot + (3 * g / (2 * l) * std::sin(s.theta) + 3.0 / (m * l * l) * u) * dt;
  newthdot = std::clamp(newthdot, -max_speed, max_speed);
  s.theta = s.theta + newthdot * dt;
  s.theta_dot = newthdot;
  return -costs;
}

TEST(PendulumTest, SpecAndSpaces) {
  const EnvSpec spec = PendulumSpec();
  EXPECT_EQ(spec.id, "Pendulum-v1");
  EXPECT_EQ(spec.max_episode_steps, 200);
  EXPECT_EQ(spec.reward_threshold, std::nullopt);
  EXPECT_EQ(spec.render_modes, std::vector<std::string>{"rgb_array"});
  ASSERT_EQ(spec.kwargs.size(), 1u);
  EXPECT_EQ(spec.kwargs[0].name, "g");
  EXPECT_EQ(spec.kwargs[0].default_value, Value(10.0));
  auto env = MakeEnv();
  EXPECT_EQ(env->observation_space(), Space::Box({-1.0, -1.0, -8.0}, {1.0, 1.0, 8.0}, {3}));
  EXPECT_EQ(env->action_space(), Space::Box(-2.0, 2.0, {1}));
}

TEST(PendulumTest, KwargsAndRenderModeErrors) {
  const std::vector<KwargSpec> specs = PendulumSpec().kwargs;
  for (const Struct& bad : {Struct{{"g", -1.0}}, Struct{{"g", 2000.0}}, Struct{{"g", "ten"}},
                            Struct{{"gravity", 9.81}}}) {
    absl::StatusOr<Kwargs> parsed = Kwargs::Parse("Pendulum-v1", specs, bad);
    ASSERT_FALSE(parsed.ok()) << Value(bad).DebugString();
    EXPECT_NE(parsed.status().message().find(bad.begin()->first), std::string::npos);
  }
  absl::StatusOr<Kwargs> defaults = Kwargs::Parse("Pendulum-v1", specs, {});
  ASSERT_TRUE(defaults.ok());
  EXPECT_TRUE(MakePendulum(*defaults).ok());
  const absl::Status ansi = MakeRegistered("ansi").status();
  EXPECT_EQ(ansi.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(ansi.message(), HasSubstr("Pendulum-v1: render_mode 'ansi' is not declared"));
}

// The numbers of /usr/bin/python3 -c "import numpy as np; print(np.random.default_rng(SEED)
//   .uniform(low=-np.array([np.pi, 1.0]), high=np.array([np.pi, 1.0])).tolist())".
TEST(PendulumTest, StartStateIsNumpys) {
  const std::vector<std::pair<uint64_t, std::pair<double, double>>> expected = {
      {0, {0.8605556614246863, -0.4604265724722594}},
      {1, {0.07427745862364432, 0.9009273926518706}},
      {42, {1.721316619099806, -0.12224312049589536}},
  };
  auto env = MakeEnv();
  for (const auto& [seed, state] : expected) {
    const ResetResult reset = ResetOrDie(*env, seed);
    EXPECT_EQ(env->state().theta, state.first) << "seed " << seed;
    EXPECT_EQ(env->state().theta_dot, state.second) << "seed " << seed;
    EXPECT_EQ(reset.observation.values<float>(),
              (std::vector<float>{static_cast<float>(std::cos(state.first)),
                                  static_cast<float>(std::sin(state.first)),
                                  static_cast<float>(state.second)}));
    EXPECT_TRUE(reset.info.empty());
  }
  // ...uniform(low=-np.array([0.5, 2.0]), high=np.array([0.5, 2.0])) with seed 5.
  ResetOrDie(*env, 5, {{"x_init", 0.5}, {"y_init", 2.0}});
  EXPECT_EQ(env->state().theta, 0.3050029237453802);
  EXPECT_EQ(env->state().theta_dot, 1.231763158945975);
  // One option given: the other keeps its default.
  ResetOrDie(*env, 0, {{"y_init", 1.0}});
  EXPECT_EQ(env->state().theta, 0.8605556614246863);
}

// The registry's wrapper refuses bad options before the environment sees them: the episode
// and the generator go on as a twin's that was never asked.
TEST(PendulumTest, BadResetOptionsAreRefusedAndChangeNothing) {
  const std::vector<std::pair<Struct, std::string>> bad = {
      {{{"low", 0.1}}, "unknown reset option 'low'; accepted reset options: x_init, y_init"},
      {{{"x_init", "pi"}}, "reset option 'x_init' must be a double"},
      {{{"y_init", std::nan("")}}, "reset option 'y_init' must be a finite number"},
      {{{"x_init", true}}, "reset option 'x_init' must be a double"},
  };
  for (const auto& [options, message] : bad) {
    std::unique_ptr<Env> env = *MakeRegistered();
    std::unique_ptr<Env> twin = *MakeRegistered();
    ASSERT_TRUE(env->Reset(5, {}).ok());
    ASSERT_TRUE(twin->Reset(5, {}).ok());
    const absl::Status refused = env->Reset(99, options).status();
    EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument) << message;
    EXPECT_THAT(refused.message(), HasSubstr("Pendulum-v1: " + message));
    for (int i = 0; i < 5; ++i) {
      ASSERT_EQ(env->Step(Torque(1.0f))->observation, twin->Step(Torque(1.0f))->observation);
    }
    // Not reseeded: the generator goes on after seed 5's two draws.
    const Tensor next = env->Reset(std::nullopt, {})->observation;
    ASSERT_EQ(next, twin->Reset(std::nullopt, {})->observation);
    Rng rng(5);
    rng.Uniform();
    rng.Uniform();
    EXPECT_EQ(next.values<float>()[0], static_cast<float>(std::cos(rng.Uniform(-kPi, kPi))));
  }
}

TEST(PendulumTest, TrajectoriesFollowGymnasiumsEquations) {
  for (double g : {10.0, 9.81, 0.0}) {
    double max_deviation = 0.0;
    double max_reward_deviation = 0.0;
    int clipped_steps = 0;
    for (uint64_t seed = 0; seed < 6; ++seed) {
      auto env = MakeEnv({{"g", g}});
      ResetOrDie(*env, seed, seed % 2 == 0 ? Struct{} : Struct{{"y_init", 6.0}});
      Reference reference{env->state().theta, env->state().theta_dot};
      Rng torques(500 + seed);
      for (int step = 0; step < 200; ++step) {
        const float u = static_cast<float>(torques.Uniform(-2.0, 2.0));
        const double reward = GymnasiumStep(reference, u, g);
        clipped_steps += std::abs(reference.theta_dot) == 8.0;
        const StepResult r = StepOrDie(*env, u);
        max_deviation = std::max({max_deviation, std::abs(env->state().theta - reference.theta),
                                  std::abs(env->state().theta_dot - reference.theta_dot)});
        max_reward_deviation = std::max(max_reward_deviation, std::abs(r.reward - reward));
        EXPECT_FALSE(r.terminated);
        EXPECT_FALSE(r.truncated);
        const std::vector<float>& obs = r.observation.values<float>();
        EXPECT_EQ(obs[0], static_cast<float>(std::cos(env->state().theta)));
        EXPECT_EQ(obs[1], static_cast<float>(std::sin(env->state().theta)));
        EXPECT_EQ(obs[2], static_cast<float>(env->state().theta_dot));
      }
    }
    std::cout << "Pendulum g=" << g << ": max deviation from Gymnasium's equations over 200 "
              << "steps: state " << max_deviation << ", reward " << max_reward_deviation << " ("
              << clipped_steps << " steps at the speed clip)\n";
    EXPECT_LT(max_deviation, 1e-6) << g;
    EXPECT_LT(max_reward_deviation, 1e-6) << g;
  }
}

TEST(PendulumTest, SpeedIsClippedAtEight) {
  auto env = MakeEnv();
  ResetOrDie(*env, 0);
  for (double sign : {1.0, -1.0}) {
    // Horizontal, nearly at full speed, pushed on: 7.9 + (15 + 6) 0.05 = 8.95 before the clip.
    env->set_state({sign * kPi / 2, sign * 7.9});
    Reference reference{sign * kPi / 2, sign * 7.9};
    const StepResult r = StepOrDie(*env, static_cast<float>(sign * 2.0));
    GymnasiumStep(reference, sign * 2.0);
    EXPECT_EQ(env->state().theta_dot, sign * 8.0);
    EXPECT_EQ(r.observation.values<float>()[2], sign * 8.0f);
    // The angle moved with the clipped speed, as Gymnasium's does.
    EXPECT_EQ(env->state().theta, sign * kPi / 2 + sign * 8.0 * 0.05);
    EXPECT_EQ(env->state().theta, reference.theta);
    // And Bullet goes on from the clipped state.
    StepOrDie(*env, 0.0f);
    GymnasiumStep(reference, 0.0);
    EXPECT_NEAR(env->state().theta, reference.theta, 1e-12);
    EXPECT_NEAR(env->state().theta_dot, reference.theta_dot, 1e-12);
  }
}

TEST(PendulumTest, AngleNormalizeIsNumpys) {
  // ((x + np.pi) % (2 * np.pi)) - np.pi from /usr/bin/python3.
  const std::vector<std::pair<double, double>> expected = {
      {0.0, 0.0},
      {1.0, 1.0},
      {-1.0, -1.0},
      {kPi, -kPi},
      {-kPi, -kPi},
      {3.5, -2.7831853071795862},
      {-3.5, 2.7831853071795862},
      {7.0, 0.7168146928204138},
      {-7.0, -0.7168146928204138},
      {100.25, -0.28096491487337616},
      {-100.25, 0.28096491487338326},
      {2 * kPi, 0.0},
  };
  for (const auto& [x, normalized] : expected) {
    EXPECT_EQ(PendulumAngleNormalize(x), normalized) << x;
  }
}

TEST(PendulumTest, Rewards) {
  auto env = MakeEnv();
  ResetOrDie(*env, 0);
  env->set_state({0.0, 0.0});
  EXPECT_EQ(StepOrDie(*env, 0.0f).reward, 0.0);  // Upright, still, no torque: the best.
  // The worst: upside down at full speed and torque, -(pi^2 + 0.1 * 64 + 0.001 * 4).
  env->set_state({kPi, 8.0});
  EXPECT_NEAR(StepOrDie(*env, 2.0f).reward, -16.2736044, 1e-7);
  // Of the state before the step, with the angle wrapped: 2 pi + 0.5 counts as 0.5.
  env->set_state({2 * kPi + 0.5, -1.0});
  EXPECT_NEAR(StepOrDie(*env, -1.0f).reward, -(0.25 + 0.1 + 0.001), 1e-12);
}

TEST(PendulumTest, SameSeedSameTrajectoryBitForBit) {
  auto a = MakeEnv();
  auto b = MakeEnv();
  EXPECT_EQ(ResetOrDie(*a, 8).observation, ResetOrDie(*b, 8).observation);
  Rng torques(9);
  for (int step = 0; step < 200; ++step) {
    const float u = static_cast<float>(torques.Uniform(-2.0, 2.0));
    const StepResult ra = StepOrDie(*a, u);
    const StepResult rb = StepOrDie(*b, u);
    EXPECT_EQ(ra.observation, rb.observation);
    EXPECT_EQ(ra.reward, rb.reward);
  }
}

TEST(PendulumTest, RegisteredEpisodeIsTruncatedAt200) {
  Registry registry;
  ASSERT_TRUE(registry.Register(PendulumSpec(), MakePendulum).ok());
  absl::StatusOr<std::unique_ptr<Env>> env = registry.Make("Pendulum-v1", {{"g", 9.81}});
  ASSERT_TRUE(env.ok()) << env.status();
  ASSERT_TRUE((*env)->Reset(0, {}).ok());
  EXPECT_EQ((*env)->Step(Torque(2.5f)).status().code(), absl::StatusCode::kInvalidArgument);
  int steps = 0;
  StepResult r;
  do {
    r = *(*env)->Step(Torque(1.0f));
    ++steps;
    ASSERT_FALSE(r.terminated);
  } while (!r.truncated);
  EXPECT_EQ(steps, 200);
}

std::array<uint8_t, 3> PixelAt(const Tensor& frame, int x, int y) {
  const std::vector<uint8_t>& v = frame.values<uint8_t>();
  const size_t i = (static_cast<size_t>(y) * 500 + static_cast<size_t>(x)) * 3;
  return {v[i], v[i + 1], v[i + 2]};
}

int CountColor(const Tensor& frame, std::array<uint8_t, 3> rgb) {
  const std::vector<uint8_t>& v = frame.values<uint8_t>();
  int n = 0;
  for (size_t i = 0; i + 2 < v.size(); i += 3) {
    n += v[i] == rgb[0] && v[i + 1] == rgb[1] && v[i + 2] == rgb[2];
  }
  return n;
}

Tensor RenderOrDie(PendulumEnv& env) {
  absl::StatusOr<RenderFrame> frame = env.Render();
  EXPECT_TRUE(frame.ok()) << frame.status();
  return std::get<Tensor>(*frame);
}

TEST(PendulumTest, RendersGymnasiumsFrame) {
  auto env = MakeEnv();
  ResetOrDie(*env, 0);
  constexpr std::array<uint8_t, 3> kWhite = {255, 255, 255}, kBlack = {0, 0, 0},
                                   kRod = {204, 77, 77};
  // 500 / 4.4 = 113.6 pixels per metre, the pivot at the centre.
  env->set_state({0.0, 0.0});
  const Tensor upright = RenderOrDie(*env);
  EXPECT_EQ(upright.dtype(), DType::kUint8);
  EXPECT_EQ(upright.shape(), (std::vector<int64_t>{500, 500, 3}));
  EXPECT_EQ(PixelAt(upright, 250, 250), kBlack);  // The axle.
  EXPECT_EQ(PixelAt(upright, 250, 170), kRod);    // 0.7 m up.
  EXPECT_EQ(PixelAt(upright, 250, 330), kWhite);  // Nothing below.
  EXPECT_EQ(PixelAt(upright, 10, 10), kWhite);
  const int rod_pixels = CountColor(upright, kRod);
  // About 1 m x 0.2 m plus a round end: 113.6 * 22.7 + pi * 11.4^2 / 2.
  EXPECT_NEAR(rod_pixels, 113.6 * 22.7 + kPi * 11.36 * 11.36 / 2, 150);

  // Counter-clockwise by pi/2: the rod points left.
  env->set_state({kPi / 2, 0.0});
  const Tensor left = RenderOrDie(*env);
  EXPECT_EQ(PixelAt(left, 250, 170), kWhite);
  EXPECT_EQ(PixelAt(left, 170, 250), kRod);
  EXPECT_EQ(PixelAt(left, 330, 250), kWhite);
  EXPECT_NEAR(CountColor(left, kRod), rod_pixels, 20);

  // After a step the last torque is drawn round the pivot.
  const int black_before = CountColor(left, kBlack);
  StepOrDie(*env, 2.0f);
  EXPECT_GT(CountColor(RenderOrDie(*env), kBlack), black_before + 100);
  ResetOrDie(*env, 0);
  env->set_state({kPi / 2, 0.0});
  EXPECT_EQ(CountColor(RenderOrDie(*env), kBlack), black_before);  // Reset forgets it.
}

// As a user makes it: no frame before a Reset, nor from an environment made without a render
// mode; the messages name the id and what to do.
TEST(PendulumTest, RenderNeedsAResetAndARenderMode) {
  std::unique_ptr<Env> env = *MakeRegistered("rgb_array");
  const absl::Status early = env->Render().status();
  EXPECT_EQ(early.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(early.message(), HasSubstr("Pendulum-v1: Render called before Reset"));
  ASSERT_TRUE(env->Reset(0, {}).ok());
  EXPECT_TRUE(env->Render().ok());
  std::unique_ptr<Env> no_render = *MakeRegistered();
  ASSERT_TRUE(no_render->Reset(0, {}).ok());
  const absl::Status none = no_render->Render().status();
  EXPECT_EQ(none.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(none.message(), HasSubstr("Pendulum-v1: the environment was made without a "
                                        "render_mode"));
  EXPECT_THAT(none.message(), HasSubstr("make it with render_mode one of: rgb_array"));
}

}  // namespace
}  // namespace gymrpc::envs
