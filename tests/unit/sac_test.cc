// SAC: the squashed Gaussian's log-probability against the densities written out; the actor's
// reparameterised gradient (through the sample, the tanh, the log-std clip and the twin
// minimum) by finite differences; the target with its entropy term by hand; a whole update
// against an independent implementation in double (critics, actor, entropy coefficient,
// Polyak targets); acting; save and load; settings refused.
#include "rl/agents/sac.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/squashed_gaussian.h"
#include "rl/agents/td3.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/nn/mlp.h"
#include "tests/scratch_dir.h"
#include "tests/unit/network_checks.h"

namespace gymrpc::agents {
namespace {

using Values = std::map<std::string, std::string>;
using MlpD = nn::BasicMlp<double>;

std::unique_ptr<SacAgent> MakeSac(const Space& observation_space, const Space& action_space,
                                  const Values& values, uint64_t seed = 0) {
  Hyperparameters h(values);
  absl::StatusOr<std::unique_ptr<SacAgent>> agent =
      SacAgent::Make(observation_space, action_space, h, seed);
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

// The written-out density, for one sample: log N(x; mean, std) - log(1 - tanh(x)^2) summed over
// the action's elements, with x = mean + std eps and std = exp(clip(log_std, -20, 2)).
struct Sample {
  Eigen::VectorXd action;
  double log_prob = 0.0;
};
Sample DirectSample(const Eigen::VectorXd& out, const Eigen::VectorXd& eps) {
  const Eigen::Index m = eps.size();
  Sample sample;
  sample.action.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double std = std::exp(std::clamp(out(m + i), -20.0, 2.0));
    const double x = out(i) + std * eps(i);
    // (x - mean) / std is eps; written so, a tiny std loses no digits.
    sample.action(i) = std::tanh(x);
    sample.log_prob += -0.5 * eps(i) * eps(i) - std::log(std * std::sqrt(2.0 * std::numbers::pi)) -
                       std::log(1.0 - std::tanh(x) * std::tanh(x));
  }
  return sample;
}

TEST(SquashedGaussianTest, LogProbabilityIsTheDensityWrittenOut) {
  Eigen::MatrixXd out(4, 3);
  out << 0.3, -1.0, 0.0,          //
      -0.5, 2.0, 0.1,             //
      std::log(0.4), 5.0, -30.0,  // log std, clipped to 2 and to -20 in columns 1 and 2
      0.0, std::log(0.2), 1.0;
  Eigen::MatrixXd eps(2, 3);
  eps << 1.2, -0.4, 0.7,  //
      -0.3, 0.9, -1.5;
  Eigen::MatrixXd actions;
  RowVectorX<double> log_prob;
  SquashedGaussianSample<double>(out, eps, &actions, &log_prob);
  for (int j = 0; j < 3; ++j) {
    const Sample direct = DirectSample(out.col(j), eps.col(j));
    EXPECT_NEAR(log_prob(j), direct.log_prob, 1e-9) << j;
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(actions(i, j), direct.action(i), 1e-12);
  }
  // Saturated tanh: the exact correction stays finite where 1 - tanh(x)^2 rounds to 0.
  EXPECT_NEAR(LogTanhDerivative(30.0), 2.0 * (std::log(2.0) - 30.0), 1e-9);
  EXPECT_NEAR(LogTanhDerivative(-30.0), 2.0 * (std::log(2.0) - 30.0), 1e-9);
  EXPECT_NEAR(LogTanhDerivative(0.5), std::log(1.0 - std::tanh(0.5) * std::tanh(0.5)), 1e-12);
}

TEST(SacTest, ActorGradientMatchesFiniteDifferences) {
  nn::MlpConfig actor_config{.input_size = 3,
                             .hidden_sizes = {6},
                             .output_size = 4,
                             .hidden_activation = nn::Activation::kTanh};
  nn::MlpConfig critic_config{.input_size = 5,
                              .hidden_sizes = {7},
                              .output_size = 1,
                              .hidden_activation = nn::Activation::kTanh};
  MlpD actor = *MlpD::Create(actor_config, 1);
  MlpD critic1 = *MlpD::Create(critic_config, 2);
  // A second critic close to the first, so that the minimum switches between them.
  MlpD critic2 = critic1;
  Rng rng(9);
  for (int i = 0; i < 7; ++i) critic2.Weights(1)(0, i) += rng.Uniform(-0.3, 0.3);
  // The first action's log std below its bound of -20 (clipped: no gradient through it; the
  // upper bound's std of e^2 would take tanh where the written-out correction below loses its
  // digits), the means spread so that tanh bends.
  actor.Biases(1) << 0.8, -0.4, -21.0, -0.5;
  actor.Weights(1) *= 3.0;
  const int b = 10;
  Eigen::MatrixXd obs(3, b), noise(2, b);
  for (int i = 0; i < obs.size(); ++i) obs(i) = rng.Uniform(-1.0, 1.0);
  for (int i = 0; i < noise.size(); ++i) noise(i) = rng.Normal();
  const double alpha = 0.3;
  SacActorWork<double> work;
  actor.ZeroGrad();
  critic1.ZeroGrad();
  critic2.ZeroGrad();
  const double loss = SacActorLoss<double>(actor, critic1, critic2, obs, noise, alpha, &work);
  const std::vector<double> analytic(actor.Gradients().begin(), actor.Gradients().end());
  for (double g : critic1.Gradients()) EXPECT_EQ(g, 0.0);
  for (double g : critic2.Gradients()) EXPECT_EQ(g, 0.0);
  int first_critic = 0;
  auto f = [&] {
    const Eigen::MatrixXd out = *actor.Forward(obs);
    double total = 0.0;
    first_critic = 0;
    for (int j = 0; j < b; ++j) {
      const Sample s = DirectSample(out.col(j), noise.col(j));
      Eigen::VectorXd input(5);
      input << obs.col(j), s.action;
      const double q1 = (*critic1.Forward(input))(0, 0);
      const double q2 = (*critic2.Forward(input))(0, 0);
      if (q1 <= q2) ++first_critic;
      total += alpha * s.log_prob - std::min(q1, q2);
    }
    return total / b;
  };
  EXPECT_NEAR(loss, f(), 1e-9);
  EXPECT_GT(first_critic, 0);  // the minimum takes each critic somewhere
  EXPECT_LT(first_critic, b);
  const std::vector<double> numeric = testing::NumericGradient(actor, f);
  double max_error = 0.0, max_grad = 0.0;
  for (size_t i = 0; i < analytic.size(); ++i) {
    max_error = std::max(max_error, std::abs(numeric[i] - analytic[i]));
    max_grad = std::max(max_grad, std::abs(analytic[i]));
  }
  EXPECT_GT(max_grad, 1e-2);
  EXPECT_LT(max_error, 1e-7);
  // The log std of the first action is as good as constant (std ~ 1e-9): its bias's gradient is
  // the direct -alpha / b of log pi from each sample inside the clip's bounds, and nothing from
  // the others.
  const Eigen::MatrixXd out = *actor.Forward(obs);
  const int inside = static_cast<int>((out.row(2).array() >= -20.0).count());
  EXPECT_GT(inside, 0);
  EXPECT_LT(inside, b);
  EXPECT_NEAR(actor.BiasGradients(1)(2), -alpha / b * inside, 1e-8);
}

TEST(SacTest, TargetHasTheTwinMinimumAndTheEntropyTerm) {
  // One observation and one action element, linear networks: mean 0.2, std 0.5 for every s';
  // Q1_target = s' + 2 u, Q2_target = 2 s' + u; a fixed alpha of 0.2.
  auto agent = MakeSac(Space::Box(-5.0, 5.0, {1}), Space::Box(-1.0, 1.0, {1}),
                       {{"hidden", ""}, {"discount", "0.9"}, {"ent_coef", "0.2"}});
  agent->actor().Weights(0).setZero();
  agent->actor().Biases(0) << 0.2f, std::log(0.5f);
  agent->critic1_target().Weights(0) << 1.0f, 2.0f;
  agent->critic1_target().Biases(0) << 0.0f;
  agent->critic2_target().Weights(0) << 2.0f, 1.0f;
  agent->critic2_target().Biases(0) << 0.0f;
  ReplayBuffer::Batch batch;
  batch.observations = Eigen::MatrixXf::Zero(1, 3);
  batch.actions = Eigen::MatrixXf::Zero(1, 3);
  batch.rewards = Row({1.0f, -0.5f, 2.0f});
  batch.next_observations = Row({0.5f, -1.0f, 0.3f});
  batch.terminated = Row({0.0f, 0.0f, 1.0f});
  const Eigen::MatrixXf next_noise = Row({1.0f, -2.0f, 0.5f});
  Eigen::RowVectorXf y;
  agent->ComputeTargets(batch, next_noise, &y);
  for (int j = 0; j < 3; ++j) {
    const double s = batch.next_observations(j);
    const double x = 0.2 + 0.5 * next_noise(j);
    const double u = std::tanh(x);
    const double log_prob = -0.5 * next_noise(j) * next_noise(j) - std::log(0.5) -
                            0.5 * std::log(2 * std::numbers::pi) - std::log(1 - u * u);
    const double soft_q = std::min(s + 2 * u, 2 * s + u) - 0.2 * log_prob;
    const double expected = batch.rewards(j) + (j == 2 ? 0.0 : 0.9 * soft_q);
    EXPECT_NEAR(y(j), expected, 1e-5) << j;
  }
}

TEST(SacTest, OneUpdateMatchesAnIndependentImplementation) {
  const double gamma = 0.9, tau = 0.1, actor_lr = 0.01, critic_lr = 0.02, ent_lr = 0.05;
  const double alpha = 0.5;
  auto agent = MakeSac(Space::Box(-1.0, 1.0, {3}), Space::Box(-2.0, 2.0, {2}),
                       {{"hidden", "5"},
                        {"activation", "tanh"},
                        {"discount", absl::StrCat(gamma)},
                        {"tau", absl::StrCat(tau)},
                        {"actor_learning_rate", absl::StrCat(actor_lr)},
                        {"critic_learning_rate", absl::StrCat(critic_lr)},
                        {"ent_coef_learning_rate", absl::StrCat(ent_lr)},
                        {"ent_coef_initial", absl::StrCat(alpha)},
                        {"batch_size", "6"}});
  EXPECT_DOUBLE_EQ(agent->target_entropy(), -2.0);
  EXPECT_NEAR(agent->ent_coef(), alpha, 1e-7);
  Rng rng(23);
  for (nn::Mlp* net : {&agent->actor(), &agent->critic1(), &agent->critic2(),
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
  Eigen::MatrixXf noise(2, b), next_noise(2, b);
  for (int j = 0; j < b; ++j) {
    for (int i = 0; i < 3; ++i) {
      batch.observations(i, j) = static_cast<float>(rng.Uniform(-1, 1));
      batch.next_observations(i, j) = static_cast<float>(rng.Uniform(-1, 1));
    }
    for (int i = 0; i < 2; ++i) {
      batch.actions(i, j) = static_cast<float>(rng.Uniform(-1, 1));
      noise(i, j) = static_cast<float>(rng.Normal());
      next_noise(i, j) = static_cast<float>(rng.Normal());
    }
    batch.rewards(j) = static_cast<float>(rng.Uniform(-2, 2));
    batch.terminated(j) = j == 4 ? 1.0f : 0.0f;
  }
  const Eigen::MatrixXd s = batch.observations.cast<double>();
  const Eigen::MatrixXd s_next = batch.next_observations.cast<double>();
  const Eigen::MatrixXd u = batch.actions.cast<double>();
  auto q = [](MlpD& critic, const Eigen::VectorXd& obs, const Eigen::VectorXd& action) {
    Eigen::VectorXd input(obs.size() + action.size());
    input << obs, action;
    return (*critic.Forward(input))(0, 0);
  };

  MlpD actor = testing::ToDouble(agent->actor());
  MlpD critic_targets[2] = {testing::ToDouble(agent->critic1_target()),
                            testing::ToDouble(agent->critic2_target())};
  MlpD critics[2] = {testing::ToDouble(agent->critic1()), testing::ToDouble(agent->critic2())};
  const std::vector<double> actor0 = testing::ParametersOf(agent->actor());
  std::vector<double> target0[2] = {testing::ParametersOf(agent->critic1_target()),
                                    testing::ParametersOf(agent->critic2_target())};
  Eigen::RowVectorXd y(b);
  for (int j = 0; j < b; ++j) {
    const Sample next =
        DirectSample(actor.Forward(s_next.col(j))->col(0), next_noise.col(j).cast<double>());
    const double soft_q = std::min(q(critic_targets[0], s_next.col(j), next.action),
                                   q(critic_targets[1], s_next.col(j), next.action)) -
                          alpha * next.log_prob;
    y(j) = batch.rewards(j) + gamma * (1.0 - batch.terminated(j)) * soft_q;
  }

  agent->TrainOnBatch(batch, noise, next_noise);

  // Critics: half the sum of both mean squared errors, one Adam step each.
  nn::Mlp* agent_critics[2] = {&agent->critic1(), &agent->critic2()};
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c);
    MlpD& critic = critics[c];
    const std::vector<double> numeric = testing::NumericGradient(critic, [&] {
      double sum = 0.0;
      for (int j = 0; j < b; ++j) sum += std::pow(q(critic, s.col(j), u.col(j)) - y(j), 2);
      return 0.5 * sum / b;
    });
    EXPECT_LT(testing::MaxDifference(numeric, agent_critics[c]->Gradients()), 1e-5);
    const std::vector<double> before(critic.Parameters().begin(), critic.Parameters().end());
    EXPECT_LT(testing::MaxDifference(
                  testing::AdamFirstStep(before, agent_critics[c]->Gradients(), critic_lr),
                  agent_critics[c]->Parameters()),
              1e-6);
  }
  // The actor, on the critics just updated, with the alpha from before the update.
  MlpD new_critics[2] = {testing::ToDouble(agent->critic1()), testing::ToDouble(agent->critic2())};
  double mean_log_prob = 0.0;
  auto actor_loss = [&] {
    double total = 0.0;
    mean_log_prob = 0.0;
    const Eigen::MatrixXd out = *actor.Forward(s);
    for (int j = 0; j < b; ++j) {
      const Sample sample = DirectSample(out.col(j), noise.col(j).cast<double>());
      total += alpha * sample.log_prob - std::min(q(new_critics[0], s.col(j), sample.action),
                                                  q(new_critics[1], s.col(j), sample.action));
      mean_log_prob += sample.log_prob / b;
    }
    return total / b;
  };
  const std::vector<double> numeric = testing::NumericGradient(actor, actor_loss);
  EXPECT_LT(testing::MaxDifference(numeric, agent->actor().Gradients()), 1e-5);
  EXPECT_LT(
      testing::MaxDifference(testing::AdamFirstStep(actor0, agent->actor().Gradients(), actor_lr),
                             agent->actor().Parameters()),
      1e-6);
  // alpha: one Adam step on log alpha down the gradient -(mean log pi + target entropy).
  actor_loss();
  const double gradient = -(mean_log_prob - 2.0);
  const double log_alpha = std::log(alpha) - ent_lr * gradient / (std::abs(gradient) + 1e-8);
  EXPECT_NEAR(agent->ent_coef(), std::exp(log_alpha), 1e-6);
  EXPECT_NEAR(agent->Metrics().at("entropy"), -mean_log_prob, 1e-5);
  // Targets: tau of the way to the updated critics.
  nn::Mlp* agent_targets[2] = {&agent->critic1_target(), &agent->critic2_target()};
  for (int c = 0; c < 2; ++c) {
    std::vector<double> expected(target0[c].size());
    for (size_t i = 0; i < expected.size(); ++i) {
      expected[i] = tau * agent_critics[c]->Parameters()[i] + (1 - tau) * target0[c][i];
    }
    EXPECT_LT(testing::MaxDifference(expected, agent_targets[c]->Parameters()), 1e-6);
  }
  EXPECT_EQ(agent->updates(), 1);
}

TEST(SacTest, AFixedEntropyCoefficientStays) {
  auto agent = MakeSac(
      Space::Box(-1.0, 1.0, {2}), Space::Box(-1.0, 1.0, {1}),
      {{"hidden", "4"}, {"learning_starts", "0"}, {"batch_size", "2"}, {"ent_coef", "0.05"}});
  const Tensor s = Tensor::Vector(std::vector<float>{0.1f, 0.2f});
  for (int i = 0; i < 5; ++i) agent->Observe({s, agent->Act(s, true), 1.0, s, false, false});
  EXPECT_EQ(agent->updates(), 5);
  EXPECT_DOUBLE_EQ(agent->ent_coef(), 0.05);
  EXPECT_DOUBLE_EQ(agent->Metrics().at("ent_coef"), 0.05);
  // A learned one moves from its initial value; a target entropy may be given.
  auto learned = MakeSac(
      Space::Box(-1.0, 1.0, {2}), Space::Box(-1.0, 1.0, {1}),
      {{"hidden", "4"}, {"learning_starts", "0"}, {"batch_size", "2"}, {"target_entropy", "-3.5"}});
  EXPECT_DOUBLE_EQ(learned->target_entropy(), -3.5);
  for (int i = 0; i < 5; ++i) learned->Observe({s, learned->Act(s, true), 1.0, s, false, false});
  EXPECT_NE(learned->ent_coef(), 1.0);
}

TEST(SacTest, GreedyActionIsTanhOfTheMeanAndExplorationSamples) {
  const Space act = Space::Box({-2.0, 0.0}, {2.0, 10.0}, {2});
  auto agent = MakeSac(Space::Box(-1.0, 1.0, {1}), act, {{"hidden", ""}, {"learning_starts", "0"}});
  agent->actor().Weights(0).setZero();
  agent->actor().Biases(0) << 0.5f, -0.3f, std::log(0.3f), std::log(0.3f);
  const Tensor s = Tensor::Vector(std::vector<float>{0.0f});
  const Tensor greedy = agent->Act(s, false);
  EXPECT_NEAR(greedy.AsDouble(0), 2.0 * std::tanh(0.5), 1e-5);
  EXPECT_NEAR(greedy.AsDouble(1), 5.0 + 5.0 * std::tanh(-0.3), 1e-5);
  // Exploring: u = tanh(mean + 0.3 eps); atanh of the samples has mean 0.5 and std 0.3.
  const int n = 4000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const Tensor a = agent->Act(s, true);
    ASSERT_TRUE(act.Contains(a)) << a.DebugString();
    const double x = std::atanh(a.AsDouble(0) / 2.0);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 0.02);
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 0.3, 0.02);
}

