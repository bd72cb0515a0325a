// The vector environment: batched spaces, stacked observations, seed + i, the three autoreset
// modes step by step around an episode end, reset masks, refused calls, copy errors, and the
// same results whatever the number of threads.
#include "envs/vector_env.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <ostream>
#include <thread>

#include "common/tensor_value.h"
#include "envs/physics/register_physics.h"
#include "envs/toy_text/register_toy_text.h"

namespace gymrpc {

// Readable tensors in failure messages.
void PrintTo(const Tensor& tensor, std::ostream* os) { *os << tensor.DebugString(); }

namespace envs {
namespace {

using ::testing::HasSubstr;

const Registry& AllEnvs() {
  static const Registry* registry = [] {
    auto* r = new Registry;
    EXPECT_TRUE(RegisterToyTextEnvs(*r).ok());
    EXPECT_TRUE(RegisterPhysicsEnvs(*r).ok());
    return r;
  }();
  return *registry;
}

std::unique_ptr<VectorEnv> MakeVec(const std::string& id, int n,
                                   AutoresetMode mode = AutoresetMode::kNextStep,
                                   ThreadPool* pool = nullptr, const Struct& kwargs = {},
                                   std::optional<int> max_episode_steps = {}) {
  absl::StatusOr<std::unique_ptr<VectorEnv>> vec =
      MakeVectorEnv(AllEnvs(), id, n, kwargs, max_episode_steps, mode, pool);
  EXPECT_TRUE(vec.ok()) << vec.status();
  return vec.ok() ? std::move(*vec) : nullptr;
}

std::unique_ptr<Env> MakeSingle(const std::string& id, const Struct& kwargs = {},
                                std::optional<int> max_episode_steps = {}) {
  absl::StatusOr<std::unique_ptr<Env>> env = AllEnvs().Make(id, kwargs, "", max_episode_steps);
  EXPECT_TRUE(env.ok()) << env.status();
  return std::move(*env);
}

// Row i of a stacked tensor, as a tensor of the single shape.
Tensor RowOf(const Tensor& stacked, int64_t i) {
  const std::vector<int64_t> shape(stacked.shape().begin() + 1, stacked.shape().end());
  const int64_t k = NumElements(shape);
  return std::visit(
      [&](const auto& v) {
        using V = std::decay_t<decltype(v)>;
        return Tensor(stacked.dtype(), shape, V(v.begin() + i * k, v.begin() + (i + 1) * k));
      },
      stacked.storage());
}

Tensor Ints(std::vector<int64_t> values) { return Tensor::Vector(std::move(values)); }

std::vector<int64_t> AsInts(const Tensor& t) {
  std::vector<int64_t> v;
  for (int64_t i = 0; i < t.size(); ++i) v.push_back(t.AsInt64(i));
  return v;
}

// "S.G" in one row: Right twice reaches the goal (+10), every other move costs 1.
Struct Corridor() {
  return {{"map", Value(List{"S.G"})}, {"step_reward", -1.0}, {"goal_reward", 10.0}};
}
constexpr int64_t kLeft = 0;
constexpr int64_t kRight = 2;

// Two corridor copies, truncated at 3 steps, reset (both at 0). In the scripts below copy 0
// mostly walks Right (the goal on its 2nd step) and copy 1 dawdles until truncated.
std::unique_ptr<VectorEnv> TwoCorridors(AutoresetMode mode) {
  auto vec = MakeVec("GridWorld-v0", 2, mode, nullptr, Corridor(), 3);
  absl::StatusOr<VectorResetResult> reset = vec->Reset(0, {});
  EXPECT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(AsInts(reset->observations), (std::vector<int64_t>{0, 0}));
  return vec;
}

void ExpectStep(const absl::StatusOr<VectorStepResult>& step, std::vector<int64_t> obs,
                std::vector<double> rewards, std::vector<bool> terminated,
                std::vector<bool> truncated) {
  ASSERT_TRUE(step.ok()) << step.status();
  EXPECT_EQ(AsInts(step->observations), obs);
  EXPECT_EQ(step->rewards, rewards);
  EXPECT_EQ(step->terminated, terminated);
  EXPECT_EQ(step->truncated, truncated);
}

// GridWorld's reset info.
Struct ResetInfo() { return {{"prob", 1.0}}; }

TEST(VectorEnvSpacesTest, BoxAndDiscreteAreBatchedAsGymnasiumDoes) {
  auto cart = MakeVec("CartPole-v1", 3);
  EXPECT_EQ(cart->num_envs(), 3);
  EXPECT_EQ(cart->single_observation_space(), MakeSingle("CartPole-v1")->observation_space());
  EXPECT_EQ(cart->single_action_space(), Space::Discrete(2));
  EXPECT_EQ(cart->observation_space().kind(), Space::Kind::kBox);
  EXPECT_EQ(cart->observation_space().shape(), (std::vector<int64_t>{3, 4}));
  EXPECT_EQ(cart->observation_space().dtype(), DType::kFloat32);
  const std::vector<double>& high = cart->single_observation_space().high();
  EXPECT_EQ(std::vector<double>(cart->observation_space().high().begin() + 8,
                                cart->observation_space().high().end()),
            high);
  EXPECT_EQ(cart->action_space(), Space::MultiDiscrete({2, 2, 2}));

  auto taxi = MakeVec("Taxi-v3", 2);
  EXPECT_EQ(taxi->observation_space(), Space::MultiDiscrete({500, 500}));
  EXPECT_EQ(taxi->action_space(), Space::MultiDiscrete({6, 6}));

  auto pendulum = MakeVec("Pendulum-v1", 2);
  EXPECT_EQ(pendulum->action_space(), Space::Box(-2.0, 2.0, {2, 1}));
}

TEST(VectorEnvResetTest, CartPoleStacksFloat32RowsAndCopyIIsSeedPlusI) {
  auto vec = MakeVec("CartPole-v1", 3);
  absl::StatusOr<VectorResetResult> reset = vec->Reset(42, {});
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(reset->observations.dtype(), DType::kFloat32);
  EXPECT_EQ(reset->observations.shape(), (std::vector<int64_t>{3, 4}));
  EXPECT_TRUE(vec->observation_space().Contains(reset->observations));
  ASSERT_EQ(reset->infos.size(), 3u);
  for (int64_t i = 0; i < 3; ++i) {
    ResetResult single = *MakeSingle("CartPole-v1")->Reset(42 + i, {});
    EXPECT_EQ(RowOf(reset->observations, i), single.observation) << "copy " << i;
    EXPECT_EQ(reset->infos[i], single.info);
  }
  EXPECT_NE(RowOf(reset->observations, 0), RowOf(reset->observations, 1));
}

TEST(VectorEnvResetTest, TaxiStacksInt64StatesAndCopyIIsSeedPlusI) {
  auto vec = MakeVec("Taxi-v3", 4);
  absl::StatusOr<VectorResetResult> reset = vec->Reset(7, {});
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(reset->observations.dtype(), DType::kInt64);
  EXPECT_EQ(reset->observations.shape(), (std::vector<int64_t>{4}));
  for (int64_t i = 0; i < 4; ++i) {
    ResetResult single = *MakeSingle("Taxi-v3")->Reset(7 + i, {});
    EXPECT_EQ(RowOf(reset->observations, i), single.observation) << "copy " << i;
    EXPECT_EQ(reset->infos[i], single.info);
    EXPECT_TRUE(reset->infos[i].contains("action_mask"));
  }
}

// Each mode's exact outputs over the corridor script; the step numbers are the vector's.
TEST(VectorEnvAutoresetTest, NextStepResetsOnTheFollowingStepAndIgnoresItsAction) {
  auto vec = TwoCorridors(AutoresetMode::kNextStep);
  ExpectStep(vec->Step(Ints({kRight, kLeft})), {1, 0}, {-1, -1}, {false, false}, {false, false});
  // Copy 0 reaches the goal: its final observation is in the ordinary return.
  ExpectStep(vec->Step(Ints({kRight, kRight})), {2, 1}, {10, -1}, {true, false}, {false, false});
  // Copy 0 resets (reward 0, flags false, reset info); copy 1 is truncated at its 3rd step.
  absl::StatusOr<VectorStepResult> third = vec->Step(Ints({kRight, kLeft}));
  ExpectStep(third, {0, 0}, {0, -1}, {false, false}, {false, true});
  ASSERT_TRUE(third.ok());
  EXPECT_EQ(third->infos[0], ResetInfo());
  // Copy 1 resets; its Right is ignored (it would have moved it to 1).
  absl::StatusOr<VectorStepResult> fourth = vec->Step(Ints({kRight, kRight}));
  ExpectStep(fourth, {1, 0}, {-1, 0}, {false, false}, {false, false});
  ASSERT_TRUE(fourth.ok());
  EXPECT_EQ(fourth->infos[1], ResetInfo());
}

TEST(VectorEnvAutoresetTest, SameStepResetsAtOnceAndKeepsTheFinalObservationInInfo) {
  auto vec = TwoCorridors(AutoresetMode::kSameStep);
  ExpectStep(vec->Step(Ints({kRight, kLeft})), {1, 0}, {-1, -1}, {false, false}, {false, false});
  // Copy 0 reaches the goal: the reset observation, with the step's reward and flags.
  absl::StatusOr<VectorStepResult> second = vec->Step(Ints({kRight, kRight}));
  ExpectStep(second, {0, 1}, {10, -1}, {true, false}, {false, false});
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->infos[0].at("final_obs"), Value(2));
  EXPECT_EQ(second->infos[0].at("final_info"), Value(Struct{{"prob", 1.0}}));
  EXPECT_EQ(second->infos[0].at("prob"), Value(1.0));  // The reset info.
  EXPECT_FALSE(second->infos[1].contains("final_obs"));
  // Copy 0 goes on in its new episode; copy 1 is truncated at 0 and reset to 0.
  absl::StatusOr<VectorStepResult> third = vec->Step(Ints({kRight, kLeft}));
  ExpectStep(third, {1, 0}, {-1, -1}, {false, false}, {false, true});
  ASSERT_TRUE(third.ok());
  EXPECT_EQ(third->infos[1].at("final_obs"), Value(0));
  // No step is lost: copy 1's Right moves it; copy 0 reaches the goal again.
  absl::StatusOr<VectorStepResult> fourth = vec->Step(Ints({kRight, kRight}));
  ExpectStep(fourth, {0, 1}, {10, -1}, {true, false}, {false, false});
  ASSERT_TRUE(fourth.ok());
  EXPECT_EQ(fourth->infos[0].at("final_obs"), Value(2));
}

TEST(VectorEnvAutoresetTest, DisabledRefusesEndedCopiesUntilAMaskResetsThem) {
  auto vec = TwoCorridors(AutoresetMode::kDisabled);
  ExpectStep(vec->Step(Ints({kRight, kLeft})), {1, 0}, {-1, -1}, {false, false}, {false, false});
  ExpectStep(vec->Step(Ints({kRight, kRight})), {2, 1}, {10, -1}, {true, false}, {false, false});
  const absl::Status ended = vec->Step(Ints({kRight, kLeft})).status();
  EXPECT_EQ(ended.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(ended.message()), HasSubstr("copy 0's episode ended"));
  // Only copy 0 resets; copy 1 keeps its observation and gets no info.
  const std::vector<bool> first{true, false};
  absl::StatusOr<VectorResetResult> reset = vec->Reset(5, {}, &first);
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(AsInts(reset->observations), (std::vector<int64_t>{0, 1}));
  EXPECT_EQ(reset->infos[0], ResetInfo());
  EXPECT_TRUE(reset->infos[1].empty());
  // The refused step did not move copy 1: this is its 3rd step, the one truncated.
  ExpectStep(vec->Step(Ints({kRight, kLeft})), {1, 0}, {-1, -1}, {false, false}, {false, true});
  const absl::Status truncated = vec->Step(Ints({kRight, kRight})).status();
  EXPECT_EQ(truncated.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(truncated.message()), HasSubstr("copy 1"));
  const std::vector<bool> second{false, true};
  ASSERT_TRUE(vec->Reset(std::nullopt, {}, &second).ok());
  ExpectStep(vec->Step(Ints({kRight, kRight})), {2, 1}, {10, -1}, {true, false}, {false, false});
}

TEST(VectorEnvResetTest, AResetClearsAPendingAutoreset) {
  auto vec = TwoCorridors(AutoresetMode::kNextStep);
  ASSERT_TRUE(vec->Step(Ints({kRight, kRight})).ok());
  ExpectStep(vec->Step(Ints({kRight, kRight})), {2, 2}, {10, 10}, {true, true}, {false, false});
  // A mask reset of copy 0 only: copy 0 is stepped next, copy 1 still autoresets.
  const std::vector<bool> first{true, false};
  ASSERT_TRUE(vec->Reset(std::nullopt, {}, &first).ok());
  ExpectStep(vec->Step(Ints({kRight, kRight})), {1, 0}, {-1, 0}, {false, false}, {false, false});
  ASSERT_TRUE(vec->Step(Ints({kRight, kRight})).ok());  // {2, 1}: copy 0 at the goal.
  ASSERT_TRUE(vec->Reset(std::nullopt, {}).ok());
  ExpectStep(vec->Step(Ints({kRight, kLeft})), {1, 0}, {-1, -1}, {false, false}, {false, false});
}

TEST(VectorEnvResetTest, MaskedCopiesUseTheirOwnSeedPlusI) {
  auto vec = MakeVec("Taxi-v3", 3);
  ASSERT_TRUE(vec->Reset(100, {}).ok());
  const std::vector<bool> last{false, false, true};
  absl::StatusOr<VectorResetResult> reset = vec->Reset(11, {}, &last);
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(RowOf(reset->observations, 2), MakeSingle("Taxi-v3")->Reset(13, {})->observation);
  EXPECT_EQ(RowOf(reset->observations, 0), MakeSingle("Taxi-v3")->Reset(100, {})->observation);
  EXPECT_EQ(RowOf(reset->observations, 1), MakeSingle("Taxi-v3")->Reset(101, {})->observation);
}

TEST(VectorEnvResetTest, BadMasksAndOptionsAreRefusedAndChangeNothing) {
  auto vec = TwoCorridors(AutoresetMode::kDisabled);
  ASSERT_TRUE(vec->Step(Ints({kRight, kRight})).ok());
  const std::vector<bool> short_mask{true};
  const std::vector<bool> none{false, false};
  EXPECT_EQ(vec->Reset(0, {}, &short_mask).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(vec->Reset(0, {}, &none).status().code(), absl::StatusCode::kInvalidArgument);
  const absl::Status option = vec->Reset(0, {{"bogus", 1}}).status();
  EXPECT_EQ(option.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(option.message()), HasSubstr("copy 0: "));
  // Both copies are still at 1, one step from the goal.
  ExpectStep(vec->Step(Ints({kRight, kRight})), {2, 2}, {10, 10}, {true, true}, {false, false});
}

TEST(VectorEnvResetTest, ASeedThatWouldWrapForSomeCopyIsRefusedAndChangesNothing) {
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  auto vec = MakeVec("Taxi-v3", 3);
  ASSERT_TRUE(vec->Reset(5, {}).ok());
  absl::StatusOr<VectorStepResult> before = vec->Step(Ints({0, 0, 0}));
  ASSERT_TRUE(before.ok()) << before.status();
  // Copy 2 would get seed 2^64 + 1, that is 1.
  for (uint64_t seed : {kMax, kMax - 1}) {
    const absl::Status wraps = vec->Reset(seed, {}).status();
    EXPECT_EQ(wraps.code(), absl::StatusCode::kInvalidArgument) << seed;
    EXPECT_THAT(std::string(wraps.message()), HasSubstr("at most 2^64 - 3 = 18446744073709551613"));
  }
  // Nothing was reset: the episodes go on.
  EXPECT_TRUE(vec->Step(Ints({0, 0, 0})).ok());
  // The largest seed that fits gives copy 2 the seed 2^64 - 1, as a single environment takes it.
  absl::StatusOr<VectorResetResult> largest = vec->Reset(kMax - 2, {});
  ASSERT_TRUE(largest.ok()) << largest.status();
  EXPECT_EQ(RowOf(largest->observations, 2), MakeSingle("Taxi-v3")->Reset(kMax, {})->observation);
}

// A list of seeds, one per copy, takes any uint64 for any copy (Gymnasium's reset(seed=[...])),
// with a mask too; a list of another length is refused and changes nothing.
TEST(VectorEnvResetTest, EachCopyTakesItsOwnSeedFromAList) {
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  auto vec = MakeVec("Taxi-v3", 3);
  absl::StatusOr<VectorResetResult> listed = vec->ResetEach({kMax, 0, kMax}, {});
  ASSERT_TRUE(listed.ok()) << listed.status();
  const Tensor largest = MakeSingle("Taxi-v3")->Reset(kMax, {})->observation;
  EXPECT_EQ(RowOf(listed->observations, 0), largest);
  EXPECT_EQ(RowOf(listed->observations, 1), MakeSingle("Taxi-v3")->Reset(0, {})->observation);
  EXPECT_EQ(RowOf(listed->observations, 2), largest);

  const std::vector<bool> middle = {false, true, false};
  absl::StatusOr<VectorResetResult> masked = vec->ResetEach({1, kMax, 2}, {}, &middle);
  ASSERT_TRUE(masked.ok()) << masked.status();
  EXPECT_EQ(RowOf(masked->observations, 0), largest);
  EXPECT_EQ(RowOf(masked->observations, 1), largest);

  absl::StatusOr<VectorStepResult> before = vec->Step(Ints({0, 0, 0}));
  ASSERT_TRUE(before.ok()) << before.status();
  const absl::Status short_list = vec->ResetEach({1, 2}, {}).status();
  EXPECT_EQ(short_list.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(short_list.message()), HasSubstr("2 seeds for 3 copies"));
  EXPECT_TRUE(vec->Step(Ints({0, 0, 0})).ok());
}

// Options reach every copy, copy i exactly as a single environment reset with seed + i and
// the same options; each copy refuses bad ones as a single environment does, the wrapper's
// checks and the environment's own alike, and the refused Reset changes nothing.
TEST(VectorEnvResetTest, OptionsGoToEveryCopyAndAreRefusedAsASingleEnvironmentRefusesThem) {
  auto vec = MakeVec("CartPole-v1", 3);
  const Struct wide = {{"low", -0.2}, {"high", 0.3}};
  absl::StatusOr<VectorResetResult> reset = vec->Reset(8, wide);
  ASSERT_TRUE(reset.ok()) << reset.status();
  for (int64_t i = 0; i < 3; ++i) {
    EXPECT_EQ(RowOf(reset->observations, i),
              MakeSingle("CartPole-v1")->Reset(8 + i, wide)->observation)
        << "copy " << i;
  }
  auto twin = MakeVec("CartPole-v1", 3);
  ASSERT_TRUE(twin->Reset(8, wide).ok());
  const std::vector<std::pair<Struct, std::string>> refused = {
      {{{"low", "x"}}, "copy 0: CartPole-v1: reset option 'low' must be a double"},
      {{{"low", 0.1}, {"high", -0.1}},
       "copy 0: CartPole-v1: reset option low (0.1) must not exceed high (-0.1)"},
      {{{"bogus", 1}},
       "copy 0: CartPole-v1: unknown reset option 'bogus'; accepted reset options: "
       "low, high"},
  };
  for (const auto& [options, message] : refused) {
    const absl::Status status = vec->Reset(0, options).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << message;
    EXPECT_THAT(std::string(status.message()), HasSubstr(message));
  }
  for (int t = 0; t < 5; ++t) {
    absl::StatusOr<VectorStepResult> a = vec->Step(Ints({1, 0, 1}));
    absl::StatusOr<VectorStepResult> b = twin->Step(Ints({1, 0, 1}));
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->observations, b->observations) << "step " << t;
  }
}

TEST(VectorEnvStepTest, StepBeforeResetIsAFailedPreconditionNamingTheCopy) {
  auto vec = MakeVec("Taxi-v3", 2);
  const absl::Status status = vec->Step(Ints({0, 0})).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()), HasSubstr("copy 0"));
  // A mask reset of copy 1 alone leaves copy 0 unready.
  const std::vector<bool> second{false, true};
  ASSERT_TRUE(vec->Reset(0, {}, &second).ok());
  EXPECT_EQ(vec->Step(Ints({0, 0})).status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(VectorEnvStepTest, RefusedActionsChangeNothing) {
  auto vec = MakeVec("CartPole-v1", 3);
  auto twin = MakeVec("CartPole-v1", 3);
  ASSERT_TRUE(vec->Reset(9, {}).ok());
  ASSERT_TRUE(twin->Reset(9, {}).ok());

  const absl::Status shape = vec->Step(Ints({1, 1})).status();
  EXPECT_EQ(shape.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(shape.message()), HasSubstr("shape (2,)"));
  EXPECT_THAT(std::string(shape.message()), HasSubstr("need shape (3,)"));
  const absl::Status range = vec->Step(Ints({1, 0, 2})).status();
  EXPECT_EQ(range.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(range.message()), HasSubstr("actions[2] 2 is outside Discrete(2)"));
  const absl::Status dtype = vec->Step(Tensor::Vector(std::vector<double>{1, 0, 1})).status();
  EXPECT_EQ(dtype.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(dtype.message()), HasSubstr("actions[0] has dtype float64"));

  // Copies 0 and 1 had valid actions in the refused call, yet did not move.
  absl::StatusOr<VectorStepResult> step = vec->Step(Ints({1, 0, 1}));
  absl::StatusOr<VectorStepResult> expected = twin->Step(Ints({1, 0, 1}));
  ASSERT_TRUE(step.ok() && expected.ok());
  EXPECT_EQ(step->observations, expected->observations);
}

TEST(VectorEnvStepTest, BoxActionsAreRowsCheckedOneByOne) {
  auto vec = MakeVec("Pendulum-v1", 2);
  ASSERT_TRUE(vec->Reset(1, {}).ok());
  const Tensor nan(DType::kFloat32, {2, 1}, std::vector<float>{0.5f, std::nanf("")});
  const absl::Status status = vec->Step(nan).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("actions[1][0] is NaN"));
  EXPECT_EQ(vec->Step(Tensor::Vector(std::vector<float>{0.5f, 1.0f})).status().code(),
            absl::StatusCode::kInvalidArgument);

  const Tensor actions(DType::kFloat32, {2, 1}, std::vector<float>{0.5f, -2.0f});
  absl::StatusOr<VectorStepResult> step = vec->Step(actions);
  ASSERT_TRUE(step.ok()) << step.status();
  for (int64_t i = 0; i < 2; ++i) {
    auto single = MakeSingle("Pendulum-v1");
    ASSERT_TRUE(single->Reset(1 + i, {}).ok());
    StepResult expected = *single->Step(RowOf(actions, i));
    EXPECT_EQ(RowOf(step->observations, i), expected.observation) << "copy " << i;
    EXPECT_EQ(step->rewards[i], expected.reward);
  }
}

// Wraps an environment; its `fail_at`-th Step fails.
class FailingEnv : public Env {
 public:
  FailingEnv(std::unique_ptr<Env> env, int fail_at) : env_(std::move(env)), fail_at_(fail_at) {}
  const Space& observation_space() const override { return env_->observation_space(); }
  const Space& action_space() const override { return env_->action_space(); }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override {
    return env_->Reset(seed, options);
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    if (++steps_ == fail_at_) return absl::InternalError("the simulator diverged");
    return env_->Step(action);
  }
  absl::StatusOr<RenderFrame> Render() override { return env_->Render(); }

