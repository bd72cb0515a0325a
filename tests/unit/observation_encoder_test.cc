// The neural agents' observation encoding: one-hot Discrete, raw or bound-rescaled Box.
#include "rl/agents/observation_encoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace gymrpc::agents {
namespace {

std::vector<float> Encode(const ObservationEncoder& encoder, const Tensor& observation) {
  std::vector<float> out(encoder.size(), -7.0f);
  encoder.Encode(observation, out.data());
  return out;
}

TEST(ObservationEncoderTest, DiscreteIsOneHotFromTheSpacesStart) {
  absl::StatusOr<ObservationEncoder> encoder =
      ObservationEncoder::Make(Space::Discrete(4, /*start=*/-1), ObservationScaling::kBounds);
  ASSERT_TRUE(encoder.ok()) << encoder.status();
  EXPECT_EQ(encoder->size(), 4);
  EXPECT_EQ(Encode(*encoder, Tensor::Scalar(int64_t{1})), (std::vector<float>{0, 0, 1, 0}));
}

TEST(ObservationEncoderTest, BoxValuesPassAsTheyAreByDefault) {
  const Space space = Space::Box({0.0, -50.0}, {12.0, -50.0}, {2});
  absl::StatusOr<ObservationEncoder> encoder =
      ObservationEncoder::Make(space, ObservationScaling::kNone);
  ASSERT_TRUE(encoder.ok()) << encoder.status();
  EXPECT_EQ(Encode(*encoder, Tensor::Vector(std::vector<float>{3.0f, -50.0f})),
            (std::vector<float>{3.0f, -50.0f}));
}

TEST(ObservationEncoderTest, BoundsMapOntoMinusOneToOneAndConstantsToZero) {
  const double inf = std::numeric_limits<double>::infinity();
  // Elevator-like: a shaft position, a constant torque limit, an unbounded velocity.
  const Space space = Space::Box({0.0, -50.0, -inf}, {12.0, -50.0, inf}, {3});
  absl::StatusOr<ObservationEncoder> encoder =
      ObservationEncoder::Make(space, ObservationScaling::kBounds);
  ASSERT_TRUE(encoder.ok()) << encoder.status();
  EXPECT_EQ(encoder->scaling(), ObservationScaling::kBounds);
  EXPECT_EQ(Encode(*encoder, Tensor::Vector(std::vector<float>{0.0f, -50.0f, 1.5f})),
            (std::vector<float>{-1.0f, 0.0f, 1.5f}));
  EXPECT_EQ(Encode(*encoder, Tensor::Vector(std::vector<float>{9.0f, -50.0f, -2.0f})),
            (std::vector<float>{0.5f, 0.0f, -2.0f}));
  // Beyond the bounds stays beyond: nothing is clipped away.
  EXPECT_EQ(Encode(*encoder, Tensor::Vector(std::vector<float>{18.0f, -50.0f, 0.0f}))[0], 2.0f);
}

TEST(ObservationEncoderTest, OtherSpacesAreRefused) {
  absl::StatusOr<ObservationEncoder> encoder =
      ObservationEncoder::Make(Space::MultiDiscrete({2, 3}), ObservationScaling::kNone);
  ASSERT_FALSE(encoder.ok());
  EXPECT_EQ(encoder.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(encoder.status().message().find("Box or a Discrete"), absl::string_view::npos);
}

TEST(ObservationEncoderTest, TheHyperparameterNamesTheScaling) {
  Hyperparameters bounds(std::map<std::string, std::string>{{"observation_scaling", "bounds"}});
  EXPECT_EQ(ReadObservationScaling(bounds), ObservationScaling::kBounds);
  Hyperparameters none;
  EXPECT_EQ(ReadObservationScaling(none), ObservationScaling::kNone);
  EXPECT_EQ(ObservationScalingName(ObservationScaling::kBounds), "bounds");
  Hyperparameters typo(std::map<std::string, std::string>{{"observation_scaling", "bound"}});
  ReadObservationScaling(typo);
  EXPECT_FALSE(typo.Finish().ok());
}

}  // namespace
}  // namespace gymrpc::agents
