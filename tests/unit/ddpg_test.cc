// DDPG and its action noise: the actor gradient by finite differences of -Q(s, mu(s)) (with and
// without an action scale that clips, through shallow and deep networks), action scaling to the
// bounds, Ornstein-Uhlenbeck statistics and scale decay (per step, in the actions taken), soft
// target updates, save and load, and a learning check on Pendulum-v1 in-process.
#include "rl/agents/ddpg.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "client_cpp/env.h"
#include "common/gym_types.h"
#include "common/space.h"
#include "common/tensor.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "rl/agents/action_noise.h"
#include "rl/agents/dqn.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/network_agent_file.h"
#include "rl/agents/rng_streams.h"
#include "rl/nn/mlp.h"
#include "rl/nn/mlp_file.h"
#include "tests/scratch_dir.h"
#include "tests/unit/network_checks.h"
#include "tests/unit/test_envs.h"

namespace gymrpc::agents {
namespace {

using Values = std::map<std::string, std::string>;

std::unique_ptr<DdpgAgent> MakeDdpg(const Space& observation_space, const Space& action_space,
                                    const Values& values, uint64_t seed = 0) {
  Hyperparameters h(values);
  absl::StatusOr<std::unique_ptr<DdpgAgent>> agent =
      DdpgAgent::Make(observation_space, action_space, h, seed);
  if (!agent.ok()) {
    std::fprintf(stderr, "Make failed: %s\n", agent.status().ToString().c_str());
    std::abort();
  }
  return *std::move(agent);
}

TEST(DdpgTest, ActorGradientMatchesFiniteDifferences) {
  using MlpD = nn::BasicMlp<double>;
  nn::MlpConfig actor_config{.input_size = 3,
                             .hidden_sizes = {6},
                             .output_size = 2,
                             .hidden_activation = nn::Activation::kTanh,
                             .output_activation = nn::Activation::kTanh};
  nn::MlpConfig critic_config{.input_size = 5,
                              .hidden_sizes = {7},
                              .output_size = 1,
                              .hidden_activation = nn::Activation::kTanh};
  MlpD actor = *MlpD::Create(actor_config, 1);
  MlpD critic = *MlpD::Create(critic_config, 2);
  Rng rng(9);
  Eigen::MatrixXd obs(3, 5);
  for (int i = 0; i < obs.size(); ++i) obs(i) = rng.Uniform(-1.0, 1.0);
  Eigen::MatrixXd work, grad_q;
  actor.ZeroGrad();
  critic.ZeroGrad();
  const double loss = DdpgActorLoss<double>(actor, critic, obs, &work, &grad_q);
  const std::vector<double> analytic(actor.Gradients().begin(), actor.Gradients().end());
  for (double g : critic.Gradients()) EXPECT_EQ(g, 0.0);
  auto f = [&] {
    Eigen::MatrixXd input(5, 5);
    input.topRows(3) = obs;
    input.bottomRows(2) = *actor.Forward(obs);
    return -critic.Forward(input)->mean();
  };
  EXPECT_NEAR(loss, f(), 1e-12);
  const double h = 1e-6;
  double max_error = 0.0, max_grad = 0.0;
  for (size_t i = 0; i < analytic.size(); ++i) {
    const double saved = actor.Parameters()[i];
    actor.Parameters()[i] = saved + h;
    const double plus = f();
    actor.Parameters()[i] = saved - h;
    const double minus = f();
    actor.Parameters()[i] = saved;
    max_error = std::max(max_error, std::abs((plus - minus) / (2 * h) - analytic[i]));
    max_grad = std::max(max_grad, std::abs(analytic[i]));
  }
  EXPECT_GT(max_grad, 1e-3);
  EXPECT_LT(max_error, 1e-8);
}

TEST(DdpgTest, ActionsScaledToBounds) {
  const Space act = Space::Box({-2.0, 0.0}, {2.0, 10.0}, {2});
  auto agent = MakeDdpg(Space::Box(-1.0, 1.0, {3}), act, {{"hidden", ""}});
  agent->actor().Weights(0).setZero();
  agent->actor().Biases(0) << std::atanh(0.5f), std::atanh(-1.0f + 1e-7f);
  const Tensor a = agent->Act(Tensor::Vector(std::vector<float>{0.1f, 0.2f, 0.3f}), false);
  ASSERT_EQ(a.shape(), std::vector<int64_t>{2});
  EXPECT_EQ(a.dtype(), DType::kFloat32);
  EXPECT_NEAR(a.AsDouble(0), -2.0 + 0.75 * 4.0, 1e-5);
  EXPECT_NEAR(a.AsDouble(1), 0.0, 1e-4);
  EXPECT_TRUE(act.Contains(a));
  // Round trip through the scaled space.
  float u[2];
  agent->UnscaleAction(Tensor::Vector(std::vector<float>{1.0f, 7.5f}), u);
  EXPECT_FLOAT_EQ(u[0], 0.5f);
  EXPECT_FLOAT_EQ(u[1], 0.5f);
  // Exploring actions (random, then noisy) stay in bounds.
  auto explorer =
      MakeDdpg(Space::Box(-1.0, 1.0, {3}), act, {{"learning_starts", "10"}, {"noise_sigma", "5"}});
  const Tensor s = Tensor::Vector(std::vector<float>{0.0f, 0.0f, 0.0f});
  for (int i = 0; i < 40; ++i) {
    const Tensor e = explorer->Act(s, true);
    EXPECT_TRUE(act.Contains(e)) << e.DebugString();
    explorer->Observe({s, e, 0.0, s, false, false});
  }
}

TEST(ActionNoiseTest, OrnsteinUhlenbeckRevertsToMeanWithStationaryVariance) {
  ActionNoiseConfig config;
  config.kind = NoiseKind::kOrnsteinUhlenbeck;
  config.sigma = 0.3;
  config.theta = 1.0;
  config.dt = 0.1;
  ActionNoise noise = *ActionNoise::Make(config, 1);
  Rng rng(4);
  float out = 0.0f;
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0, sum_lag = 0.0, previous = 0.0;
  for (int t = 0; t < n; ++t) {
    noise.Sample(t, rng, &out);
    sum += out;
    sum_sq += out * out;
    sum_lag += out * previous;
    previous = out;
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  const double expected_var = 0.09 * 0.1 / (1.0 - 0.81);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, expected_var, 0.05 * expected_var);
  EXPECT_NEAR(sum_lag / n / var, 0.9, 0.01);  // lag-1 correlation 1 - theta dt
  // Mean reversion: from x0 = 1 the average path is (1 - theta dt)^t = 0.9^t.
  const int paths = 20000;
  std::vector<double> path_mean(11, 0.0);
  for (int p = 0; p < paths; ++p) {
    noise.set_state(0, 1.0);
    path_mean[0] += 1.0;
    for (int t = 1; t <= 10; ++t) {
      noise.Sample(t, rng, &out);
      path_mean[t] += out;
    }
  }
  for (int t = 0; t <= 10; ++t) {
    EXPECT_NEAR(path_mean[t] / paths, std::pow(0.9, t), 0.01) << t;
  }
  noise.Reset();
  EXPECT_EQ(noise.state()[0], 0.0);
}

TEST(ActionNoiseTest, ScaleDecaysToFloor) {
  Hyperparameters h(Values{{"noise", "gaussian"},
                           {"noise_sigma", "1"},
                           {"noise_scale", "1.0"},
                           {"noise_scale_min", "0.2"},
                           {"noise_scale_schedule", "linear"},
                           {"noise_scale_decay_steps", "100"}});
  const ActionNoiseConfig config = ReadActionNoiseConfig(h);
  ASSERT_TRUE(h.Finish().ok()) << h.Finish();
  ActionNoise noise = *ActionNoise::Make(config, 3);
  EXPECT_DOUBLE_EQ(noise.Scale(0), 1.0);
  EXPECT_DOUBLE_EQ(noise.Scale(50), 0.6);
  EXPECT_DOUBLE_EQ(noise.Scale(100), 0.2);
  EXPECT_DOUBLE_EQ(noise.Scale(1000), 0.2);
  // The samples carry the scale: same draws, scale 1 vs 0.2.
  Rng a(7), b(7);
  float early[3], late[3];
  noise.Sample(0, a, early);
  noise.Sample(500, b, late);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(late[i], 0.2f * early[i], 1e-6);
  // theta and dt are only read for OU; giving them with gaussian is an error.
  Hyperparameters bad(Values{{"noise_theta", "0.2"}});
  ReadActionNoiseConfig(bad);
  EXPECT_FALSE(bad.Finish().ok());
}

TEST(DdpgTest, SoftTargetUpdatesAfterEachTraining) {
  const Space obs = Space::Box(-1.0, 1.0, {2});
  const Space act = Space::Box(-1.0, 1.0, {1});
  auto agent = MakeDdpg(obs, act,
                        {{"hidden", "4"},
                         {"learning_starts", "0"},
                         {"batch_size", "2"},
                         {"tau", "0.5"},
                         {"actor_learning_rate", "0"},
                         {"critic_learning_rate", "0"}});
  for (float& p : agent->actor_target().Parameters()) p = 0.0f;
  for (float& p : agent->critic_target().Parameters()) p = 0.0f;
  const Tensor s = Tensor::Vector(std::vector<float>{0.1f, 0.2f});
  agent->Observe({s, Tensor::Vector(std::vector<float>{0.5f}), 1.0, s, false, false});
  // Learning rate 0: online unchanged, targets halfway.
  auto a = agent->actor().Parameters();
  auto at = agent->actor_target().Parameters();
  for (size_t i = 0; i < a.size(); ++i) EXPECT_FLOAT_EQ(at[i], 0.5f * a[i]);
  agent->Observe({s, Tensor::Vector(std::vector<float>{0.5f}), 1.0, s, false, false});
  auto c = agent->critic().Parameters();
  auto ct = agent->critic_target().Parameters();
  for (size_t i = 0; i < c.size(); ++i) EXPECT_FLOAT_EQ(ct[i], 0.75f * c[i]);
}

TEST(DdpgTest, SaveAndLoad) {
  const testing::ScratchDir scratch("gymrpc_ddpg_test");
  const std::string ddpg_path = scratch.Path("ddpg_agent");
  const std::string dqn_path = scratch.Path("dqn_agent");
  const Space obs = Space::Box(-1.0, 1.0, {3});
  const Space act = Space::Box(-2.0, 2.0, {1});
  auto a = MakeDdpg(obs, act, {{"hidden", "8"}}, 1);
  auto b = MakeDdpg(obs, act, {{"hidden", "8"}}, 2);
  ASSERT_TRUE(a->Save(ddpg_path).ok());
  ASSERT_TRUE(b->Load(ddpg_path).ok());
  const Tensor s = Tensor::Vector(std::vector<float>{0.3f, -0.1f, 0.9f});
  EXPECT_EQ(a->Act(s, false), b->Act(s, false));
  auto cp = a->critic().Parameters();
  auto bt = b->critic_target().Parameters();
  EXPECT_TRUE(std::equal(cp.begin(), cp.end(), bt.begin()));
  auto other = MakeDdpg(obs, Space::Box(-1.0, 1.0, {1}), {{"hidden", "8"}});
  EXPECT_TRUE(absl::StrContains(other->Load(ddpg_path).message(), "action_space"));
  // A DQN file is refused by DDPG and the other way round.
  Hyperparameters h(Values{{"hidden", "8"}});
  auto dqn = *DqnAgent::Make(obs, Space::Discrete(2), h, 0);
  ASSERT_TRUE(dqn->Save(dqn_path).ok());
  EXPECT_TRUE(absl::StrContains(b->Load(dqn_path).message(), "'dqn'"));
  EXPECT_TRUE(absl::StrContains(dqn->Load(ddpg_path).message(), "'ddpg'"));
}

// The actor loss -mean Q(s, clip(action_scale * mu(s), -1, 1)) differentiated by DdpgActorLoss
// and by central differences, for networks of the given hidden sizes.
void ExpectActorGradientMatches(const std::vector<int>& hidden, double action_scale) {
  using MlpD = nn::BasicMlp<double>;
  nn::MlpConfig actor_config{.input_size = 3,
                             .hidden_sizes = hidden,
                             .output_size = 2,
                             .hidden_activation = nn::Activation::kTanh,
                             .output_activation = nn::Activation::kTanh};
  nn::MlpConfig critic_config{.input_size = 5,
                              .hidden_sizes = hidden,
                              .output_size = 1,
                              .hidden_activation = nn::Activation::kTanh};
  MlpD actor = *MlpD::Create(actor_config, 3);
  MlpD critic = *MlpD::Create(critic_config, 4);
  // Larger output weights and one output pushed up, so that some actions clip under the scale
  // and others do not.
  actor.Weights(actor.num_layers() - 1) *= 4.0;
  actor.Biases(actor.num_layers() - 1) << 0.9, -0.2;
  Rng rng(10);
  Eigen::MatrixXd obs(3, 8);
  for (int i = 0; i < obs.size(); ++i) obs(i) = rng.Uniform(-1.0, 1.0);
  Eigen::MatrixXd work, grad_q;
  actor.ZeroGrad();
  const double loss = DdpgActorLoss<double>(actor, critic, obs, &work, &grad_q, action_scale);
  const std::vector<double> analytic(actor.Gradients().begin(), actor.Gradients().end());
  int clipped = 0;
  auto f = [&] {
    Eigen::MatrixXd input(5, 8);
    input.topRows(3) = obs;
    input.bottomRows(2) = (action_scale * actor.Forward(obs)->array()).cwiseMax(-1.0).cwiseMin(1.0);
    clipped = static_cast<int>((input.bottomRows(2).array().abs() == 1.0).count());
    return -critic.Forward(input)->mean();
  };
  EXPECT_NEAR(loss, f(), 1e-12);
  if (action_scale > 1.0) {
    EXPECT_GT(clipped, 0);
    EXPECT_LT(clipped, 16);
  }
  const std::vector<double> numeric = testing::NumericGradient(actor, f);
  double max_error = 0.0, max_grad = 0.0;
  for (size_t i = 0; i < analytic.size(); ++i) {
    max_error = std::max(max_error, std::abs(numeric[i] - analytic[i]));
    max_grad = std::max(max_grad, std::abs(analytic[i]));
  }
  EXPECT_GT(max_grad, 1e-3);
  EXPECT_LT(max_error, 1e-8);
}

TEST(DdpgTest, ActorGradientThroughAnActionScaleThatClips) {
  ExpectActorGradientMatches({6}, 1.0);
  ExpectActorGradientMatches({6}, 3.16);
}

TEST(DdpgTest, ActorGradientThroughDeepNetworks) {
  ExpectActorGradientMatches({6, 12, 24, 48, 24, 12}, 1.78);
}

TEST(DdpgTest, WhereEveryActionClipsTheActorGetsNoGradient) {
  using MlpD = nn::BasicMlp<double>;
  MlpD actor = *MlpD::Create({.input_size = 2,
                              .hidden_sizes = {4},
                              .output_size = 1,
                              .output_activation = nn::Activation::kTanh},
                             1);
  MlpD critic = *MlpD::Create({.input_size = 3, .hidden_sizes = {4}, .output_size = 1}, 2);
  actor.Biases(1).setConstant(2.0);  // tanh near 0.96 and more: clipped at a scale of 5.62
  actor.Weights(1).setConstant(0.01);
  Eigen::MatrixXd obs = Eigen::MatrixXd::Constant(2, 4, 0.5);
  Eigen::MatrixXd work, grad_q;
  actor.ZeroGrad();
  DdpgActorLoss<double>(actor, critic, obs, &work, &grad_q, 5.62);
  for (double g : actor.Gradients()) EXPECT_EQ(g, 0.0);
}

TEST(DdpgTest, ActionScaleSaturatesThePolicy) {
  const Space act = Space::Box({-2.0}, {2.0}, {1});
  for (double scale : {1.0, 1.78, 3.16, 5.62, 9.77}) {
    SCOPED_TRACE(scale);
    auto agent = MakeDdpg(Space::Box(-1.0, 1.0, {2}), act,
                          {{"hidden", ""}, {"action_scale", absl::StrCat(scale)}});
    agent->actor().Weights(0).setZero();
    agent->actor().Biases(0) << std::atanh(0.2f);
    const Tensor a = agent->Act(Tensor::Vector(std::vector<float>{0.0f, 0.0f}), false);
    const double u = std::min(1.0, scale * 0.2);
    EXPECT_NEAR(a.AsDouble(0), -2.0 + (u + 1.0) * 2.0, 1e-5);
  }
  Hyperparameters zero(Values{{"action_scale", "0"}});
  EXPECT_FALSE(DdpgAgent::Make(Space::Box(-1.0, 1.0, {2}), act, zero, 0).ok());
}

TEST(DdpgTest, ExponentialNoiseScaleDecaysEveryStepInTheActionsTaken) {
  // The noise a DDPG explores with at step t is exp(-decay t) * sigma * N(0, 1), drawn from the
  // agent's exploration stream: the "initial noise level" sigma and "decay noise level" decay.
  const double sigma = 0.3, decay = 0.01;
  const uint64_t seed = 5;
  auto agent = MakeDdpg(Space::Box(-1.0, 1.0, {1}), Space::Box({-2.0}, {2.0}, {1}),
                        {{"hidden", ""},
                         {"learning_starts", "0"},
                         {"batch_size", "1"},
                         {"actor_learning_rate", "0"},
                         {"critic_learning_rate", "0"},
                         {"noise_sigma", absl::StrCat(sigma)},
                         {"noise_scale_schedule", "exponential"},
                         {"noise_scale_decay", absl::StrCat(decay)}},
                        seed);
  agent->actor().Weights(0).setZero();
  agent->actor().Biases(0).setZero();  // mu(s) = 0: the action is the noise
  Rng noise_rng(StreamSeed(seed, RngStream::kExplore));
  const Tensor s = Tensor::Vector(std::vector<float>{0.0f});
  for (int t = 0; t < 300; ++t) {
    const double scale = std::exp(-decay * t);
    EXPECT_NEAR(agent->Metrics().at("noise_scale"), scale, 1e-12) << t;
    const Tensor a = agent->Act(s, true);
    const float noise = static_cast<float>(scale * sigma * noise_rng.Normal());
    const double expected = 2.0 * std::clamp(noise, -1.0f, 1.0f);
    ASSERT_NEAR(a.AsDouble(0), expected, 1e-5) << t;
    agent->Observe({s, a, 0.0, s, false, false});
  }
}

TEST(DdpgTest, NetworksOfAnyDepth) {
  const Space obs = Space::Box(-1.0, 1.0, {3});
  const Space act = Space::Box(-2.0, 2.0, {1});
  const Values values = {
      {"hidden", "6,12,24,48,24,12"}, {"learning_starts", "10"}, {"batch_size", "8"}};
  auto agent = MakeDdpg(obs, act, values, 1);
  EXPECT_EQ(agent->actor().layer_sizes(), (std::vector<int>{3, 6, 12, 24, 48, 24, 12, 1}));
  EXPECT_EQ(agent->critic().layer_sizes(), (std::vector<int>{4, 6, 12, 24, 48, 24, 12, 1}));
  EXPECT_EQ(agent->critic_target().layer_sizes(), agent->critic().layer_sizes());
  const std::vector<double> before = testing::ParametersOf(agent->actor());
  Rng rng(2);
  for (int i = 0; i < 60; ++i) {
    const Tensor s = Tensor::Vector(std::vector<float>{static_cast<float>(rng.Uniform(-1, 1)),
                                                       static_cast<float>(rng.Uniform(-1, 1)),
                                                       static_cast<float>(rng.Uniform(-1, 1))});
    const Tensor a = agent->Act(s, true);
    agent->Observe({s, a, -s.AsDouble(0) * s.AsDouble(0), s, false, false});
  }
  EXPECT_GT(testing::MaxDifference(before, agent->actor().Parameters()), 0.0);
  for (float p : agent->critic().Parameters()) ASSERT_TRUE(std::isfinite(p));
  const testing::ScratchDir scratch("gymrpc_ddpg_deep_test");
  ASSERT_TRUE(agent->Save(scratch.Path("deep")).ok());
  auto copy = MakeDdpg(obs, act, values, 2);
  ASSERT_TRUE(copy->Load(scratch.Path("deep")).ok());
  const Tensor s = Tensor::Vector(std::vector<float>{0.3f, -0.2f, 0.1f});
  EXPECT_EQ(agent->Act(s, false), copy->Act(s, false));
}

TEST(DdpgTest, LoadChecksTheActionScale) {
  const testing::ScratchDir scratch("gymrpc_ddpg_scale_test");
  const Space obs = Space::Box(-1.0, 1.0, {3});
  const Space act = Space::Box(-2.0, 2.0, {1});
  auto scaled = MakeDdpg(obs, act, {{"hidden", "8"}, {"action_scale", "3.16"}});
  auto plain = MakeDdpg(obs, act, {{"hidden", "8"}});
  ASSERT_TRUE(scaled->Save(scratch.Path("scaled")).ok());
  absl::Status status = plain->Load(scratch.Path("scaled"));
  EXPECT_TRUE(absl::StrContains(status.message(), "action_scale 3.16")) << status;
  // A file written before action_scale existed holds a policy of scale 1.
  AgentFile old;
  old.fields = {{"kind", "ddpg"},
                {"steps", "12"},
                {"observation_space", obs.ToString()},
                {"observation_scaling", "none"},
                {"action_space", act.ToString()}};
  old.networks = {nn::SerializeMlp(scaled->actor()), nn::SerializeMlp(scaled->critic())};
  ASSERT_TRUE(old.Save(scratch.Path("old")).ok());
  ASSERT_TRUE(plain->Load(scratch.Path("old")).ok());
  EXPECT_EQ(plain->steps(), 12);
  EXPECT_FALSE(scaled->Load(scratch.Path("old")).ok());
  EXPECT_EQ(scaled->steps(), 0);
}

TEST(DdpgTest, RejectsUnsupportedSpaces) {
  Hyperparameters h;
  EXPECT_FALSE(DdpgAgent::Make(Space::Box(-1.0, 1.0, {2}), Space::Discrete(2), h, 0).ok());
  Hyperparameters h2;
  EXPECT_FALSE(
      DdpgAgent::Make(Space::Box(-1.0, 1.0, {2}), Space::Box(-INFINITY, INFINITY, {1}), h2, 0)
          .ok());
}

using testing::GreedyMean;

std::unique_ptr<testing::InProcessEnv> MakeEnv(const std::string& id) {
  return testing::MakeInProcessEnv(id);
}

TEST(DdpgTest, LearnsPendulum) {
  auto env = MakeEnv("Pendulum-v1");
  auto eval_env = MakeEnv("Pendulum-v1");
  Values values = {{"hidden", "64,64"},
                   {"discount", "0.98"},
                   {"learning_starts", "1000"},
                   {"batch_size", "128"},
                   {"noise_sigma", "0.1"}};
  int64_t max_steps = 20000;
  if (const char* steps = std::getenv("GYMRPC_DDPG_STEPS")) max_steps = std::atoll(steps);
  if (const char* hidden = std::getenv("GYMRPC_DDPG_HIDDEN")) values["hidden"] = hidden;
  uint64_t seed = 0;
  if (const char* s = std::getenv("GYMRPC_DDPG_SEED")) seed = std::strtoull(s, nullptr, 10);
  auto agent = MakeDdpg(env->observation_space(), env->action_space(), values, seed);
  const double untrained = GreedyMean(*eval_env, *agent, 5, 1'000'000);
  const auto start = std::chrono::steady_clock::now();
  Tensor observation = env->Reset(0, {})->observation;
  double best = -1e9;
  int64_t steps_to_threshold = -1;
  for (int64_t step = 1; step <= max_steps; ++step) {
    const Tensor action = agent->Act(observation, true);
    absl::StatusOr<StepResult> s = env->Step(action);
    ASSERT_TRUE(s.ok()) << s.status();
    agent->Observe({observation, action, s->reward, s->observation, s->terminated, s->truncated});
    observation = s->observation;
    if (s->terminated || s->truncated) {
      agent->EndEpisode();
      observation = env->Reset(std::nullopt, {})->observation;
    }
    if (step % 2000 == 0) {
      const double mean = GreedyMean(*eval_env, *agent, 10, 1'000'000);
      best = std::max(best, mean);
      if (std::getenv("GYMRPC_VERBOSE") != nullptr) {
        std::fprintf(stderr, "step %lld greedy mean %.1f %s\n", static_cast<long long>(step), mean,
                     absl::StrCat("critic_loss=", agent->Metrics().at("critic_loss")).c_str());
      }
      if (mean >= -200.0) {
        steps_to_threshold = step;
        break;
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr,
               "Pendulum-v1 DDPG: untrained %.1f, steps to greedy mean >= -200: %lld (best %.1f), "
               "%.1f s\n",
               untrained, static_cast<long long>(steps_to_threshold), best, seconds);
  EXPECT_LT(untrained, -600.0);
  EXPECT_GT(steps_to_threshold, 0) << "best greedy mean " << best;
}

}  // namespace
}  // namespace gymrpc::agents