 private:
  std::unique_ptr<Env> env_;
  int fail_at_;
  int steps_ = 0;
};

TEST(VectorEnvStepTest, ACopysErrorNamesItAndRequiresAFullReset) {
  ThreadPool pool(2);
  std::vector<std::unique_ptr<Env>> envs;
  envs.push_back(MakeSingle("Taxi-v3"));
  envs.push_back(std::make_unique<FailingEnv>(MakeSingle("Taxi-v3"), 2));
  envs.push_back(MakeSingle("Taxi-v3"));
  auto vec = VectorEnv::Create(std::move(envs), AutoresetMode::kNextStep, &pool);
  ASSERT_TRUE(vec.ok()) << vec.status();
  ASSERT_TRUE((*vec)->Reset(0, {}).ok());
  ASSERT_TRUE((*vec)->Step(Ints({0, 0, 0})).ok());
  const absl::Status failed = (*vec)->Step(Ints({0, 0, 0})).status();
  EXPECT_EQ(failed.code(), absl::StatusCode::kInternal);
  EXPECT_EQ(failed.message(), "copy 1: the simulator diverged");
  EXPECT_EQ((*vec)->Step(Ints({0, 0, 0})).status().code(), absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE((*vec)->Reset(0, {}).ok());
  EXPECT_TRUE((*vec)->Step(Ints({0, 0, 0})).ok());
}

TEST(VectorEnvCreateTest, RefusesNoCopiesNullCopiesAndDifferentEnvironments) {
  EXPECT_EQ(VectorEnv::Create({}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeVectorEnv(AllEnvs(), "Taxi-v3", 0).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeVectorEnv(AllEnvs(), "Nope-v0", 2).status().code(), absl::StatusCode::kNotFound);
  std::vector<std::unique_ptr<Env>> with_null;
  with_null.push_back(MakeSingle("Taxi-v3"));
  with_null.push_back(nullptr);
  EXPECT_EQ(VectorEnv::Create(std::move(with_null)).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::vector<std::unique_ptr<Env>> mixed;
  mixed.push_back(MakeSingle("Taxi-v3"));
  mixed.push_back(MakeSingle("CartPole-v1"));
  const absl::Status status = VectorEnv::Create(std::move(mixed)).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("copy 1"));
}

// Everything a run returns, to compare runs.
struct Record {
  Tensor observations;
  std::vector<double> rewards;
  std::vector<bool> terminated;
  std::vector<bool> truncated;
  std::vector<Struct> infos;
  bool operator==(const Record&) const = default;
};

// Resets with `seed`, then steps with actions drawn from a generator of their own.
std::vector<Record> Rollout(VectorEnv& vec, uint64_t seed, int steps) {
  std::vector<Record> records;
  absl::StatusOr<VectorResetResult> reset = vec.Reset(seed, {});
  EXPECT_TRUE(reset.ok()) << reset.status();
  records.push_back({reset->observations, {}, {}, {}, reset->infos});
  Rng rng(seed + 1000);
  for (int t = 0; t < steps; ++t) {
    absl::StatusOr<VectorStepResult> step = vec.Step(vec.action_space().Sample(rng));
    EXPECT_TRUE(step.ok()) << step.status();
    if (!step.ok()) break;
    records.push_back(
        {step->observations, step->rewards, step->terminated, step->truncated, step->infos});
  }
  return records;
}

// The same run, done by hand on single environments as Gymnasium's SyncVectorEnv does it.
std::vector<Record> ReferenceRun(const std::string& id, int n, AutoresetMode mode, uint64_t seed,
                                 int steps, int& episode_ends) {
  std::vector<std::unique_ptr<Env>> envs;
  std::vector<bool> ended(static_cast<size_t>(n), false);
  Record first;
  std::vector<float> first_stacked;
  for (int i = 0; i < n; ++i) {
    envs.push_back(MakeSingle(id));
    ResetResult r = *envs.back()->Reset(seed + static_cast<uint64_t>(i), {});
    first_stacked.insert(first_stacked.end(), r.observation.values<float>().begin(),
                         r.observation.values<float>().end());
    first.infos.push_back(r.info);
  }
  first.observations = Tensor(DType::kFloat32, {n, 4}, std::move(first_stacked));
  std::vector<Record> records = {first};
  const Space action_space = *BatchSpace(envs.front()->action_space(), n);
  Rng rng(seed + 1000);
  for (int t = 0; t < steps; ++t) {
    const Tensor actions = action_space.Sample(rng);
    Record step;
    std::vector<float> stacked;
    for (int i = 0; i < n; ++i) {
      Env& env = *envs[static_cast<size_t>(i)];
      Tensor obs;
      double reward = 0.0;
      bool terminated = false;
      bool truncated = false;
      Struct info;
      if (ended[static_cast<size_t>(i)]) {
        ResetResult r = *env.Reset(std::nullopt, {});
        obs = r.observation;
        info = r.info;
        ended[static_cast<size_t>(i)] = false;
      } else {
        StepResult s = *env.Step(Tensor::Scalar(actions.AsInt64(i)));
        obs = s.observation;
        reward = s.reward;
        terminated = s.terminated;
        truncated = s.truncated;
        info = s.info;
        if (terminated || truncated) {
          ++episode_ends;
          if (mode == AutoresetMode::kSameStep) {
            ResetResult r = *env.Reset(std::nullopt, {});
            info = r.info;
            info["final_obs"] = TensorToValue(s.observation);
            info["final_info"] = Value(s.info);
            obs = r.observation;
          } else {
            ended[static_cast<size_t>(i)] = true;
          }
        }
      }
      const std::vector<float>& row = obs.values<float>();
      stacked.insert(stacked.end(), row.begin(), row.end());
      step.rewards.push_back(reward);
      step.terminated.push_back(terminated);
      step.truncated.push_back(truncated);
      step.infos.push_back(info);
    }
    step.observations = Tensor(DType::kFloat32, {n, 4}, std::move(stacked));
    records.push_back(std::move(step));
  }
  return records;
}

class VectorEnvModeTest : public ::testing::TestWithParam<AutoresetMode> {};

TEST_P(VectorEnvModeTest, CartPoleMatchesSingleEnvironmentsStepForStep) {
  ThreadPool pool(4);
  auto vec = MakeVec("CartPole-v1", 4, GetParam(), &pool);
  int episode_ends = 0;
  const std::vector<Record> expected =
      ReferenceRun("CartPole-v1", 4, GetParam(), 3, 150, episode_ends);
  EXPECT_GT(episode_ends, 10);  // Random pushes end an episode every ~20 steps.
  const std::vector<Record> actual = Rollout(*vec, 3, 150);
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t t = 0; t < actual.size(); ++t) ASSERT_EQ(actual[t], expected[t]) << "step " << t;
}

INSTANTIATE_TEST_SUITE_P(Modes, VectorEnvModeTest,
                         ::testing::Values(AutoresetMode::kNextStep, AutoresetMode::kSameStep));

TEST(VectorEnvThreadsTest, ResultsDoNotDependOnTheNumberOfThreads) {
  const Struct rainy = {{"is_rainy", true}};
  for (AutoresetMode mode : {AutoresetMode::kNextStep, AutoresetMode::kSameStep}) {
    for (const auto& [id, kwargs] :
         std::vector<std::pair<std::string, Struct>>{{"CartPole-v1", {}}, {"Taxi-v3", rainy}}) {
      auto inline_vec = MakeVec(id, 8, mode, nullptr, kwargs);
      const std::vector<Record> expected = Rollout(*inline_vec, 21, 200);
      for (int threads : {0, 1, 4}) {
        ThreadPool pool(threads);
        auto vec = MakeVec(id, 8, mode, &pool, kwargs);
        vec->set_parallel_work_threshold(std::chrono::microseconds(0));
        EXPECT_TRUE(Rollout(*vec, 21, 200) == expected) << id << " with " << threads << " threads";
      }
    }
  }
}

TEST(VectorEnvThreadsTest, VectorEnvironmentsShareAPoolFromSeveralThreads) {
  ThreadPool pool(4);
  std::vector<std::vector<Record>> expected;
  for (uint64_t seed = 0; seed < 3; ++seed) {
    expected.push_back(Rollout(*MakeVec("CartPole-v1", 6), seed, 150));
  }
  std::vector<std::vector<Record>> actual(3);
  std::vector<std::thread> threads;
  for (uint64_t seed = 0; seed < 3; ++seed) {
    threads.emplace_back([&, seed] {
      auto vec = MakeVec("CartPole-v1", 6, AutoresetMode::kNextStep, &pool);
      vec->set_parallel_work_threshold(std::chrono::microseconds(0));
      actual[seed] = Rollout(*vec, seed, 150);
    });
  }
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < 3; ++i) EXPECT_TRUE(actual[i] == expected[i]) << "seed " << i;
}

// A copy whose steps take at least 1 ms: CartPole-v1 and a sleep.
class SlowCartPole final : public Env {
 public:
  SlowCartPole() : inner_(MakeSingle("CartPole-v1")) {}
  const Space& observation_space() const override { return inner_->observation_space(); }
  const Space& action_space() const override { return inner_->action_space(); }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override {
    return inner_->Reset(seed, options);
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return inner_->Step(action);
  }
  absl::StatusOr<RenderFrame> Render() override { return inner_->Render(); }