TEST(SacTest, SaveAndLoad) {
  const testing::ScratchDir scratch("gymrpc_sac_test");
  const Space obs = Space::Box(-1.0, 1.0, {3});
  const Space act = Space::Box(-2.0, 2.0, {1});
  const Values values = {{"hidden", "8"}, {"learning_starts", "2"}, {"batch_size", "4"}};
  auto a = MakeSac(obs, act, values, 1);
  auto b = MakeSac(obs, act, values, 2);
  const Tensor s = Tensor::Vector(std::vector<float>{0.3f, -0.1f, 0.9f});
  for (int i = 0; i < 6; ++i) a->Observe({s, a->Act(s, true), 0.5, s, false, false});
  ASSERT_NE(a->ent_coef(), 1.0);
  ASSERT_TRUE(a->Save(scratch.Path("sac")).ok());
  ASSERT_TRUE(b->Load(scratch.Path("sac")).ok());
  EXPECT_EQ(b->steps(), 6);
  EXPECT_EQ(a->Act(s, false), b->Act(s, false));
  EXPECT_DOUBLE_EQ(a->ent_coef(), b->ent_coef());
  EXPECT_EQ(testing::ParametersOf(a->critic1()), testing::ParametersOf(b->critic1_target()));
  EXPECT_EQ(testing::ParametersOf(a->critic2()), testing::ParametersOf(b->critic2_target()));
  // Refused: other spaces, other networks, another kind; nothing changes.
  auto fresh = MakeSac(obs, act, values, 3);
  const std::vector<double> before = testing::ParametersOf(fresh->actor());
  auto other = MakeSac(Space::Box(-1.0, 1.0, {2}), act, values);
  EXPECT_TRUE(absl::StrContains(other->Load(scratch.Path("sac")).message(), "observation_space"));
  auto wider = MakeSac(obs, act, {{"hidden", "9"}});
  EXPECT_FALSE(wider->Load(scratch.Path("sac")).ok());
  Hyperparameters h(Values{{"hidden", "8"}});
  auto td3 = *Td3Agent::Make(obs, act, h, 0);
  ASSERT_TRUE(td3->Save(scratch.Path("td3")).ok());
  EXPECT_TRUE(absl::StrContains(fresh->Load(scratch.Path("td3")).message(), "'td3'"));
  EXPECT_TRUE(absl::StrContains(td3->Load(scratch.Path("sac")).message(), "'sac'"));
  EXPECT_EQ(testing::ParametersOf(fresh->actor()), before);
  EXPECT_EQ(fresh->ent_coef(), 1.0);
  EXPECT_EQ(fresh->steps(), 0);
}

