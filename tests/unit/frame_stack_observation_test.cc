// FrameStackObservation and its vector form: Gymnasium's stacks and padding, and a copy of a
// vector environment stacking exactly as one environment does, across its episodes' ends, in
// every autoreset mode.
#include "rl/train/frame_stack_observation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "common/tensor_value.h"
#include "tests/unit/test_envs.h"
#include "tests/unit/train_doubles.h"

namespace gymrpc::train {
namespace {

using ::testing::HasSubstr;

Tensor Ints(std::vector<int64_t> values) { return Tensor::Vector(std::move(values)); }

TEST(FrameStackObservationTest, StacksTheLastObservationsPaddedWithTheResetOne) {
  absl::StatusOr<std::unique_ptr<FrameStackObservation>> env =
      FrameStackObservation::Make(std::make_unique<testing::Corridor>(10, 100), 3);
  ASSERT_TRUE(env.ok()) << env.status();
  EXPECT_EQ((*env)->observation_space(), Space::MultiDiscrete({100, 100, 100}));
  EXPECT_EQ((*env)->action_space(), Space::Discrete(2));

  // The corridor starts at seed % 2 and action 1 moves one cell right.
  EXPECT_EQ((*env)->Reset(1, {})->observation, Ints({1, 1, 1}));
  EXPECT_EQ((*env)->Step(Tensor::Scalar(1))->observation, Ints({1, 1, 2}));
  EXPECT_EQ((*env)->Step(Tensor::Scalar(0))->observation, Ints({1, 2, 2}));
  EXPECT_EQ((*env)->Step(Tensor::Scalar(1))->observation, Ints({2, 2, 3}));
  EXPECT_EQ((*env)->Step(Tensor::Scalar(1))->observation, Ints({2, 3, 4}));
  // A new episode forgets the last one.
  EXPECT_EQ((*env)->Reset(0, {})->observation, Ints({0, 0, 0}));
}

TEST(FrameStackObservationTest, ZeroPaddingPutsTheResetObservationLast) {
  absl::StatusOr<std::unique_ptr<FrameStackObservation>> env = FrameStackObservation::Make(
      std::make_unique<testing::Corridor>(10, 100), 3, FramePadding::kZero);
  ASSERT_TRUE(env.ok()) << env.status();
  EXPECT_EQ((*env)->Reset(1, {})->observation, Ints({0, 0, 1}));
  EXPECT_EQ((*env)->Step(Tensor::Scalar(1))->observation, Ints({0, 1, 2}));
}

TEST(FrameStackObservationTest, BoxObservationsGainALeadingStackDimension) {
  absl::StatusOr<std::unique_ptr<FrameStackObservation>> env =
      FrameStackObservation::Make(testing::MakeInProcessEnv("CartPole-v1"), 2);
  ASSERT_TRUE(env.ok()) << env.status();
  std::unique_ptr<testing::InProcessEnv> plain = testing::MakeInProcessEnv("CartPole-v1");
  const Space& single = plain->observation_space();
  const Space& stacked = (*env)->observation_space();
  ASSERT_EQ(stacked.shape(), (std::vector<int64_t>{2, 4}));
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(stacked.low()[static_cast<size_t>(i)], single.low()[static_cast<size_t>(i % 4)]);
    EXPECT_EQ(stacked.high()[static_cast<size_t>(i)], single.high()[static_cast<size_t>(i % 4)]);
  }