 private:
  std::unique_ptr<Env> inner_;
};

TEST(VectorEnvThreadsTest, OnlyCopiesWorthWakingThreadsForStepOnThePool) {
  ThreadPool pool(2);
  auto cheap = MakeVec("CartPole-v1", 8, AutoresetMode::kNextStep, &pool);
  std::vector<std::unique_ptr<Env>> slow_copies;
  for (int i = 0; i < 8; ++i) slow_copies.push_back(std::make_unique<SlowCartPole>());
  absl::StatusOr<std::unique_ptr<VectorEnv>> slow =
      VectorEnv::Create(std::move(slow_copies), AutoresetMode::kNextStep, &pool);
  ASSERT_TRUE(slow.ok()) << slow.status();
  // A threshold of 4 ms: 8 CartPole steps take about 14 us (up to 10 times that in sanitizer
  // builds), 8 slow ones at least 8 ms, far from it on either side. A cheap call that the
  // machine preempts may look slow for a few calls after.
  cheap->set_parallel_work_threshold(std::chrono::milliseconds(4));
  (*slow)->set_parallel_work_threshold(std::chrono::milliseconds(4));
  const Tensor actions(DType::kInt64, {8}, std::vector<int64_t>(8, 1));
  int cheap_parallel_calls = 0;
  int slow_parallel_calls = 0;
  ASSERT_TRUE(cheap->Reset(0, {}).ok());
  ASSERT_TRUE((*slow)->Reset(0, {}).ok());
  for (int t = 0; t < 20; ++t) {
    ASSERT_TRUE(cheap->Step(actions).ok());
    ASSERT_TRUE((*slow)->Step(actions).ok());
    cheap_parallel_calls += cheap->runs_in_parallel();
    slow_parallel_calls += (*slow)->runs_in_parallel();
  }
  EXPECT_LE(cheap_parallel_calls, 5);
  EXPECT_EQ(slow_parallel_calls, 20);
  // Without a pool there is nothing to run on.
  auto alone = MakeVec("CartPole-v1", 8);
  alone->set_parallel_work_threshold(std::chrono::microseconds(0));
  EXPECT_FALSE(alone->runs_in_parallel());
}

}  // namespace
}  // namespace envs
}  // namespace gymrpc