TEST(SacTest, RejectsUnsupportedSpacesAndSettings) {
  Hyperparameters h;
  EXPECT_FALSE(SacAgent::Make(Space::Box(-1.0, 1.0, {2}), Space::Discrete(2), h, 0).ok());
  for (const Values& bad :
       {Values{{"ent_coef", "-1"}}, Values{{"ent_coef", "often"}},
        Values{{"target_entropy", "high"}}, Values{{"ent_coef_initial", "0"}},
        Values{{"ent_coef", "0.1"}, {"target_entropy", "-1"}}, Values{{"noise_sigma", "0.1"}}}) {
    Hyperparameters hyperparameters(bad);
    EXPECT_FALSE(
        SacAgent::Make(Space::Box(-1.0, 1.0, {2}), Space::Box(-1.0, 1.0, {1}), hyperparameters, 0)
            .ok())
        << bad.begin()->first << "=" << bad.begin()->second;
  }
}

TEST(SacTest, MadeByNameWithItsTunedPendulumSettings) {
  absl::StatusOr<std::map<std::string, std::string>> tuned =
      TunedHyperparameters("sac", "Pendulum-v1");
  ASSERT_TRUE(tuned.ok()) << tuned.status();
  Hyperparameters h(*tuned);
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent("sac", Space::Box({-1.0, -1.0, -8.0}, {1.0, 1.0, 8.0}, {3}),
                Space::Box({-2.0}, {2.0}, {1}), h, 0);
  EXPECT_TRUE(agent.ok()) << agent.status();
}

}  // namespace
}  // namespace gymrpc::agents
