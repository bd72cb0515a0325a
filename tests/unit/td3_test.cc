// TD3: the target (twin minimum, smoothing noise clipped, actions clipped, termination) by
// hand; two whole updates against an independent implementation in double (critic and actor
// gradients by finite differences, Adam's first step, the policy delay, the Polyak targets);
// exploring actions in bounds; save and load; spaces and settings refused.
#include "rl/agents/td3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/ddpg.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/nn/mlp.h"
#include "tests/scratch_dir.h"
#include "tests/unit/network_checks.h"

namespace gymrpc::agents {
namespace {

using Values = std::map<std::string, std::string>;
using MlpD = nn::BasicMlp<double>;

std::unique_ptr<Td3Agent> MakeTd3(const Space& observation_space, const Space& action_space,
                                  const Values& values, uint64_t seed = 0) {
  Hyperparameters h(values);
  absl::StatusOr<std::unique_ptr<Td3Agent>> agent =
      Td3Agent::Make(observation_space, action_space, h, seed);
  if (!agent.ok()) {
    std::fprintf(stderr, "Make failed: %s\n", agent.status().ToString().c_str());
    std::abort();
  }
  return *std::move(agent);
}

Eigen::RowVectorXf Row(std::initializer_list<float> values) {
  Eigen::RowVectorXf row(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (float v : values) row(i++) = v;
  return row;
}

TEST(Td3Test, TargetTakesTheTwinMinimumOfTheSmoothedAction) {
  // One observation element and one action element, linear networks: mu_target(s') = 0.8,
  // Q1_target = 2 s' + u, Q2_target = s' + 3 u - 0.5.
  auto agent = MakeTd3(Space::Box(-5.0, 5.0, {1}), Space::Box(-1.0, 1.0, {1}),
                       {{"hidden", ""}, {"discount", "0.9"}, {"target_noise_clip", "0.5"}});
  agent->actor_target().Weights(0).setZero();
  agent->actor_target().Biases(0) << std::atanh(0.8f);
  agent->critic1_target().Weights(0) << 2.0f, 1.0f;
  agent->critic1_target().Biases(0) << 0.0f;
  agent->critic2_target().Weights(0) << 1.0f, 3.0f;
  agent->critic2_target().Biases(0) << -0.5f;
  ReplayBuffer::Batch batch;
  batch.observations = Eigen::MatrixXf::Zero(1, 3);
  batch.actions = Eigen::MatrixXf::Zero(1, 3);
  batch.rewards = Row({1.0f, 0.5f, -1.0f});
  batch.next_observations = Row({0.5f, -1.0f, 0.2f});
  batch.terminated = Row({0.0f, 0.0f, 1.0f});
  // Noise 0.3 takes the action past 1 (clipped to 1); -0.9 is clipped to -0.5 (u' = 0.3).
  const Eigen::MatrixXf noise = Row({0.3f, -0.9f, 0.1f});
  Eigen::RowVectorXf y;
  agent->ComputeTargets(batch, noise, &y);
  ASSERT_EQ(y.size(), 3);
  // Sample 0: u' = 1, Q1 = 2, Q2 = 3; sample 1: u' = 0.3, Q1 = -1.7, Q2 = -0.6.
  EXPECT_NEAR(y(0), 1.0 + 0.9 * 2.0, 1e-5);
  EXPECT_NEAR(y(1), 0.5 + 0.9 * -1.7, 1e-5);
  EXPECT_NEAR(y(2), -1.0, 1e-6);  // terminated: no bootstrap
}

TEST(Td3Test, TargetActionCarriesTheActionScale) {
  auto agent = MakeTd3(Space::Box(-5.0, 5.0, {1}), Space::Box(-1.0, 1.0, {1}),
                       {{"hidden", ""}, {"discount", "1"}, {"action_scale", "2"}});
  agent->actor_target().Weights(0).setZero();
  agent->actor_target().Biases(0) << std::atanh(0.3f);
  agent->critic1_target().Weights(0) << 0.0f, 1.0f;  // Q = u'
  agent->critic1_target().Biases(0) << 0.0f;
  agent->critic2_target().Weights(0) << 0.0f, 1.0f;
  agent->critic2_target().Biases(0) << 0.0f;
  ReplayBuffer::Batch batch;
  batch.observations = Eigen::MatrixXf::Zero(1, 2);
  batch.actions = Eigen::MatrixXf::Zero(1, 2);
  batch.rewards = Row({0.0f, 0.0f});
  batch.next_observations = Row({0.0f, 0.0f});
  batch.terminated = Row({0.0f, 0.0f});
  Eigen::RowVectorXf y;
  agent->ComputeTargets(batch, Row({0.0f, 0.5f}), &y);
  EXPECT_NEAR(y(0), 0.6, 1e-5);  // 2 * 0.3
  EXPECT_NEAR(y(1), 1.0, 1e-6);  // 0.6 + 0.5, clipped
}

// Q(s, u) in double for observations (k x b) and actions (m x b).
Eigen::RowVectorXd Q(MlpD& critic, const Eigen::MatrixXd& observations,
                     const Eigen::MatrixXd& actions) {
  Eigen::MatrixXd input(observations.rows() + actions.rows(), observations.cols());
  input << observations, actions;
  return critic.Forward(input)->row(0);
}

TEST(Td3Test, TwoUpdatesMatchAnIndependentImplementation) {
  const double gamma = 0.9, tau = 0.1, actor_lr = 0.01, critic_lr = 0.02, action_scale = 1.5;
  const double sigma_clip = 0.5;
  auto agent = MakeTd3(Space::Box(-1.0, 1.0, {3}), Space::Box(-2.0, 2.0, {2}),
                       {{"hidden", "5"},
                        {"activation", "tanh"},
                        {"discount", absl::StrCat(gamma)},
                        {"tau", absl::StrCat(tau)},
                        {"actor_learning_rate", absl::StrCat(actor_lr)},
                        {"critic_learning_rate", absl::StrCat(critic_lr)},
                        {"action_scale", absl::StrCat(action_scale)},
                        {"batch_size", "6"}});
  Rng rng(21);
  for (nn::Mlp* net :
       {&agent->actor(), &agent->critic1(), &agent->critic2(), &agent->actor_target(),
        &agent->critic1_target(), &agent->critic2_target()}) {
    testing::Randomize(*net, rng);
  }
  const int b = 6;
  ReplayBuffer::Batch batch;
  batch.observations.resize(3, b);
  batch.next_observations.resize(3, b);
  batch.actions.resize(2, b);
  batch.rewards.resize(b);
  batch.terminated.resize(b);
  Eigen::MatrixXf noise(2, b);
  for (int j = 0; j < b; ++j) {
    for (int i = 0; i < 3; ++i) {
      batch.observations(i, j) = static_cast<float>(rng.Uniform(-1, 1));
      batch.next_observations(i, j) = static_cast<float>(rng.Uniform(-1, 1));
    }
    for (int i = 0; i < 2; ++i) {
      batch.actions(i, j) = static_cast<float>(rng.Uniform(-1, 1));
      noise(i, j) = static_cast<float>(rng.Uniform(-0.8, 0.8));  // some beyond the clip
    }
    batch.rewards(j) = static_cast<float>(rng.Uniform(-2, 2));
    batch.terminated(j) = j == 2 ? 1.0f : 0.0f;
  }
  const Eigen::MatrixXd s = batch.observations.cast<double>();
  const Eigen::MatrixXd s_next = batch.next_observations.cast<double>();
  const Eigen::MatrixXd u = batch.actions.cast<double>();

  // The policy's action clip(k mu(s), -1, 1) of a double network.
  auto policy = [&](MlpD& actor, const Eigen::MatrixXd& obs) {
    return Eigen::MatrixXd(
        (action_scale * actor.Forward(obs)->array()).cwiseMax(-1.0).cwiseMin(1.0));
  };
  MlpD actor_target = testing::ToDouble(agent->actor_target());
  MlpD critic1_target = testing::ToDouble(agent->critic1_target());
  MlpD critic2_target = testing::ToDouble(agent->critic2_target());
  const std::vector<double> actor0 = testing::ParametersOf(agent->actor());
  const std::vector<double> actor_target0 = testing::ParametersOf(agent->actor_target());
  const std::vector<double> critic_target0[2] = {testing::ParametersOf(agent->critic1_target()),
                                                 testing::ParametersOf(agent->critic2_target())};
  const Eigen::MatrixXd clipped_noise =
      noise.cast<double>().cwiseMax(-sigma_clip).cwiseMin(sigma_clip);
  const Eigen::MatrixXd u_next =
      (policy(actor_target, s_next) + clipped_noise).cwiseMax(-1.0).cwiseMin(1.0);
  const Eigen::RowVectorXd q_next =
      Q(critic1_target, s_next, u_next).cwiseMin(Q(critic2_target, s_next, u_next));
  const Eigen::RowVectorXd y =
      batch.rewards.cast<double>().array() +
      gamma * (1.0 - batch.terminated.cast<double>().array()) * q_next.array();

  // Update 1: both critics regress onto y by one Adam step; the actor and targets wait.
  MlpD critics[2] = {testing::ToDouble(agent->critic1()), testing::ToDouble(agent->critic2())};
  agent->TrainOnBatch(batch, noise);
  EXPECT_EQ(agent->updates(), 1);
  nn::Mlp* agent_critics[2] = {&agent->critic1(), &agent->critic2()};
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c);
    MlpD& critic = critics[c];
    const std::vector<double> numeric =
        testing::NumericGradient(critic, [&] { return (Q(critic, s, u) - y).squaredNorm() / b; });
    EXPECT_LT(testing::MaxDifference(numeric, agent_critics[c]->Gradients()), 1e-5);
    const std::vector<double> before(critic.Parameters().begin(), critic.Parameters().end());
    const std::vector<double> expected =
        testing::AdamFirstStep(before, agent_critics[c]->Gradients(), critic_lr);
    EXPECT_LT(testing::MaxDifference(expected, agent_critics[c]->Parameters()), 1e-6);
  }
  EXPECT_EQ(testing::MaxDifference(actor0, agent->actor().Parameters()), 0.0);
  EXPECT_EQ(testing::MaxDifference(actor_target0, agent->actor_target().Parameters()), 0.0);
  EXPECT_EQ(testing::MaxDifference(critic_target0[0], agent->critic1_target().Parameters()), 0.0);

