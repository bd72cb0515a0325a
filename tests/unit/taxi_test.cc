#include "envs/toy_text/taxi.h"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/rng.h"
#include "envs/registry.h"
#include "gtest/gtest.h"

namespace gymrpc::envs {
namespace {

constexpr int64_t kSouth = 0, kNorth = 1, kEast = 2, kWest = 3, kPickup = 4, kDropoff = 5;
constexpr int kInTaxi = 4;

std::unique_ptr<TaxiEnv> MakeEnv(const Struct& kwargs = {}) {
  absl::StatusOr<Kwargs> parsed = Kwargs::Parse("Taxi-v3", TaxiSpec().kwargs, kwargs);
  EXPECT_TRUE(parsed.ok()) << parsed.status();
  absl::StatusOr<std::unique_ptr<Env>> env = MakeTaxi(*parsed, "ansi");
  EXPECT_TRUE(env.ok()) << env.status();
  EXPECT_NE(dynamic_cast<TaxiEnv*>(env->get()), nullptr);
  return std::unique_ptr<TaxiEnv>(static_cast<TaxiEnv*>(env->release()));
}

// Taxi-v3 as a user makes it, through the registry and its wrappers.
absl::StatusOr<std::unique_ptr<Env>> MakeRegistered(const std::string& render_mode = "") {
  static const Registry* registry = [] {
    auto* r = new Registry;
    EXPECT_TRUE(r->Register(TaxiSpec(), MakeTaxi).ok());
    return r;
  }();
  return registry->Make("Taxi-v3", {}, render_mode);
}

int64_t Obs(const Tensor& t) { return t.values<int64_t>().at(0); }

StepResult StepOrDie(TaxiEnv& env, int64_t action) {
  absl::StatusOr<StepResult> r = env.Step(Tensor::Scalar(action));
  EXPECT_TRUE(r.ok()) << r.status();
  return *std::move(r);
}

// The walls read off the map by hand: {row, col} whose east side is '|' inside the grid.
//   |R: | : :G|   wall east of (0,1)
//   | : | : : |   wall east of (1,1)
//   | : : : : |
//   | | : | : |   walls east of (3,0) and (3,2)
//   |Y| : |B: |   walls east of (4,0) and (4,2)
const std::set<std::pair<int, int>> kWallEastOf = {{0, 1}, {1, 1}, {3, 0}, {3, 2}, {4, 0}, {4, 2}};

bool Blocked(int row, int col, int64_t action) {
  switch (action) {
    case kSouth:
      return row == 4;
    case kNorth:
      return row == 0;
    case kEast:
      return col == 4 || kWallEastOf.count({row, col}) > 0;
    default:
      return col == 0 || kWallEastOf.count({row, col - 1}) > 0;
  }
}

TEST(TaxiTest, SpecAndSpaces) {
  const EnvSpec spec = TaxiSpec();
  EXPECT_EQ(spec.id, "Taxi-v3");
  EXPECT_EQ(spec.max_episode_steps, 200);
  EXPECT_EQ(spec.reward_threshold, 8.0);
  EXPECT_EQ(spec.render_modes, (std::vector<std::string>{"ansi", "rgb_array"}));
  EXPECT_EQ(spec.render_fps, 4.0);
  ASSERT_EQ(spec.kwargs.size(), 2u);
  EXPECT_EQ(spec.kwargs[0].name, "is_rainy");
  EXPECT_EQ(spec.kwargs[1].name, "fickle_passenger");
  auto env = MakeEnv();
  EXPECT_EQ(env->observation_space(), Space::Discrete(500));
  EXPECT_EQ(env->action_space(), Space::Discrete(6));
}

TEST(TaxiTest, BadRenderModeAndKwargsAreRejected) {
  absl::StatusOr<Kwargs> kwargs = Kwargs::Parse("Taxi-v3", TaxiSpec().kwargs, {});
  ASSERT_TRUE(kwargs.ok());
  EXPECT_TRUE(MakeTaxi(*kwargs, "").ok());
  const absl::Status human = MakeRegistered("human").status();
  EXPECT_EQ(human.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(human.message().find("Taxi-v3: render_mode 'human' is not declared; declared render "
                                 "modes: ansi, rgb_array"),
            std::string::npos)
      << human;
  std::unique_ptr<Env> no_render = *MakeRegistered();
  ASSERT_TRUE(no_render->Reset(0, {}).ok());
  const absl::Status none = no_render->Render().status();
  EXPECT_EQ(none.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(none.message().find("Taxi-v3: the environment was made without a render_mode"),
            std::string::npos)
      << none;
  EXPECT_FALSE(Kwargs::Parse("Taxi-v3", TaxiSpec().kwargs, {{"is_raining", true}}).ok());
}

TEST(TaxiTest, EncodeDecodeRoundTrip) {
  std::set<int64_t> seen;
  for (int row = 0; row < 5; ++row) {
    for (int col = 0; col < 5; ++col) {
      for (int passenger = 0; passenger < 5; ++passenger) {
        for (int destination = 0; destination < 4; ++destination) {
          const TaxiState s{row, col, passenger, destination};
          const int64_t code = EncodeTaxiState(s);
          EXPECT_EQ(code, ((row * 5 + col) * 5 + passenger) * 4 + destination);
          EXPECT_EQ(DecodeTaxiState(code), s);
          seen.insert(code);
        }
      }
    }
  }
  EXPECT_EQ(seen.size(), 500u);
  for (int64_t code = 0; code < 500; ++code)
    EXPECT_EQ(EncodeTaxiState(DecodeTaxiState(code)), code);
}

TEST(TaxiTest, EveryWallBlocksAndEveryOpeningPasses) {
  auto env = MakeEnv();
  const TransitionModel& model = *env->transition_model();
  for (int row = 0; row < 5; ++row) {
    for (int col = 0; col < 5; ++col) {
      for (int64_t action = kSouth; action <= kWest; ++action) {
        const int64_t state = EncodeTaxiState({row, col, 0, 1});
        TaxiState expected{row, col, 0, 1};
        if (!Blocked(row, col, action)) {
          expected.row += action == kSouth ? 1 : action == kNorth ? -1 : 0;
          expected.col += action == kEast ? 1 : action == kWest ? -1 : 0;
        }
        ASSERT_EQ(model.outcomes(state, action).size(), 1u);
        EXPECT_EQ(DecodeTaxiState(model.outcomes(state, action)[0].next_state), expected)
            << "cell (" << row << "," << col << ") action " << action;
        env->set_state(state);
        const StepResult r = StepOrDie(*env, action);
        EXPECT_EQ(DecodeTaxiState(Obs(r.observation)), expected);
        EXPECT_EQ(r.reward, -1.0);
        EXPECT_FALSE(r.terminated);
      }
    }
  }
}

TEST(TaxiTest, Rewards) {
  auto env = MakeEnv();
  auto step_from = [&](TaxiState s, int64_t action) {
    env->set_state(EncodeTaxiState(s));
    return StepOrDie(*env, action);
  };
  // Correct drop-off at G: +20, terminated, the passenger left at the destination.
  StepResult r = step_from({0, 4, kInTaxi, 1}, kDropoff);
  EXPECT_EQ(r.reward, 20.0);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(DecodeTaxiState(Obs(r.observation)), (TaxiState{0, 4, 1, 1}));
  // Drop-off at another stand (Y, destination G): the step cost only, passenger waits at Y.
  r = step_from({4, 0, kInTaxi, 1}, kDropoff);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(DecodeTaxiState(Obs(r.observation)), (TaxiState{4, 0, 2, 1}));
  // Illegal drop-offs: away from every stand, and with no passenger aboard.
  for (const TaxiState s : {TaxiState{2, 2, kInTaxi, 1}, TaxiState{0, 4, 0, 1}}) {
    r = step_from(s, kDropoff);
    EXPECT_EQ(r.reward, -10.0);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(Obs(r.observation), EncodeTaxiState(s));
  }
  // Legal pick-up at B.
  r = step_from({4, 3, 3, 0}, kPickup);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_EQ(DecodeTaxiState(Obs(r.observation)), (TaxiState{4, 3, kInTaxi, 0}));
  // Illegal pick-ups: not at a stand, at the wrong stand, passenger already aboard.
  for (const TaxiState s :
       {TaxiState{2, 2, 0, 1}, TaxiState{0, 4, 0, 1}, TaxiState{0, 0, kInTaxi, 1}}) {
    r = step_from(s, kPickup);
    EXPECT_EQ(r.reward, -10.0);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(Obs(r.observation), EncodeTaxiState(s));
  }
  // Every move in every state costs -1; only the correct drop-off terminates or pays +20.
  const TransitionModel& model = *env->transition_model();
  for (int64_t state = 0; state < 500; ++state) {
    const TaxiState s = DecodeTaxiState(state);
    for (int64_t action = 0; action < 6; ++action) {
      const Transition& t = model.outcomes(state, action)[0];
      if (action <= kWest) {
        EXPECT_EQ(t.reward, -1.0);
      }
      const bool delivery =
          action == kDropoff && s.passenger == kInTaxi &&
          EncodeTaxiState({s.row, s.col, s.destination, s.destination}) == t.next_state;
      EXPECT_EQ(t.terminated, delivery);
      EXPECT_EQ(t.reward == 20.0, delivery);
    }
  }
}

TEST(TaxiTest, StartingDistributionIsUniformOverThe300ValidStates) {
  auto env = MakeEnv();
  std::map<int64_t, int> counts;
  for (uint64_t seed = 0; seed < 30000; ++seed) {
    absl::StatusOr<ResetResult> r = env->Reset(seed, {});
    ASSERT_TRUE(r.ok());
    const TaxiState s = DecodeTaxiState(Obs(r->observation));
    ASSERT_NE(s.passenger, kInTaxi);
    ASSERT_NE(s.passenger, s.destination);
    ++counts[Obs(r->observation)];
  }
  EXPECT_EQ(counts.size(), 300u);
  for (const auto& [state, n] : counts) {  // 100 expected; a 5-sigma band.
    EXPECT_GT(n, 50) << state;
    EXPECT_LT(n, 150) << state;
  }
}

// Gymnasium's start states for env.reset(seed=s), s = 0..4, computed with numpy 1.24 by
// reproducing Gymnasium's initial_state_distrib and categorical_sample:
//   d = np.zeros(500)
//   for r in range(5):
//    for c in range(5):
//     for p in range(5):
//      for t in range(4):
//       if p < 4 and p != t: d[((r * 5 + c) * 5 + p) * 4 + t] += 1
//   d /= d.sum()
//   [int(np.argmax(np.cumsum(d) > np.random.default_rng(s).random())) for s in range(5)]
TEST(TaxiTest, StartStatesMatchGymnasiumForSeeds0To4) {
  const std::vector<int64_t> kGymnasiumStarts = {314, 252, 128, 42, 468};
  auto env = MakeEnv();
  for (uint64_t seed = 0; seed < kGymnasiumStarts.size(); ++seed) {
    absl::StatusOr<ResetResult> r = env->Reset(seed, {});
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(Obs(r->observation), kGymnasiumStarts[seed]) << "seed " << seed;
  }
}

TEST(TaxiTest, TransitionModelAgreesWithStep) {
  auto env = MakeEnv();
  const TransitionModel& model = *env->transition_model();
  ASSERT_EQ(model.num_states(), 500);
  ASSERT_EQ(model.num_actions(), 6);
  for (int64_t state = 0; state < 500; ++state) {
    for (int64_t action = 0; action < 6; ++action) {
      const std::vector<Transition>& outcomes = model.outcomes(state, action);
      ASSERT_EQ(outcomes.size(), 1u);
      EXPECT_EQ(outcomes[0].probability, 1.0);
      env->set_state(state);
      const StepResult r = StepOrDie(*env, action);
      EXPECT_EQ(Obs(r.observation), outcomes[0].next_state);
      EXPECT_EQ(r.reward, outcomes[0].reward);
      EXPECT_EQ(r.terminated, outcomes[0].terminated);
      EXPECT_EQ(r.info.at("prob"), Value(1.0));
    }
  }
}

TEST(TaxiTest, RainyStepSamplesTheModelAsCategoricalSample) {
  auto env = MakeEnv({{"is_rainy", true}});
  const TransitionModel& model = *env->transition_model();
  uint64_t seed = 0;
  for (int64_t state = 0; state < 500; ++state) {
    for (int64_t action = 0; action < 6; ++action) {
      const std::vector<Transition>& outcomes = model.outcomes(state, action);
      ASSERT_EQ(outcomes.size(), action <= kWest ? 3u : 1u);
      ASSERT_TRUE(env->Reset(seed, {}).ok());
      env->set_state(state);
      const StepResult r = StepOrDie(*env, action);
      // The same draws by hand: the start state's uniform, then argmax(cumsum(p) > u).
      Rng rng(seed++);
      rng.Uniform();
      const double u = rng.Uniform();
      double cumulative = 0.0;
      size_t i = 0;
      while (!(cumulative + outcomes[i].probability > u)) cumulative += outcomes[i++].probability;
      EXPECT_EQ(Obs(r.observation), outcomes[i].next_state);
      EXPECT_EQ(r.reward, outcomes[i].reward);
      EXPECT_EQ(r.info.at("prob"), Value(outcomes[i].probability));
    }
  }
}

TEST(TaxiTest, RainyMovesFollowGymnasium) {
  auto env = MakeEnv({{"is_rainy", true}});
  const TransitionModel& model = *env->transition_model();
  auto cells = [&](TaxiState s, int64_t action) {
    std::vector<std::pair<std::pair<int, int>, double>> out;
    for (const Transition& t : model.outcomes(EncodeTaxiState(s), action)) {
      const TaxiState n = DecodeTaxiState(t.next_state);
      EXPECT_EQ(n.passenger, s.passenger);
      EXPECT_EQ(n.destination, s.destination);
      EXPECT_EQ(t.reward, -1.0);
      EXPECT_FALSE(t.terminated);
      out.push_back({{n.row, n.col}, t.probability});
    }
    return out;
  };
  using Outcomes = std::vector<std::pair<std::pair<int, int>, double>>;
  // Open cell (2,2): intended, then the two side slips in Gymnasium's order.
  EXPECT_EQ(cells({2, 2, 0, 1}, kSouth), (Outcomes{{{3, 2}, 0.8}, {{2, 1}, 0.1}, {{2, 3}, 0.1}}));
  EXPECT_EQ(cells({2, 3, 0, 1}, kEast), (Outcomes{{{2, 4}, 0.8}, {{3, 3}, 0.1}, {{1, 3}, 0.1}}));
  // East from (2,2) cannot slip at all: (3,2) has a wall on its east side, (1,2) on its west.
  EXPECT_EQ(cells({2, 2, 0, 1}, kEast), (Outcomes{{{2, 3}, 0.8}, {{2, 2}, 0.1}, {{2, 2}, 0.1}}));
  // South into the bottom edge at B still slips east (west is a wall).
  EXPECT_EQ(cells({4, 3, 0, 1}, kSouth), (Outcomes{{{4, 3}, 0.8}, {{4, 3}, 0.1}, {{4, 4}, 0.1}}));
  // West into the wall at (4,1) never slips.
  EXPECT_EQ(cells({4, 1, 0, 1}, kWest), (Outcomes{{{4, 1}, 0.8}, {{4, 1}, 0.1}, {{4, 1}, 0.1}}));
  // East from B: the north slip to (3,3) is refused because (3,3) has a wall on its west side.
  EXPECT_EQ(cells({4, 3, 0, 1}, kEast), (Outcomes{{{4, 4}, 0.8}, {{4, 3}, 0.1}, {{4, 3}, 0.1}}));
  // Pick-up and drop-off are as without rain.
  auto dry = MakeEnv();
  for (int64_t state = 0; state < 500; ++state) {
    for (int64_t action = kPickup; action <= kDropoff; ++action) {
      EXPECT_EQ(model.outcomes(state, action), dry->transition_model()->outcomes(state, action));
    }
  }
}

TEST(TaxiTest, ActionMask) {
  auto env = MakeEnv();
  const TransitionModel& model = *env->transition_model();
  for (int64_t state = 0; state < 500; ++state) {
    const TaxiState s = DecodeTaxiState(state);
    const std::array<int, 6> mask = TaxiActionMask(state);
    for (int64_t action = 0; action < 6; ++action) {
      // In Taxi an action is unmasked exactly when it changes the state.
      EXPECT_EQ(mask[action] == 1, model.outcomes(state, action)[0].next_state != state)
          << "state " << state << " action " << action;
      if (action <= kWest) {
        EXPECT_EQ(mask[action] == 1, !Blocked(s.row, s.col, action));
      }
    }
  }
  absl::StatusOr<ResetResult> reset = env->Reset(7, {});
  ASSERT_TRUE(reset.ok());
  auto as_list = [](int64_t obs) {
    List l;
    for (int bit : TaxiActionMask(obs)) l.emplace_back(bit);
    return Value(l);
  };
  EXPECT_EQ(reset->info.at("prob"), Value(1.0));
  EXPECT_EQ(reset->info.at("action_mask"), as_list(Obs(reset->observation)));
  Rng actions(99);
  for (int i = 0; i < 300; ++i) {
    const StepResult r = StepOrDie(*env, actions.Integers(0, 6));
    EXPECT_EQ(r.info.size(), 2u);
    EXPECT_EQ(r.info.at("action_mask"), as_list(Obs(r.observation)));
    if (r.terminated) {
      ASSERT_TRUE(env->Reset(std::nullopt, {}).ok());
    }
  }
}

TEST(TaxiTest, AnsiRender) {
  auto env = MakeEnv();
  absl::StatusOr<ResetResult> reset = env->Reset(0, {});
  ASSERT_TRUE(reset.ok());
  ASSERT_EQ(DecodeTaxiState(Obs(reset->observation)), (TaxiState{3, 0, 3, 2}));
  absl::StatusOr<RenderFrame> frame = env->Render();
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(std::get<std::string>(*frame),
            "+---------+\n"
            "|R: | : :G|\n"
            "| : | : : |\n"
            "| : : : : |\n"
            "|\x1b[43m \x1b[0m| : | : |\n"
            "|\x1b[35mY\x1b[0m| : |\x1b[34;1mB\x1b[0m: |\n"
            "+---------+\n"
            "\n");
  // South onto Y, the destination: the taxi's colour nests inside the destination's.
  StepOrDie(*env, kSouth);
  EXPECT_EQ(std::get<std::string>(*env->Render()),
            "+---------+\n"
            "|R: | : :G|\n"
            "| : | : : |\n"
            "| : : : : |\n"
            "| | : | : |\n"
            "|\x1b[35m\x1b[43mY\x1b[0m\x1b[0m| : |\x1b[34;1mB\x1b[0m: |\n"
            "+---------+\n"
            "  (South)\n");
  // Carrying the passenger, on an empty cell: green with '_'.
  env->set_state(EncodeTaxiState({2, 2, kInTaxi, 1}));
  StepOrDie(*env, kPickup);
  EXPECT_EQ(std::get<std::string>(*env->Render()),
            "+---------+\n"
            "|R: | : :\x1b[35mG\x1b[0m|\n"
            "| : | : : |\n"
            "| : :\x1b[42m_\x1b[0m: : |\n"
            "| | : | : |\n"
            "|Y| : |B: |\n"
            "+---------+\n"
            "  (Pickup)\n");
}

std::array<uint8_t, 3> PixelAt(const Tensor& frame, int x, int y) {
  const std::vector<uint8_t>& v = frame.values<uint8_t>();
  const size_t i = (static_cast<size_t>(y) * 550 + static_cast<size_t>(x)) * 3;
  return {v.at(i), v.at(i + 1), v.at(i + 2)};
}

// Gymnasium's picture: 550x350, cell (row, col) of the grid at pixel ((2 col + 1) 50, (row + 1)
// 50), the stands' colours at half strength 10 pixels below their cells.
TEST(TaxiTest, RgbArrayRender) {
  absl::StatusOr<std::unique_ptr<Env>> env = MakeRegistered("rgb_array");
  ASSERT_TRUE(env.ok()) << env.status();
  ASSERT_TRUE((*env)->Reset(0, {}).ok());  // Taxi at (3, 0), passenger at B, destination Y.
  absl::StatusOr<RenderFrame> frame = (*env)->Render();
  ASSERT_TRUE(frame.ok()) << frame.status();
  const Tensor& picture = std::get<Tensor>(*frame);
  EXPECT_EQ(picture.dtype(), DType::kUint8);
  EXPECT_EQ(picture.shape(), (std::vector<int64_t>{350, 550, 3}));
  const std::array<uint8_t, 3> road{190, 190, 190};
  EXPECT_EQ(PixelAt(picture, 125, 125), road);  // The map's ':' between cells (1, 0) and (1, 1).
  // The median of the wall east of (1, 1), the map's '|' at column 4 of row 2.
  EXPECT_EQ(PixelAt(picture, 225, 125), (std::array<uint8_t, 3>{70, 110, 60}));
  // R's stand (0, 0) in half red; G's (0, 4) in half green: their lower halves.
  EXPECT_EQ(PixelAt(picture, 55, 95), (std::array<uint8_t, 3>{222, 95, 95}));
  EXPECT_EQ(PixelAt(picture, 455, 95), (std::array<uint8_t, 3>{95, 222, 95}));
  // The taxi at (3, 0): its body, and facing South after reset, the windscreen at the bottom
  // (beside the roof of the destination below it, drawn over the taxi as Gymnasium's is).
  EXPECT_EQ(PixelAt(picture, 75, 215), (std::array<uint8_t, 3>{250, 200, 20}));
  EXPECT_EQ(PixelAt(picture, 65, 234), (std::array<uint8_t, 3>{40, 60, 90}));
  EXPECT_EQ(PixelAt(picture, 75, 235), (std::array<uint8_t, 3>{90, 30, 20}));
  // The passenger waits at B (4, 3): their body.
  EXPECT_EQ(PixelAt(picture, 375, 285), (std::array<uint8_t, 3>{30, 60, 200}));

  // North: the taxi moves to (2, 0) and faces North; its old cell is road again.
  ASSERT_TRUE((*env)->Step(Tensor::Scalar(kNorth)).ok());
  const Tensor moved = std::get<Tensor>(*(*env)->Render());
  EXPECT_EQ(PixelAt(moved, 75, 215), road);
  EXPECT_EQ(PixelAt(moved, 75, 165), (std::array<uint8_t, 3>{40, 60, 90}));
  EXPECT_EQ(PixelAt(moved, 75, 185), (std::array<uint8_t, 3>{250, 200, 20}));

  // With the passenger aboard, B's cell shows only its stand colour.
  absl::StatusOr<Kwargs> kwargs = Kwargs::Parse("Taxi-v3", TaxiSpec().kwargs, {});
  ASSERT_TRUE(kwargs.ok());
  std::unique_ptr<Env> raw = *MakeTaxi(*kwargs, "rgb_array");
  auto& taxi = static_cast<TaxiEnv&>(*raw);
  ASSERT_TRUE(taxi.Reset(0, {}).ok());
  taxi.set_state(EncodeTaxiState({0, 2, kInTaxi, 2}));
  EXPECT_EQ(PixelAt(std::get<Tensor>(*taxi.Render()), 375, 285),
            (std::array<uint8_t, 3>{95, 95, 222}));
}

TEST(TaxiTest, ResetRejectsOptions) {
  std::unique_ptr<Env> env = *MakeRegistered();
  absl::StatusOr<ResetResult> r = env->Reset(0, {{"start_state", 3}});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find(
                "Taxi-v3: unknown reset option 'start_state'; Taxi-v3 takes no reset options"),
            std::string::npos)
      << r.status();
  // The refused Reset started no episode.
  EXPECT_EQ(env->Step(Tensor::Scalar(kSouth)).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

// Gymnasium's fickle passenger for env.reset(seed=s), s = 0..9, with the passenger aboard at R
// bound for G and one step East, computed with numpy 1.24:
//   rng = np.random.default_rng(s); rng.random()      # start state
//   fickle = rng.random() < 0.3; rng.random()         # fickle draw; the step's sample
//   dest = int(rng.choice([0, 2, 3])) if fickle else 1
TEST(TaxiTest, FicklePassengerMatchesGymnasium) {
  const std::vector<int> kGymnasiumDestinations = {0, 1, 2, 3, 1, 1, 1, 1, 1, 3};
  auto env = MakeEnv({{"fickle_passenger", true}});
  for (uint64_t seed = 0; seed < kGymnasiumDestinations.size(); ++seed) {
    ASSERT_TRUE(env->Reset(seed, {}).ok());
    env->set_state(EncodeTaxiState({0, 0, kInTaxi, 1}));
    StepResult r = StepOrDie(*env, kEast);
    EXPECT_EQ(DecodeTaxiState(Obs(r.observation)),
              (TaxiState{0, 1, kInTaxi, kGymnasiumDestinations[seed]}))
        << "seed " << seed;
    EXPECT_EQ(r.reward, -1.0);
    // Once per episode only.
    const int destination = DecodeTaxiState(Obs(r.observation)).destination;
    r = StepOrDie(*env, kSouth);
    EXPECT_EQ(DecodeTaxiState(Obs(r.observation)), (TaxiState{1, 1, kInTaxi, destination}));
  }
  // Not triggered by moves without the passenger, nor by a step that does not move the taxi.
  ASSERT_TRUE(env->Reset(0, {}).ok());  // Seed 0's passenger is fickle.
  env->set_state(EncodeTaxiState({0, 1, 0, 1}));
  EXPECT_EQ(DecodeTaxiState(Obs(StepOrDie(*env, kWest).observation)), (TaxiState{0, 0, 0, 1}));
  EXPECT_EQ(DecodeTaxiState(Obs(StepOrDie(*env, kPickup).observation)),
            (TaxiState{0, 0, kInTaxi, 1}));
  EXPECT_EQ(DecodeTaxiState(Obs(StepOrDie(*env, kNorth).observation)),
            (TaxiState{0, 0, kInTaxi, 1}));
  EXPECT_NE(DecodeTaxiState(Obs(StepOrDie(*env, kEast).observation)).destination, 1);
}

TEST(TaxiTest, SameSeedSameTrajectory) {
  for (const Struct& kwargs : {Struct{}, Struct{{"is_rainy", true}, {"fickle_passenger", true}}}) {
    auto a = MakeEnv(kwargs);
    auto b = MakeEnv(kwargs);
    for (uint64_t seed : {1u, 2u, 12345u}) {
      absl::StatusOr<ResetResult> ra = a->Reset(seed, {});
      absl::StatusOr<ResetResult> rb = b->Reset(seed, {});
      ASSERT_TRUE(ra.ok() && rb.ok());
      EXPECT_EQ(ra->observation, rb->observation);
      EXPECT_EQ(ra->info, rb->info);
      Rng actions(seed);
      for (int i = 0; i < 1000; ++i) {
        const int64_t action = actions.Integers(0, 6);
        const StepResult sa = StepOrDie(*a, action);
        const StepResult sb = StepOrDie(*b, action);
        ASSERT_EQ(sa.observation, sb.observation) << "step " << i;
        ASSERT_EQ(sa.reward, sb.reward);
        ASSERT_EQ(sa.terminated, sb.terminated);
        ASSERT_EQ(sa.info, sb.info);
        ASSERT_EQ(std::get<std::string>(*a->Render()), std::get<std::string>(*b->Render()));
        if (sa.terminated) {
          ASSERT_EQ(a->Reset(std::nullopt, {})->observation,
                    b->Reset(std::nullopt, {})->observation);
        }
      }
    }
  }
}

}  // namespace
}  // namespace gymrpc::envs