  Tensor previous = plain->Reset(7, {})->observation;
  ASSERT_EQ((*env)->Reset(7, {})->observation, *StackTensors({previous, previous}));
  for (int t = 0; t < 5; ++t) {
    const Tensor action = Tensor::Scalar(t % 2);
    const Tensor next = plain->Step(action)->observation;
    absl::StatusOr<StepResult> step = (*env)->Step(action);
    ASSERT_TRUE(step.ok()) << step.status();
    EXPECT_EQ(step->observation, *StackTensors({previous, next})) << "step " << t;
    EXPECT_TRUE(stacked.Contains(step->observation));
    previous = next;
  }
}

TEST(FrameStackObservationTest, RefusesAnEmptyStackAndSpacesThatDoNotStack) {
  absl::StatusOr<std::unique_ptr<FrameStackObservation>> empty =
      FrameStackObservation::Make(std::make_unique<testing::Corridor>(10, 100), 0);
  EXPECT_EQ(empty.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(empty.status().message(), HasSubstr("stack_size of at least 1, got 0"));
  EXPECT_EQ(ParseFramePadding("same").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(*ParseFramePadding("zero"), FramePadding::kZero);
}

// Copy i of a vector environment, stacked, against one environment reset with seed + i and
// stacked, under the same actions: every observation (and, in SAME_STEP mode, every final
// observation) is the same, across the ends of episodes.
void ExpectCopiesStackAsOneEnvironment(AutoresetMode mode) {
  constexpr int kCopies = 3;
  constexpr int kLimit = 6;
  constexpr int kStack = 3;
  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  absl::StatusOr<std::unique_ptr<envs::VectorEnv>> raw =
      envs::MakeVectorEnv(registry, "CartPole-v1", kCopies, {}, kLimit, mode);
  ASSERT_TRUE(raw.ok()) << raw.status();
  absl::StatusOr<std::unique_ptr<VectorFrameStackObservation>> envs =
      VectorFrameStackObservation::Make(
          std::make_unique<testing::InProcessVectorEnv>(*std::move(raw)), kStack);
  ASSERT_TRUE(envs.ok()) << envs.status();
  std::vector<std::unique_ptr<FrameStackObservation>> singles;
  for (int i = 0; i < kCopies; ++i) {
    singles.push_back(*FrameStackObservation::Make(
        std::make_unique<testing::InProcessEnv>(*registry.Make("CartPole-v1", {}, "", kLimit)),
        kStack));
  }

  absl::StatusOr<VectorResetResult> reset = (*envs)->Reset(40, {}, {});
  ASSERT_TRUE(reset.ok()) << reset.status();
  for (int i = 0; i < kCopies; ++i) {
    EXPECT_EQ(TensorRow(reset->observations, i), singles[i]->Reset(40 + i, {})->observation);
  }
  std::vector<bool> single_needs_reset(kCopies, false);
  int ends = 0;
  for (int t = 0; t < 3 * kLimit; ++t) {
    // Copy i pushes left on its first i steps, then right, so the copies differ.
    std::vector<Tensor> actions;
    for (int i = 0; i < kCopies; ++i) actions.push_back(Tensor::Scalar(t < i ? 0 : 1));
    absl::StatusOr<VectorStepResult> step = (*envs)->Step(*StackTensors(actions));
    ASSERT_TRUE(step.ok()) << step.status();
    std::vector<bool> mask(kCopies, false);
    for (int i = 0; i < kCopies; ++i) {
      const auto copy = static_cast<size_t>(i);
      const Tensor row = TensorRow(step->observations, i);
      if (single_needs_reset[copy]) {
        // NEXT_STEP: the copy spent this step on its reset.
        EXPECT_EQ(row, singles[copy]->Reset(std::nullopt, {})->observation) << t << " " << i;
        single_needs_reset[copy] = false;
        continue;
      }
      StepResult expected = *singles[copy]->Step(actions[copy]);
      const bool ended = expected.terminated || expected.truncated;
      ASSERT_EQ(step->terminated[copy] || step->truncated[copy], ended);
      if (!ended) {
        EXPECT_EQ(row, expected.observation) << t << " " << i;
        continue;
      }
      ++ends;
      if (mode == AutoresetMode::kSameStep) {
        const Struct& info = step->infos[copy];
        ASSERT_TRUE(info.contains("final_obs"));
        EXPECT_EQ(*TensorFromValue(info.at("final_obs"), DType::kFloat32, {kStack, 4}),
                  expected.observation);
        EXPECT_EQ(row, singles[copy]->Reset(std::nullopt, {})->observation) << t << " " << i;
      } else {
        EXPECT_EQ(row, expected.observation) << t << " " << i;
        if (mode == AutoresetMode::kNextStep) single_needs_reset[copy] = true;
        if (mode == AutoresetMode::kDisabled) mask[copy] = true;
      }
    }
    if (std::find(mask.begin(), mask.end(), true) != mask.end()) {
      absl::StatusOr<VectorResetResult> masked = (*envs)->Reset(std::nullopt, {}, mask);
      ASSERT_TRUE(masked.ok()) << masked.status();
      for (int i = 0; i < kCopies; ++i) {
        if (!mask[static_cast<size_t>(i)]) continue;
        EXPECT_EQ(TensorRow(masked->observations, i),
                  singles[static_cast<size_t>(i)]->Reset(std::nullopt, {})->observation);
      }
    }
  }
  EXPECT_GE(ends, kCopies);  // Every copy crossed the end of an episode at least once.
}

TEST(VectorFrameStackObservationTest, ACopyStacksAsOneEnvironmentInSameStepMode) {
  ExpectCopiesStackAsOneEnvironment(AutoresetMode::kSameStep);
}

TEST(VectorFrameStackObservationTest, ACopyStacksAsOneEnvironmentInNextStepMode) {
  ExpectCopiesStackAsOneEnvironment(AutoresetMode::kNextStep);
}

TEST(VectorFrameStackObservationTest, ACopyStacksAsOneEnvironmentWithAutoresetDisabled) {
  ExpectCopiesStackAsOneEnvironment(AutoresetMode::kDisabled);
}

}  // namespace
}  // namespace gymrpc::train
