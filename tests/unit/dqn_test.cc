// DQN: TD targets by hand (terminated vs truncated, vanilla vs double, n-step), target-network
// update timing (hard and soft), the epsilon and learning-rate schedules, prioritized replay's
// weighted gradient by hand and its priorities, the dueling combination and its gradient by
// finite differences, save and load, and learning a chain and CartPole-v1 in-process.
#include "rl/agents/dqn.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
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
#include "rl/agents/hyperparameters.h"
#include "rl/nn/loss.h"
#include "rl/nn/mlp.h"
#include "tests/scratch_dir.h"
#include "tests/unit/test_envs.h"

namespace gymrpc::agents {
namespace {

using Values = std::map<std::string, std::string>;

std::unique_ptr<DqnAgent> MakeDqn(const Space& observation_space, const Space& action_space,
                                  const Values& values, uint64_t seed = 0) {
  Hyperparameters h(values);
  absl::StatusOr<std::unique_ptr<DqnAgent>> agent =
      DqnAgent::Make(observation_space, action_space, h, seed);
  if (!agent.ok()) {
    std::fprintf(stderr, "Make failed: %s\n", agent.status().ToString().c_str());
    std::abort();
  }
  return *std::move(agent);
}

// A linear Q function on 2 inputs with 2 actions: Q(s, a) = W.row(a) s + b(a).
void SetLinear(nn::Mlp& net, const Eigen::Matrix2f& w, const Eigen::Vector2f& b) {
  net.Weights(0) = w;
  net.Biases(0) = b;
}

ReplayBuffer::Batch HandBatch() {
  ReplayBuffer::Batch batch;
  batch.observations = Eigen::MatrixXf::Zero(2, 3);
  batch.actions = Eigen::MatrixXf::Zero(1, 3);
  batch.rewards = Eigen::RowVectorXf(3);
  batch.rewards << 1.0f, 2.0f, -1.0f;
  batch.next_observations = Eigen::MatrixXf(2, 3);
  batch.next_observations << 1.0f, 0.0f, 1.0f,  //
      0.0f, 1.0f, 1.0f;
  // Sample 0 terminated; sample 1 was truncated (stored as not terminated); sample 2 goes on.
  batch.terminated = Eigen::RowVectorXf(3);
  batch.terminated << 1.0f, 0.0f, 0.0f;
  return batch;
}

TEST(DqnTest, TdTargetVanillaAndDouble) {
  const Space obs = Space::Box(-10.0, 10.0, {2});
  const Space act = Space::Discrete(2);
  for (bool double_dqn : {false, true}) {
    auto agent = MakeDqn(
        obs, act,
        {{"hidden", ""}, {"discount", "0.5"}, {"double_dqn", double_dqn ? "true" : "false"}});
    // Target: Q_t(s') = [s'0 + 3 s'1, 2 s'0 + s'1]; online prefers the other action.
    Eigen::Matrix2f wt;
    wt << 1.0f, 3.0f, 2.0f, 1.0f;
    SetLinear(agent->target_network(), wt, Eigen::Vector2f::Zero());
    Eigen::Matrix2f wo;
    wo << 0.0f, 0.0f, 1.0f, 1.0f;  // Q_o(s', 1) > Q_o(s', 0) = 0 whenever s' != 0
    SetLinear(agent->q_network(), wo, Eigen::Vector2f::Zero());
    Eigen::RowVectorXf y;
    agent->ComputeTargets(HandBatch(), &y);
    ASSERT_EQ(y.size(), 3);
    EXPECT_FLOAT_EQ(y(0), 1.0f);  // terminated: no bootstrap
    // s'1 = (0, 1): Q_t = (3, 1). Vanilla max 3; double takes online argmax 1 -> 1.
    EXPECT_FLOAT_EQ(y(1), 2.0f + 0.5f * (double_dqn ? 1.0f : 3.0f)) << double_dqn;
    // s'2 = (1, 1): Q_t = (4, 3). Vanilla 4; double 3.
    EXPECT_FLOAT_EQ(y(2), -1.0f + 0.5f * (double_dqn ? 3.0f : 4.0f)) << double_dqn;
  }
}

TEST(DqnTest, TruncatedStepsBootstrapTerminatedDoNot) {
  const Space obs = Space::Box(-10.0, 10.0, {2});
  auto agent = MakeDqn(obs, Space::Discrete(2), {{"hidden", ""}, {"learning_starts", "100"}});
  const Tensor s = Tensor::Vector(std::vector<float>{0.0f, 0.0f});
  agent->Observe({s, Tensor::Scalar(1), 1.0, s, /*terminated=*/true, false});
  agent->Observe({s, Tensor::Scalar(0), 1.0, s, /*terminated=*/false, /*truncated=*/true});
  ReplayBuffer::Batch batch;
  Rng rng(3);
  agent->replay_buffer().Sample(64, rng, &batch);
  for (int j = 0; j < 64; ++j) {
    // Action 1 was the terminated step, action 0 the truncated one.
    EXPECT_EQ(batch.terminated(j), batch.actions(0, j) == 1.0f ? 1.0f : 0.0f);
  }
}

TEST(DqnTest, HardTargetUpdateEveryInterval) {
  const Space obs = Space::Box(-1.0, 1.0, {2});
  auto agent = MakeDqn(obs, Space::Discrete(2),
                       {{"hidden", "8"},
                        {"learning_starts", "0"},
                        {"batch_size", "4"},
                        {"train_frequency", "1"},
                        {"target_update_interval", "5"},
                        {"learning_rate", "0.01"}});
  const Tensor s = Tensor::Vector(std::vector<float>{0.5f, -0.5f});
  auto same = [&] {
    auto a = agent->q_network().Parameters();
    auto b = agent->target_network().Parameters();
    return std::equal(a.begin(), a.end(), b.begin());
  };
  EXPECT_TRUE(same());
  for (int step = 1; step <= 10; ++step) {
    agent->Observe({s, Tensor::Scalar(step % 2), 1.0, s, false, false});
    EXPECT_EQ(same(), step % 5 == 0) << step;
  }
}

TEST(DqnTest, SoftTargetUpdateWithTau) {
  const Space obs = Space::Box(-1.0, 1.0, {2});
  auto agent = MakeDqn(
      obs, Space::Discrete(2),
      {{"hidden", "4"}, {"gradient_steps", "0"}, {"tau", "0.25"}, {"target_update_interval", "2"}});
  for (float& p : agent->target_network().Parameters()) p = 0.0f;
  const Tensor s = Tensor::Vector(std::vector<float>{0.5f, -0.5f});
  agent->Observe({s, Tensor::Scalar(0), 1.0, s, false, false});
  for (float p : agent->target_network().Parameters()) EXPECT_EQ(p, 0.0f);
  agent->Observe({s, Tensor::Scalar(0), 1.0, s, false, false});
  auto q = agent->q_network().Parameters();
  auto t = agent->target_network().Parameters();
  for (size_t i = 0; i < q.size(); ++i) EXPECT_FLOAT_EQ(t[i], 0.25f * q[i]);
  agent->Observe({s, Tensor::Scalar(0), 1.0, s, false, false});
  agent->Observe({s, Tensor::Scalar(0), 1.0, s, false, false});
  for (size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(t[i], (0.25f + 0.75f * 0.25f) * q[i], 1e-6);
}

TEST(DqnTest, EpsilonScheduleOverSteps) {
  const Space obs = Space::Box(-1.0, 1.0, {2});
  auto agent = MakeDqn(obs, Space::Discrete(2),
                       {{"epsilon", "1.0"},
                        {"epsilon_min", "0.1"},
                        {"epsilon_decay_steps", "100"},
                        {"learning_starts", "1000"}});
  const Tensor s = Tensor::Vector(std::vector<float>{0.0f, 0.0f});
  std::map<int, double> expected = {{0, 1.0}, {50, 0.55}, {100, 0.1}, {150, 0.1}};
  for (int step = 0; step <= 150; ++step) {
    if (expected.contains(step)) {
      EXPECT_NEAR(agent->epsilon(), expected[step], 1e-12) << step;
      EXPECT_NEAR(agent->Metrics().at("epsilon"), expected[step], 1e-12) << step;
    }
    agent->Observe({s, Tensor::Scalar(0), 0.0, s, false, false});
  }
  // Exponential, the tabular agents' names.
  auto exp_agent = MakeDqn(
      obs, Space::Discrete(2),
      {{"epsilon_schedule", "exponential"}, {"epsilon_decay", "0.01"}, {"epsilon_min", "0.2"}});
  for (int step = 0; step < 100; ++step) {
    exp_agent->Observe({s, Tensor::Scalar(0), 0.0, s, false, false});
  }
  EXPECT_NEAR(exp_agent->epsilon(), std::exp(-1.0), 1e-9);
}

TEST(DqnTest, NStepTargetsDiscountByTheStepsTaken) {
  auto agent = MakeDqn(Space::Box(-10.0, 10.0, {2}), Space::Discrete(2),
                       {{"hidden", ""}, {"discount", "0.5"}, {"n_steps", "3"}});
  // Target: Q_t(s') = [s'0 + 3 s'1, 2 s'0 + s'1] as in TdTargetVanillaAndDouble.
  Eigen::Matrix2f wt;
  wt << 1.0f, 3.0f, 2.0f, 1.0f;
  SetLinear(agent->target_network(), wt, Eigen::Vector2f::Zero());
  ReplayBuffer::Batch batch = HandBatch();
  batch.return_steps = Eigen::RowVectorXf(3);
  batch.return_steps << 3.0f, 3.0f, 2.0f;  // the last one cut by an episode end
  Eigen::RowVectorXf y;
  agent->ComputeTargets(batch, &y);
  EXPECT_FLOAT_EQ(y(0), 1.0f);                  // terminated
  EXPECT_FLOAT_EQ(y(1), 2.0f + 0.125f * 3.0f);  // 0.5^3 max Q_t(0, 1)
  EXPECT_FLOAT_EQ(y(2), -1.0f + 0.25f * 4.0f);  // 0.5^2 max Q_t(1, 1)
}

TEST(DqnTest, NStepReturnsReachTheBufferAndCutAtEpisodeEnds) {
  const Space obs = Space::Box(-10.0, 10.0, {1});
  auto agent =
      MakeDqn(obs, Space::Discrete(2),
              {{"hidden", ""}, {"n_steps", "3"}, {"discount", "0.5"}, {"learning_starts", "100"}});
  EXPECT_FALSE(agent->LearnsFromInterleavedSteps());
  auto s = [](float x) { return Tensor::Vector(std::vector<float>{x}); };
  agent->Observe({s(0), Tensor::Scalar(0), 1.0, s(1), false, false});
  agent->Observe({s(1), Tensor::Scalar(1), 2.0, s(2), false, false});
  EXPECT_EQ(agent->replay_buffer().size(), 0);
  agent->Observe({s(2), Tensor::Scalar(0), 4.0, s(3), false, false});
  EXPECT_EQ(agent->replay_buffer().size(), 1);
  // An episode dropped mid-way (the loop says it ended without a last step): stored as cut.
  agent->EndEpisode();
  EXPECT_EQ(agent->replay_buffer().size(), 3);
  ReplayBuffer::Batch batch;
  Rng rng(1);
  agent->replay_buffer().Sample(64, rng, &batch);
  for (int j = 0; j < 64; ++j) {
    const float first = batch.observations(0, j);
    const float expected = first == 0 ? 1 + 0.5f * 2 + 0.25f * 4 : first == 1 ? 2 + 0.5f * 4 : 4;
    EXPECT_FLOAT_EQ(batch.rewards(j), expected);
    EXPECT_EQ(batch.next_observations(0, j), 3.0f);
    EXPECT_EQ(batch.return_steps(j), 3.0f - first);
    EXPECT_EQ(batch.terminated(j), 0.0f);
  }
  auto one_step = MakeDqn(obs, Space::Discrete(2), {});
  EXPECT_TRUE(one_step->LearnsFromInterleavedSteps());
}

TEST(DqnTest, ImportanceWeightsScaleEachSamplesGradient) {
  // Linear Q on 2 inputs, MSE: dL/dW_a = sum_j [a_j = a] w_j 2 (Q(s_j, a) - y_j) s_j / b.
  auto agent =
      MakeDqn(Space::Box(-10.0, 10.0, {2}), Space::Discrete(2),
              {{"hidden", ""}, {"discount", "0.5"}, {"loss", "mse"}, {"max_grad_norm", "1e9"}});
  Eigen::Matrix2f w;
  w << 1.0f, 3.0f, 2.0f, 1.0f;
  SetLinear(agent->target_network(), w, Eigen::Vector2f::Zero());
  Eigen::Matrix2f wo;
  wo << 0.5f, -1.0f, 0.25f, 2.0f;
  SetLinear(agent->q_network(), wo, Eigen::Vector2f(0.1f, -0.2f));
  ReplayBuffer::Batch batch = HandBatch();
  batch.observations << 1.0f, -2.0f, 0.5f,  //
      2.0f, 1.0f, -1.0f;
  batch.actions << 0.0f, 1.0f, 1.0f;
  Eigen::RowVectorXf weights(3);
  weights << 1.0f, 0.5f, 0.25f;
  Eigen::RowVectorXf y;
  agent->ComputeTargets(batch, &y);
  Eigen::RowVectorXf td;
  const float loss = agent->TrainOnBatch(batch, &weights, &td);
  Eigen::Matrix2f grad_w = Eigen::Matrix2f::Zero();
  Eigen::Vector2f grad_b = Eigen::Vector2f::Zero();
  double expected_loss = 0.0;
  for (int j = 0; j < 3; ++j) {
    const int a = static_cast<int>(batch.actions(0, j));
    const Eigen::Vector2f x = batch.observations.col(j);
    const float q = wo.row(a).dot(x) + (a == 0 ? 0.1f : -0.2f);
    EXPECT_NEAR(td(j), y(j) - q, 1e-5) << j;
    grad_w.row(a) += weights(j) * 2.0f * (q - y(j)) * x.transpose() / 3.0f;
    grad_b(a) += weights(j) * 2.0f * (q - y(j)) / 3.0f;
    expected_loss += weights(j) * (q - y(j)) * (q - y(j)) / 3.0;
  }
  EXPECT_NEAR(loss, expected_loss, 1e-4);
  const nn::Mlp& net = agent->q_network();
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(net.WeightGradients(0)(r, c), grad_w(r, c), 1e-4);
    EXPECT_NEAR(net.BiasGradients(0)(r), grad_b(r), 1e-4);
  }
}

TEST(DqnTest, PrioritizedReplayRaisesThePriorityOfSurprisingTransitions) {
  const Space obs = Space::Box(-10.0, 10.0, {1});
  auto agent = MakeDqn(obs, Space::Discrete(2),
                       {{"hidden", ""},
                        {"prioritized_replay", "true"},
                        {"prioritized_replay_beta_steps", "50"},
                        {"learning_starts", "2"},
                        {"train_frequency", "1"},
                        {"batch_size", "2"},
                        {"learning_rate", "0"},
                        {"discount", "0"}});
  ASSERT_NE(agent->priorities(), nullptr);
  agent->q_network().Weights(0).setZero();
  agent->q_network().Biases(0).setZero();  // Q = 0: the TD error is the reward
  auto s = [](float x) { return Tensor::Vector(std::vector<float>{x}); };
  agent->Observe({s(0), Tensor::Scalar(0), 0.1, s(1), true, false});
  agent->Observe({s(1), Tensor::Scalar(0), 5.0, s(2), true, false});
  EXPECT_DOUBLE_EQ(agent->priorities()->Probability(0), 0.5);
  for (int i = 0; i < 10; ++i) agent->Observe({s(0), Tensor::Scalar(0), 0.1, s(1), true, false});
  // Slot 1 (reward 5) was drawn and is now five times as surprising as a reward of 0.1 ...
  EXPECT_NEAR(agent->priorities()->max_priority(), 5.0 + 1e-6, 1e-5);
  EXPECT_GT(agent->priorities()->Probability(1), agent->priorities()->Probability(0));
  // ... and the flags of prioritized replay are refused without it.
  Hyperparameters h(Values{{"prioritized_replay_alpha", "0.5"}});
  EXPECT_FALSE(DqnAgent::Make(obs, Space::Discrete(2), h, 0).ok());
}

TEST(DqnTest, LearningRateFollowsItsScheduleInEveryUpdate) {
  auto agent = MakeDqn(Space::Box(-1.0, 1.0, {2}), Space::Discrete(2),
                       {{"hidden", "4"},
                        {"activation", "tanh"},
                        {"learning_starts", "0"},
                        {"train_frequency", "1"},
                        {"batch_size", "1"},
                        {"target_update_interval", "1000"},
                        {"learning_rate", "0.01"},
                        {"learning_rate_min", "0.001"},
                        {"learning_rate_schedule", "linear"},
                        {"learning_rate_decay_steps", "100"}});
  const Tensor s = Tensor::Vector(std::vector<float>{0.5f, -0.5f});
  EXPECT_DOUBLE_EQ(agent->learning_rate(), 0.01);
  // The first update (after step 1) is Adam's first step: every parameter with a gradient moves
  // by the rate of step 1.
  const std::vector<float> before(agent->q_network().Parameters().begin(),
                                  agent->q_network().Parameters().end());
  agent->Observe({s, Tensor::Scalar(1), 1.0, s, false, false});
  const double rate1 = 0.01 + (0.001 - 0.01) * 1 / 100.0;
  EXPECT_DOUBLE_EQ(agent->optimizer().options().learning_rate, rate1);
  double largest_move = 0.0;
  for (size_t i = 0; i < before.size(); ++i) {
    largest_move =
        std::max(largest_move,
                 std::abs(static_cast<double>(agent->q_network().Parameters()[i]) - before[i]));
  }
  EXPECT_NEAR(largest_move, rate1, 1e-6);
  for (int step = 2; step <= 150; ++step) {
    agent->Observe({s, Tensor::Scalar(step % 2), 1.0, s, false, false});
    const double expected = step >= 100 ? 0.001 : 0.01 + (0.001 - 0.01) * step / 100.0;
    ASSERT_NEAR(agent->optimizer().options().learning_rate, expected, 1e-12) << step;
    ASSERT_NEAR(agent->Metrics().at("learning_rate"), expected, 1e-12) << step;
  }
}

TEST(DqnTest, DuelingCombination) {
  Eigen::MatrixXd va(4, 2);
  va << 1.0, -2.0,  //
      1.0, 0.0,     //
      2.0, 3.0,     //
      6.0, 0.0;
  Eigen::MatrixXd q(3, 2);
  DuelingCombine<double>(va, q);
  // Column 0: mean A = 3, Q = 1 + A - 3. Column 1: mean A = 1, Q = -2 + A - 1.
  EXPECT_DOUBLE_EQ(q(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(q(1, 0), 0.0);
  EXPECT_DOUBLE_EQ(q(2, 0), 4.0);
  EXPECT_DOUBLE_EQ(q(0, 1), -3.0);
  EXPECT_DOUBLE_EQ(q(1, 1), 0.0);
  EXPECT_DOUBLE_EQ(q(2, 1), -3.0);
}

// The DQN loss through a dueling network, L = mean_j huber(Q(s_j, a_j) - y_j), differentiated
// by Backward(DuelingBackward(dL/dQ)) and by central differences on every parameter.
TEST(DqnTest, DuelingGradientMatchesFiniteDifferences) {
  using MlpD = nn::BasicMlp<double>;
  nn::MlpConfig config;
  config.input_size = 3;
  config.hidden_sizes = {5};
  config.output_size = 4;  // V + 3 advantages
  config.hidden_activation = nn::Activation::kTanh;
  MlpD net = *MlpD::Create(config, 11);
  Rng rng(5);
  const int batch = 6;
  Eigen::MatrixXd x(3, batch);
  for (int i = 0; i < x.size(); ++i) x(i) = rng.Uniform(-1.0, 1.0);
  std::vector<int> actions(batch);
  Eigen::RowVectorXd y(batch);
  for (int j = 0; j < batch; ++j) {
    actions[j] = static_cast<int>(rng.Integers(0, 3));
    y(j) = rng.Uniform(-2.0, 2.0);
  }
  auto loss = [&](MlpD& n, Eigen::MatrixXd* grad_q) {
    Eigen::MatrixXd q(3, batch);
    DuelingCombine<double>(*n.Forward(x), q);
    Eigen::RowVectorXd pred(batch), g(batch);
    for (int j = 0; j < batch; ++j) pred(j) = q(actions[j], j);
    const double l = *nn::HuberLoss(pred, y, g);
    if (grad_q != nullptr) {
      grad_q->setZero(3, batch);
      for (int j = 0; j < batch; ++j) (*grad_q)(actions[j], j) = g(j);
    }
    return l;
  };
  Eigen::MatrixXd grad_q;
  loss(net, &grad_q);
  Eigen::MatrixXd grad_va(4, batch);
  DuelingBackward<double>(grad_q, grad_va);
  net.ZeroGrad();
  ASSERT_TRUE(net.Backward(grad_va).ok());
  const std::vector<double> analytic(net.Gradients().begin(), net.Gradients().end());
  const double h = 1e-6;
  double max_error = 0.0;
  for (size_t i = 0; i < analytic.size(); ++i) {
    const double saved = net.Parameters()[i];
    net.Parameters()[i] = saved + h;
    const double plus = loss(net, nullptr);
    net.Parameters()[i] = saved - h;
    const double minus = loss(net, nullptr);
    net.Parameters()[i] = saved;
    const double numeric = (plus - minus) / (2 * h);
    max_error = std::max(max_error, std::abs(numeric - analytic[i]));
  }
  EXPECT_LT(max_error, 1e-7);
  // The V row gets the sum of dL/dQ; the advantages sum to zero per sample.
  for (int j = 0; j < batch; ++j) {
    EXPECT_NEAR(grad_va(0, j), grad_q.col(j).sum(), 1e-15);
    EXPECT_NEAR(grad_va.col(j).tail(3).sum(), 0.0, 1e-15);
  }
}

TEST(DqnTest, DuelingAgentActsOnCombinedQ) {
  const Space obs = Space::Box(-1.0, 1.0, {2});
  auto agent = MakeDqn(obs, Space::Discrete(3, 4), {{"hidden", ""}, {"dueling", "true"}});
  ASSERT_EQ(agent->q_network().output_size(), 4);
  agent->q_network().Weights(0).setZero();
  Eigen::Vector4f b;
  b << 10.0f, 1.0f, 5.0f, 0.0f;
  agent->q_network().Biases(0) = b;
  const Eigen::MatrixXf& q = agent->QValues(Eigen::Vector2f::Zero());
  EXPECT_FLOAT_EQ(q(0, 0), 10.0f + 1.0f - 2.0f);
  EXPECT_FLOAT_EQ(q(1, 0), 10.0f + 5.0f - 2.0f);
  const Tensor a = agent->Act(Tensor::Vector(std::vector<float>{0.0f, 0.0f}), false);
  EXPECT_EQ(a.AsInt64(0), 5);  // index 1 + start 4
}

TEST(DqnTest, RejectsUnsupportedSpacesAndSettings) {
  Hyperparameters h;
  EXPECT_FALSE(DqnAgent::Make(Space::Box(-1.0, 1.0, {2}), Space::Box(-1.0, 1.0, {1}), h, 0).ok());
  Hyperparameters bad(Values{{"los", "mse"}});
  absl::StatusOr<std::unique_ptr<DqnAgent>> agent =
      DqnAgent::Make(Space::Discrete(3), Space::Discrete(2), bad, 0);
  ASSERT_FALSE(agent.ok());
  EXPECT_TRUE(absl::StrContains(agent.status().message(), "--los")) << agent.status();
}

TEST(DqnTest, SaveAndLoad) {
  const testing::ScratchDir dir("gymrpc_dqn_test");
  const std::string path = dir.Path("dqn_agent");
  const Space obs = Space::Box(-1.0, 1.0, {2});
  auto a = MakeDqn(obs, Space::Discrete(2), {{"hidden", "8"}}, 1);
  auto b = MakeDqn(obs, Space::Discrete(2), {{"hidden", "8"}}, 2);
  const Tensor s = Tensor::Vector(std::vector<float>{0.0f, 0.0f});
  for (int i = 0; i < 7; ++i) a->Observe({s, Tensor::Scalar(0), 0.0, s, false, false});
  ASSERT_TRUE(a->Save(path).ok());
  ASSERT_TRUE(b->Load(path).ok());
  EXPECT_EQ(b->steps(), 7);
  const Eigen::Vector2f x(0.3f, -0.7f);
  const Eigen::MatrixXf qa = a->QValues(x);
  EXPECT_EQ(qa, b->QValues(x));
  auto bp = b->target_network().Parameters();
  auto ap = a->q_network().Parameters();
  EXPECT_TRUE(std::equal(ap.begin(), ap.end(), bp.begin()));

  // Other spaces, other shapes, other kinds, damaged files.
  auto other_space = MakeDqn(Space::Box(-1.0, 1.0, {3}), Space::Discrete(2), {{"hidden", "8"}});
  absl::Status status = other_space->Load(path);
  EXPECT_TRUE(absl::StrContains(status.message(), "observation_space")) << status;
  auto other_net = MakeDqn(obs, Space::Discrete(2), {{"hidden", "9"}});
  EXPECT_FALSE(other_net->Load(path).ok());
  auto dueling = MakeDqn(obs, Space::Discrete(2), {{"hidden", "8"}, {"dueling", "true"}});
  EXPECT_TRUE(absl::StrContains(dueling->Load(path).message(), "dueling"));
  auto scaled =
      MakeDqn(obs, Space::Discrete(2), {{"hidden", "8"}, {"observation_scaling", "bounds"}});
  status = scaled->Load(path);
  EXPECT_TRUE(absl::StrContains(status.message(), "observation_scaling")) << status;
  AgentFile ddpg_file;
  ddpg_file.fields = {{"kind", "ddpg"}};
  ASSERT_TRUE(ddpg_file.Save(dir.Path("ddpg_agent")).ok());
  status = b->Load(dir.Path("ddpg_agent"));
  EXPECT_TRUE(absl::StrContains(status.message(), "'ddpg'")) << status;
  EXPECT_FALSE(b->Load(dir.Path("missing")).ok());
  EXPECT_EQ(b->steps(), 7);
}

using testing::ChainEnv;
using testing::GreedyMean;

std::unique_ptr<testing::InProcessEnv> MakeEnv(const std::string& id) {
  return testing::MakeInProcessEnv(id);
}

struct LearnResult {
  int64_t steps_to_threshold = -1;  // first evaluation step reaching the threshold
  double best_mean = -1e9;
  double seconds = 0.0;
};

// Trains up to max_steps, evaluating greedily every eval_every steps; stops at the threshold.
LearnResult Learn(client::Env& env, client::Env& eval_env, Agent& agent, int64_t max_steps,
                  int64_t eval_every, int eval_episodes, double threshold) {
  const auto start = std::chrono::steady_clock::now();
  LearnResult result;
  Tensor observation = env.Reset(0, {})->observation;
  for (int64_t step = 1; step <= max_steps; ++step) {
    const Tensor action = agent.Act(observation, true);
    absl::StatusOr<StepResult> s = env.Step(action);
    EXPECT_TRUE(s.ok()) << s.status();
    if (!s.ok()) break;
    agent.Observe({observation, action, s->reward, s->observation, s->terminated, s->truncated});
    observation = s->observation;
    if (s->terminated || s->truncated) {
      agent.EndEpisode();
      observation = env.Reset(std::nullopt, {})->observation;
    }
    if (step % eval_every == 0) {
      const double mean = GreedyMean(eval_env, agent, eval_episodes, 1'000'000);
      result.best_mean = std::max(result.best_mean, mean);
      if (std::getenv("GYMRPC_VERBOSE") != nullptr) {
        std::fprintf(stderr, "step %lld greedy mean %.1f\n", static_cast<long long>(step), mean);
      }
      if (mean >= threshold) {
        result.steps_to_threshold = step;
        break;
      }
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

TEST(DqnTest, LearnsChain) {
  ChainEnv env(8, 40), eval_env(8, 40);
  auto agent = MakeDqn(env.observation_space(), env.action_space(),
                       {{"hidden", "32"},
                        {"learning_starts", "200"},
                        {"train_frequency", "1"},
                        {"target_update_interval", "50"},
                        {"epsilon_decay_steps", "1000"},
                        {"batch_size", "32"}},
                       3);
  // Untrained, the greedy policy does not reach the goal (so the check below can fail).
  ASSERT_EQ(GreedyMean(eval_env, *agent, 1, 0), 0.0);
  const LearnResult r = Learn(env, eval_env, *agent, 5000, 250, 1, 1.0);
  EXPECT_GT(r.steps_to_threshold, 200) << "best " << r.best_mean;
}

// The SB3 zoo settings for CartPole-v1 (hyperparams/dqn.yml) but a 64-64 net instead of 256-256
// (8x faster here; GYMRPC_DQN_HIDDEN=256,256 runs the zoo's).
Values CartPoleValues() {
  return {{"hidden", "64,64"},
          {"learning_rate", "2.3e-3"},
          {"batch_size", "64"},
          {"buffer_size", "100000"},
          {"learning_starts", "1000"},
          {"discount", "0.99"},
          {"target_update_interval", "10"},
          {"train_frequency", "256"},
          {"gradient_steps", "128"},
          {"epsilon_decay_steps", "8000"},
          {"epsilon_min", "0.04"}};
}

TEST(DqnTest, LearnsCartPole) {
  auto env = MakeEnv("CartPole-v1");
  auto eval_env = MakeEnv("CartPole-v1");
  Values values = CartPoleValues();
  if (const char* hidden = std::getenv("GYMRPC_DQN_HIDDEN")) values["hidden"] = hidden;
  int64_t max_steps = 50000;
  if (const char* steps = std::getenv("GYMRPC_DQN_STEPS")) max_steps = std::atoll(steps);
  uint64_t seed = 0;
  if (const char* s = std::getenv("GYMRPC_DQN_SEED")) seed = std::strtoull(s, nullptr, 10);
  auto agent = MakeDqn(env->observation_space(), env->action_space(), values, seed);
  const LearnResult r = Learn(*env, *eval_env, *agent, max_steps, 2500, 10, 475.0);
  std::fprintf(stderr, "CartPole-v1 DQN: steps to greedy mean >= 475: %lld (best %.1f), %.1f s\n",
               static_cast<long long>(r.steps_to_threshold), r.best_mean, r.seconds);
  EXPECT_GT(r.steps_to_threshold, 0) << "best greedy mean " << r.best_mean;
}

}  // namespace
}  // namespace gymrpc::agents