  // Update 2 (the policy delay's): critics again, then the actor on critic 1 as just updated,
  // then every target moves tau of the way.
  agent->TrainOnBatch(batch, noise);
  EXPECT_EQ(agent->updates(), 2);
  MlpD actor = testing::ToDouble(agent->actor());
  for (size_t i = 0; i < actor0.size(); ++i) actor.Parameters()[i] = actor0[i];
  MlpD critic1 = testing::ToDouble(agent->critic1());
  const std::vector<double> numeric =
      testing::NumericGradient(actor, [&] { return -Q(critic1, s, policy(actor, s)).mean(); });
  EXPECT_LT(testing::MaxDifference(numeric, agent->actor().Gradients()), 1e-5);
  const std::vector<double> expected_actor =
      testing::AdamFirstStep(actor0, agent->actor().Gradients(), actor_lr);
  EXPECT_LT(testing::MaxDifference(expected_actor, agent->actor().Parameters()), 1e-6);
  auto expect_polyak = [&](const std::vector<double>& target_before, nn::Mlp& online,
                           nn::Mlp& target) {
    std::vector<double> expected(target_before.size());
    for (size_t i = 0; i < expected.size(); ++i) {
      expected[i] = tau * online.Parameters()[i] + (1 - tau) * target_before[i];
    }
    EXPECT_LT(testing::MaxDifference(expected, target.Parameters()), 1e-6);
  };
  expect_polyak(actor_target0, agent->actor(), agent->actor_target());
  expect_polyak(critic_target0[0], agent->critic1(), agent->critic1_target());
  expect_polyak(critic_target0[1], agent->critic2(), agent->critic2_target());
  const std::map<std::string, double> metrics = agent->Metrics();
  EXPECT_GT(metrics.at("critic_loss"), 0.0);
  EXPECT_NE(metrics.at("actor_loss"), 0.0);
}

TEST(Td3Test, PolicyDelayCountsCriticUpdates) {
  auto agent = MakeTd3(
      Space::Box(-1.0, 1.0, {2}), Space::Box(-1.0, 1.0, {1}),
      {{"hidden", "4"}, {"learning_starts", "0"}, {"batch_size", "2"}, {"policy_delay", "3"}});
  const Tensor s = Tensor::Vector(std::vector<float>{0.1f, 0.2f});
  std::vector<double> actor = testing::ParametersOf(agent->actor());
  for (int step = 1; step <= 9; ++step) {
    agent->Observe({s, Tensor::Vector(std::vector<float>{0.5f}), 1.0, s, false, false});
    const std::vector<double> now = testing::ParametersOf(agent->actor());
    EXPECT_EQ(now != actor, step % 3 == 0) << step;
    actor = now;
  }
  EXPECT_EQ(agent->updates(), 9);
}

TEST(Td3Test, ExploringActionsStayInBounds) {
  const Space act = Space::Box({-2.0, 0.0}, {2.0, 10.0}, {2});
  auto agent = MakeTd3(Space::Box(-1.0, 1.0, {3}), act,
                       {{"learning_starts", "10"}, {"noise_sigma", "5"}, {"batch_size", "4"}});
  const Tensor s = Tensor::Vector(std::vector<float>{0.0f, 0.0f, 0.0f});
  for (int i = 0; i < 40; ++i) {
    const Tensor e = agent->Act(s, true);
    EXPECT_TRUE(act.Contains(e)) << e.DebugString();
    agent->Observe({s, e, 0.0, s, false, false});
  }
  EXPECT_TRUE(act.Contains(agent->Act(s, false)));
}

TEST(Td3Test, SaveAndLoad) {
  const testing::ScratchDir scratch("gymrpc_td3_test");
  const Space obs = Space::Box(-1.0, 1.0, {3});
  const Space act = Space::Box(-2.0, 2.0, {1});
  auto a = MakeTd3(obs, act, {{"hidden", "8"}}, 1);
  auto b = MakeTd3(obs, act, {{"hidden", "8"}}, 2);
  const Tensor s = Tensor::Vector(std::vector<float>{0.3f, -0.1f, 0.9f});
  for (int i = 0; i < 5; ++i) a->Observe({s, a->Act(s, true), 0.0, s, false, false});
  ASSERT_TRUE(a->Save(scratch.Path("td3")).ok());
  ASSERT_TRUE(b->Load(scratch.Path("td3")).ok());
  EXPECT_EQ(b->steps(), 5);
  EXPECT_EQ(a->Act(s, false), b->Act(s, false));
  EXPECT_EQ(testing::ParametersOf(a->critic2()), testing::ParametersOf(b->critic2_target()));
  EXPECT_EQ(testing::ParametersOf(a->critic1()), testing::ParametersOf(b->critic1_target()));
  EXPECT_EQ(testing::ParametersOf(a->actor()), testing::ParametersOf(b->actor_target()));
  // Another action scale, other spaces, other networks, other kinds: refused, nothing changed.
  const std::vector<double> before = testing::ParametersOf(b->actor());
  auto scaled = MakeTd3(obs, act, {{"hidden", "8"}, {"action_scale", "5.62"}});
  EXPECT_TRUE(absl::StrContains(scaled->Load(scratch.Path("td3")).message(), "action_scale"));
  auto other = MakeTd3(obs, Space::Box(-1.0, 1.0, {1}), {{"hidden", "8"}});
  EXPECT_TRUE(absl::StrContains(other->Load(scratch.Path("td3")).message(), "action_space"));
  auto wider = MakeTd3(obs, act, {{"hidden", "9"}});
  EXPECT_FALSE(wider->Load(scratch.Path("td3")).ok());
  Hyperparameters h(Values{{"hidden", "8"}});
  auto ddpg = *DdpgAgent::Make(obs, act, h, 0);
  ASSERT_TRUE(ddpg->Save(scratch.Path("ddpg")).ok());
  EXPECT_TRUE(absl::StrContains(b->Load(scratch.Path("ddpg")).message(), "'ddpg'"));
  EXPECT_TRUE(absl::StrContains(ddpg->Load(scratch.Path("td3")).message(), "'td3'"));
  EXPECT_EQ(testing::ParametersOf(b->actor()), before);
  EXPECT_EQ(b->steps(), 5);
}

TEST(Td3Test, RejectsUnsupportedSpacesAndSettings) {
  Hyperparameters h;
  EXPECT_FALSE(Td3Agent::Make(Space::Box(-1.0, 1.0, {2}), Space::Discrete(2), h, 0).ok());
  Hyperparameters h2;
  EXPECT_FALSE(
      Td3Agent::Make(Space::Box(-1.0, 1.0, {2}), Space::Box(-INFINITY, INFINITY, {1}), h2, 0).ok());
  for (const Values& bad : {Values{{"policy_delay", "0"}}, Values{{"target_policy_noise", "-1"}},
                            Values{{"action_scale", "0"}}, Values{{"polcy_delay", "2"}}}) {
    Hyperparameters hyperparameters(bad);
    EXPECT_FALSE(
        Td3Agent::Make(Space::Box(-1.0, 1.0, {2}), Space::Box(-1.0, 1.0, {1}), hyperparameters, 0)
            .ok())
        << bad.begin()->first;
  }
}

TEST(Td3Test, MadeByNameWithItsTunedPendulumSettings) {
  absl::StatusOr<std::map<std::string, std::string>> tuned =
      TunedHyperparameters("td3", "Pendulum-v1");
  ASSERT_TRUE(tuned.ok()) << tuned.status();
  Hyperparameters h(*tuned);
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent("td3", Space::Box({-1.0, -1.0, -8.0}, {1.0, 1.0, 8.0}, {3}),
                Space::Box({-2.0}, {2.0}, {1}), h, 0);
  EXPECT_TRUE(agent.ok()) << agent.status();
}

}  // namespace
}  // namespace gymrpc::agents
