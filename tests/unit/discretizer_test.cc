#include "rl/agents/discretizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/hyperparameters.h"

namespace gymrpc::agents {
namespace {

using Values = std::map<std::string, std::string>;

constexpr double kInf = std::numeric_limits<double>::infinity();

Discretizer MakeOk(const Space& observation_space, const Space& action_space,
                   const DiscretizerConfig& config = {}) {
  absl::StatusOr<Discretizer> d = Discretizer::Make(observation_space, action_space, config);
  if (!d.ok()) {
    std::fprintf(stderr, "Discretizer::Make failed: %s\n", d.status().ToString().c_str());
    std::abort();
  }
  return *d;
}

void ExpectInvalid(const Space& observation_space, const Space& action_space,
                   const DiscretizerConfig& config, const std::string& needle) {
  absl::StatusOr<Discretizer> d = Discretizer::Make(observation_space, action_space, config);
  ASSERT_FALSE(d.ok()) << needle;
  EXPECT_EQ(d.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(d.status().message(), needle)) << d.status();
}

Tensor Floats(std::vector<float> values) { return Tensor::Vector(std::move(values)); }

TEST(DiscretizerTest, DiscreteSpacesPassThroughWithTheirStart) {
  const Discretizer d = MakeOk(Space::Discrete(5, 2), Space::Discrete(3, -1));
  EXPECT_EQ(d.num_states(), 5);
  EXPECT_EQ(d.num_actions(), 3);
  EXPECT_EQ(d.State(Tensor::Scalar(2)), 0);
  EXPECT_EQ(d.State(Tensor::Scalar(6)), 4);
  EXPECT_EQ(d.Action(0), Tensor::Scalar(int64_t{-1}));
  EXPECT_EQ(d.Action(2), Tensor::Scalar(int64_t{1}));
  EXPECT_EQ(d.ActionIndex(Tensor::Scalar(0)), 1);
  EXPECT_TRUE(d.Metadata().empty());
  // Taxi's spaces.
  const Discretizer taxi = MakeOk(Space::Discrete(500), Space::Discrete(6));
  EXPECT_EQ(taxi.num_states(), 500);
  EXPECT_EQ(taxi.State(Tensor::Scalar(int64_t{499})), 499);
}

TEST(DiscretizerTest, MultiDiscreteIsOneMixedRadixIndex) {
  const Discretizer d = MakeOk(Space::MultiDiscrete({3, 2}, {1, 0}), Space::MultiDiscrete({2, 3}));
  EXPECT_EQ(d.num_states(), 6);
  EXPECT_EQ(d.num_actions(), 6);
  EXPECT_EQ(d.State(Tensor::Vector(std::vector<int64_t>{3, 1})), 2 * 2 + 1);
  EXPECT_EQ(d.State(Tensor::Vector(std::vector<int64_t>{1, 0})), 0);
  EXPECT_EQ(d.Action(4), Tensor::Vector(std::vector<int64_t>{1, 1}));
  EXPECT_EQ(d.ActionIndex(Tensor::Vector(std::vector<int64_t>{1, 2})), 5);
}

TEST(DiscretizerTest, BoxObservationBinsEdgesAndClamping) {
  // Dimension 0: 4 bins of 0.5 over [-1, 1]; dimension 1: 5 bins of 2 over [0, 10].
  const Space box = Space::Box({-1.0, 0.0}, {1.0, 10.0}, {2});
  const Discretizer d = MakeOk(box, Space::Discrete(2), {.observation_bins = {4, 5}});
  EXPECT_EQ(d.num_states(), 20);
  EXPECT_EQ(d.Bin(0, -1.0), 0);
  EXPECT_EQ(d.Bin(0, -0.51), 0);
  EXPECT_EQ(d.Bin(0, -0.5), 1);  // An inner edge belongs to the bin above it.
  EXPECT_EQ(d.Bin(0, 0.0), 2);
  EXPECT_EQ(d.Bin(0, 0.49), 2);
  EXPECT_EQ(d.Bin(0, 0.5), 3);
  EXPECT_EQ(d.Bin(0, 1.0), 3);  // The upper bound is in the last bin.
  EXPECT_EQ(d.Bin(0, 7.0), 3);  // Clamped.
  EXPECT_EQ(d.Bin(0, -7.0), 0);
  EXPECT_EQ(d.Bin(0, std::nan("")), 0);
  EXPECT_EQ(d.Bin(1, 7.5), 3);
  EXPECT_EQ(d.Bin(1, 1.999), 0);
  // State: first dimension most significant.
  EXPECT_EQ(d.State(Floats({0.1f, 7.5f})), 2 * 5 + 3);
  EXPECT_EQ(d.State(Floats({-5.0f, -5.0f})), 0);
  EXPECT_EQ(d.State(Floats({5.0f, 50.0f})), 19);
  EXPECT_EQ(d.State(Tensor::Vector(std::vector<double>{0.99, 9.99})), 19);
}

TEST(DiscretizerTest, RangesComeFromTheSpaceOrTheConfig) {
  const Space box = Space::Box({-2.0, -kInf}, {2.0, kInf}, {2});
  // The infinite dimension needs a range.
  ExpectInvalid(box, Space::Discrete(2), {}, "observation dimension 1");
  ExpectInvalid(box, Space::Discrete(2), {}, "observation_low and observation_high");
  ExpectInvalid(box, Space::Discrete(2), {.observation_low = {-1.0}}, "not finite");
  const Discretizer d =
      MakeOk(box, Space::Discrete(2),
             {.observation_bins = {2}, .observation_low = {-1.0}, .observation_high = {1.0, 3.0}});
  EXPECT_EQ(d.settings().observation_bins, (std::vector<int64_t>{2, 2}));
  EXPECT_EQ(d.settings().observation_low, (std::vector<double>{-1.0, -1.0}));
  EXPECT_EQ(d.settings().observation_high, (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(d.Bin(0, -0.1), 0);
  EXPECT_EQ(d.Bin(1, 1.1), 1);
  // From the space: [-2, 2] in dimension 0.
  const Discretizer finite =
      MakeOk(Space::Box(-2.0, 2.0, {3}), Space::Discrete(2), {.observation_bins = {4}});
  EXPECT_EQ(finite.num_states(), 64);
  EXPECT_EQ(finite.settings().observation_low, (std::vector<double>{-2.0, -2.0, -2.0}));
  EXPECT_EQ(finite.Bin(2, -1.1), 0);
  EXPECT_EQ(finite.Bin(2, -0.9), 1);
}

TEST(DiscretizerTest, BadObservationSettingsAreErrors) {
  const Space box = Space::Box(-1.0, 1.0, {3});
  ExpectInvalid(box, Space::Discrete(2), {.observation_bins = {2, 3}},
                "observation_bins has 2 values, but Box");
  ExpectInvalid(box, Space::Discrete(2), {.observation_bins = {0}}, "observation_bins 0");
  ExpectInvalid(box, Space::Discrete(2), {.observation_low = {0.5}, .observation_high = {0.5}},
                "observation_low 0.5 must be below observation_high 0.5");
  ExpectInvalid(box, Space::Discrete(2), {.observation_bins = {1 << 21}}, "above 2^62");
}

TEST(DiscretizerTest, BoxActionLevelsAreEvenlySpacedIncludingTheBounds) {
  const Space action = Space::Box(-2.0, 2.0, {1});
  const Discretizer d = MakeOk(Space::Discrete(3), action, {.action_levels = {5}});
  ASSERT_EQ(d.num_actions(), 5);
  const std::vector<float> expected = {-2.0f, -1.0f, 0.0f, 1.0f, 2.0f};
  for (int64_t k = 0; k < 5; ++k) {
    const Tensor a = d.Action(k);
    EXPECT_EQ(a, Tensor(DType::kFloat32, {1}, std::vector<float>{expected[k]})) << k;
    EXPECT_TRUE(action.Contains(a));
    EXPECT_EQ(d.ActionIndex(a), k);
  }
  // Nearest level.
  EXPECT_EQ(d.ActionIndex(Floats({0.4f})), 2);
  EXPECT_EQ(d.ActionIndex(Floats({0.6f})), 3);
  EXPECT_EQ(d.ActionIndex(Floats({1.6f})), 4);
  EXPECT_EQ(d.ActionIndex(Floats({-9.0f})), 0);
  EXPECT_EQ(d.ActionIndex(Floats({9.0f})), 4);
}

TEST(DiscretizerTest, FloatLevelsStayInsideOddBounds) {
  const Space action = Space::Box(-0.3, 0.7, {2});
  const Discretizer d = MakeOk(Space::Discrete(1), action, {.action_levels = {7, 3}});
  ASSERT_EQ(d.num_actions(), 21);
  for (int64_t k = 0; k < d.num_actions(); ++k) {
    EXPECT_TRUE(action.Contains(d.Action(k))) << d.Action(k).DebugString();
    EXPECT_EQ(d.ActionIndex(d.Action(k)), k);
  }
  // Index 5 = level 1 of dimension 0 (7 levels) and level 2 of dimension 1 (3 levels).
  const Tensor a = d.Action(5);
  EXPECT_FLOAT_EQ(static_cast<float>(a.AsDouble(0)), static_cast<float>(-0.3 + 1.0 / 6));
  EXPECT_EQ(a.AsDouble(1), action.high()[1]);
  EXPECT_EQ(d.Action(0).AsDouble(0), action.low()[0]);
  // float64 spaces get float64 actions.
  const Discretizer wide =
      MakeOk(Space::Discrete(1), Space::Box(0.0, 1.0, {}, DType::kFloat64), {.action_levels = {3}});
  EXPECT_EQ(wide.Action(1), Tensor(DType::kFloat64, {}, std::vector<double>{0.5}));
}

TEST(DiscretizerTest, BadActionSettingsAreErrors) {
  ExpectInvalid(Space::Discrete(2), Space::Box(-1.0, 1.0, {1}), {.action_levels = {1}},
                "action_levels 1");
  ExpectInvalid(Space::Discrete(2), Space::Box(-1.0, 1.0, {2}), {.action_levels = {3, 3, 3}},
                "action_levels has 3 values");
  ExpectInvalid(Space::Discrete(2), Space::Box(-kInf, kInf, {1}), {}, "unbounded");
}

TEST(DiscretizerTest, PendulumCartLikeSpaces) {
  // PendulumCart-v0's Box(6) observation and Box(1) force: 6 bins a dimension, 5 force levels.
  // Bounds as in envs/physics/pendulum_cart.cc (the client never includes envs/).
  const Space observation =
      Space::Box({-M_PI, -20.0, -6.0, -20.0, -3.0, -20.0}, {M_PI, 20.0, 6.0, 20.0, 3.0, 20.0}, {6});
  const Space action = Space::Box(-50.0, 50.0, {1});
  const Discretizer d =
      MakeOk(observation, action, {.observation_bins = {6}, .action_levels = {5}});
  EXPECT_EQ(d.num_states(), 6 * 6 * 6 * 6 * 6 * 6);
  EXPECT_EQ(d.num_actions(), 5);
  EXPECT_EQ(d.Action(3), Tensor(DType::kFloat32, {1}, std::vector<float>{25.0f}));
  const int64_t state = d.State(Floats({0.01f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f}));
  EXPECT_EQ(state, ((((3 * 6 + 3) * 6 + 3) * 6 + 3) * 6 + 3) * 6 + 3);
}

TEST(DiscretizerTest, MetadataRoundTripsTheSettings) {
  const Space box = Space::Box({-1.0, -kInf}, {1.0, kInf}, {2});
  const Discretizer d = MakeOk(box, Space::Box(-1.0, 1.0, {1}),
                               {.observation_bins = {3, 7},
                                .observation_low = {-1.0, -0.1},
                                .observation_high = {1.0, 1.0 / 3},
                                .action_levels = {9}});
  const std::map<std::string, std::string> metadata = d.Metadata();
  EXPECT_EQ(metadata.at("observation_bins"), "3,7");
  EXPECT_EQ(metadata.at("action_levels"), "9");
  absl::StatusOr<DiscretizerConfig> config = Discretizer::ConfigFromMetadata(metadata);
  ASSERT_TRUE(config.ok()) << config.status();
  const Discretizer again = MakeOk(box, Space::Box(-1.0, 1.0, {1}), *config);
  EXPECT_EQ(again.settings().observation_bins, d.settings().observation_bins);
  EXPECT_EQ(again.settings().observation_low, d.settings().observation_low);
  EXPECT_EQ(again.settings().observation_high, d.settings().observation_high);  // Bit for bit.
  EXPECT_EQ(again.settings().action_levels, d.settings().action_levels);

  std::map<std::string, std::string> bad = metadata;
  bad["observation_low"] = "-1,zero";
  EXPECT_TRUE(absl::StrContains(Discretizer::ConfigFromMetadata(bad).status().message(),
                                "malformed observation_low"));
}

TEST(DiscretizerTest, ReadsItsFlagsOnlyForBoxSpaces) {
  const Space box = Space::Box(-1.0, 1.0, {2});
  Hyperparameters h(Values{{"observation_bins", "4,6"}, {"action_levels", "3"}});
  const DiscretizerConfig config = ReadDiscretizerConfig(h, box, Space::Box(-1.0, 1.0, {1}));
  ASSERT_TRUE(h.Finish().ok()) << h.Finish();
  EXPECT_EQ(config.observation_bins, (std::vector<int64_t>{4, 6}));
  EXPECT_EQ(config.action_levels, (std::vector<int64_t>{3}));

  Hyperparameters discrete(Values{{"observation_bins", "4"}});
  ReadDiscretizerConfig(discrete, Space::Discrete(4), Space::Discrete(2));
  EXPECT_TRUE(
      absl::StrContains(discrete.Finish().message(), "unknown hyperparameter --observation_bins"));

  Hyperparameters one_level(Values{{"action_levels", "1"}});
  ReadDiscretizerConfig(one_level, box, Space::Box(-1.0, 1.0, {1}));
  EXPECT_TRUE(absl::StrContains(one_level.Finish().message(), "--action_levels=1"));
}

TEST(DiscretizerTest, ObservationRangesComeFromFlags) {
  const double inf = std::numeric_limits<double>::infinity();
  const Space unbounded = Space::Box(-inf, inf, {2}, DType::kFloat64);
  Hyperparameters ranges(
      Values{{"observation_low", "-1,-2"}, {"observation_high", "1,2"}, {"observation_bins", "2"}});
  const DiscretizerConfig config = ReadDiscretizerConfig(ranges, unbounded, Space::Discrete(2));
  ASSERT_TRUE(ranges.Finish().ok()) << ranges.Finish();
  EXPECT_EQ(config.observation_low, (std::vector<double>{-1, -2}));
  EXPECT_EQ(config.observation_high, (std::vector<double>{1, 2}));
  EXPECT_TRUE(Discretizer::Make(unbounded, Space::Discrete(2), config).ok());

  Hyperparameters bad(Values{{"observation_low", "-1,x"}});
  ReadDiscretizerConfig(bad, unbounded, Space::Discrete(2));
  EXPECT_TRUE(absl::StrContains(bad.Finish().message(), "--observation_low=-1,x"));
}

}  // namespace
}  // namespace gymrpc::agents
