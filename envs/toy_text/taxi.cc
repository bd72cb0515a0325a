#include "envs/toy_text/taxi.h"

#include <algorithm>
#include <array>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "envs/render/ansi.h"
#include "envs/toy_text/categorical_sample.h"
#include "envs/toy_text/taxi_render.h"

namespace gymrpc::envs {
namespace {

constexpr int kNumStates = 500;
constexpr int kNumActions = 6;
constexpr int kMaxRow = 4;
constexpr int kMaxCol = 4;
constexpr int kInTaxi = 4;
constexpr int kPickup = 4;
constexpr int kSouth = 0;
constexpr double kFickleProbability = 0.3;

constexpr std::array<absl::string_view, kNumActions> kActionNames = {"South", "North",  "East",
                                                                     "West",  "Pickup", "Dropoff"};

// Gymnasium's rainy `moves`: per direction, the intended (row, col) step, then the two slips in
// Gymnasium's order (the order decides which outcome a given uniform draw selects).
constexpr std::array<std::array<std::pair<int, int>, 3>, 4> kRainyMoves = {{
    {{{1, 0}, {0, -1}, {0, 1}}},   // South.
    {{{-1, 0}, {0, -1}, {0, 1}}},  // North.
    {{{0, 1}, {1, 0}, {-1, 0}}},   // East.
    {{{0, -1}, {1, 0}, {-1, 0}}},  // West.
}};

bool IsOpen(int map_row, int map_col) { return kTaxiMap[map_row][map_col] == ':'; }
bool CanGoEast(int row, int col) { return IsOpen(1 + row, 2 * col + 2); }
bool CanGoWest(int row, int col) { return IsOpen(1 + row, 2 * col); }

// The stand (0-3) at the cell, or -1.
int StandAt(int row, int col) {
  for (int i = 0; i < 4; ++i) {
    if (kTaxiStands[i] == std::pair{row, col}) return i;
  }
  return -1;
}

int64_t Encode(int row, int col, int passenger, int destination) {
  return EncodeTaxiState({row, col, passenger, destination});
}

// Pickup and Dropoff, as Gymnasium's _pickup and _dropoff (the same with and without rain).
Transition PickupOrDropoff(const TaxiState& s, int action) {
  int passenger = s.passenger;
  double reward = -1.0;
  bool terminated = false;
  const int stand = StandAt(s.row, s.col);
  if (action == kPickup) {
    if (passenger < kInTaxi && stand == passenger) {
      passenger = kInTaxi;
    } else {
      reward = -10.0;
    }
  } else if (passenger == kInTaxi && stand == s.destination) {
    passenger = s.destination;
    terminated = true;
    reward = 20.0;
  } else if (passenger == kInTaxi && stand >= 0) {
    passenger = stand;  // Left at the wrong stand: it costs the step, and they wait there.
  } else {
    reward = -10.0;
  }
  return {1.0, Encode(s.row, s.col, passenger, s.destination), reward, terminated};
}

std::vector<Transition> DryOutcomes(const TaxiState& s, int action) {
  if (action >= kPickup) return {PickupOrDropoff(s, action)};
  int row = s.row;
  int col = s.col;
  if (action == 0) row = std::min(row + 1, kMaxRow);
  if (action == 1) row = std::max(row - 1, 0);
  if (action == 2 && CanGoEast(s.row, s.col)) col = std::min(col + 1, kMaxCol);
  if (action == 3 && CanGoWest(s.row, s.col)) col = std::max(col - 1, 0);
  return {{1.0, Encode(row, col, s.passenger, s.destination), -1.0, false}};
}

// Gymnasium's _calc_new_position: the clamped step, kept only if the landing cell's side at
// `offset` (0 west, 2 east) is open. Right for sideways slips of North/South; for the vertical
// slips of East/West it checks an unrelated wall, which Gymnasium does too.
std::pair<int, int> Slip(int row, int col, std::pair<int, int> step, int offset) {
  const int new_row = std::clamp(row + step.first, 0, kMaxRow);
  const int new_col = std::clamp(col + step.second, 0, kMaxCol);
  if (IsOpen(1 + new_row, 2 * new_col + offset)) return {new_row, new_col};
  return {row, col};
}

// Gymnasium's _build_rainy_transitions: three outcomes per move, even when they coincide.
std::vector<Transition> RainyOutcomes(const TaxiState& s, int action) {
  if (action >= kPickup) return DryOutcomes(s, action);
  std::pair<int, int> intended = {s.row, s.col};
  std::pair<int, int> first_slip = intended;
  std::pair<int, int> second_slip = intended;
  // North and South always try, into the edge too; East and West only when no wall is ahead.
  if (action <= 1 || (action == 2 && CanGoEast(s.row, s.col)) ||
      (action == 3 && CanGoWest(s.row, s.col))) {
    const auto& moves = kRainyMoves[action];
    intended = {std::clamp(s.row + moves[0].first, 0, kMaxRow),
                std::clamp(s.col + moves[0].second, 0, kMaxCol)};
    first_slip = Slip(s.row, s.col, moves[1], 2);
    second_slip = Slip(s.row, s.col, moves[2], 0);
  }
  auto to = [&](std::pair<int, int> cell, double p) {
    return Transition{p, Encode(cell.first, cell.second, s.passenger, s.destination), -1.0, false};
  };
  return {to(intended, 0.8), to(first_slip, 0.1), to(second_slip, 0.1)};
}

Struct Info(double prob, int64_t observation) {
  List mask;
  for (int bit : TaxiActionMask(observation)) mask.emplace_back(bit);
  return {{"prob", Value(prob)}, {"action_mask", Value(std::move(mask))}};
}

}  // namespace

int64_t EncodeTaxiState(const TaxiState& s) {
  return ((s.row * 5 + s.col) * 5 + s.passenger) * 4 + s.destination;
}

TaxiState DecodeTaxiState(int64_t observation) {
  const int i = static_cast<int>(observation);
  return {i / 100, i / 20 % 5, i / 4 % 5, i % 4};
}

std::array<int, 6> TaxiActionMask(int64_t observation) {
  const TaxiState s = DecodeTaxiState(observation);
  const int stand = StandAt(s.row, s.col);
  return {s.row<kMaxRow, s.row> 0, s.col < kMaxCol && CanGoEast(s.row, s.col),
          s.col > 0 && CanGoWest(s.row, s.col), s.passenger < kInTaxi && stand == s.passenger,
          s.passenger == kInTaxi && stand >= 0};
}

TaxiEnv::TaxiEnv(bool is_rainy, bool fickle_passenger, bool rgb_array)
    : observation_space_(Space::Discrete(kNumStates)),
      action_space_(Space::Discrete(kNumActions)),
      model_(kNumStates, kNumActions),
      initial_distribution_(kNumStates, 0.0),
      fickle_passenger_(fickle_passenger),
      rgb_array_(rgb_array) {
  double total = 0.0;
  for (int64_t state = 0; state < kNumStates; ++state) {
    const TaxiState s = DecodeTaxiState(state);
    if (s.passenger < kInTaxi && s.passenger != s.destination) {
      initial_distribution_[state] = 1.0;
      total += 1.0;
    }
    for (int action = 0; action < kNumActions; ++action) {
      model_.mutable_outcomes(state, action) =
          is_rainy ? RainyOutcomes(s, action) : DryOutcomes(s, action);
    }
  }
  // Normalised as numpy does (count / sum), so the cumulative sums match Gymnasium's bit for bit.
  for (double& p : initial_distribution_) p /= total;
}

ResetResult TaxiEnv::StartEpisode(const Kwargs&) {
  state_ = static_cast<int64_t>(CategoricalSample(initial_distribution_, rng()));
  last_action_.reset();
  facing_ = kSouth;
  // Drawn only when fickle, as Gymnasium's `fickle_passenger and random() < 0.3` short-circuits.
  fickle_step_ = fickle_passenger_ && rng().Uniform() < kFickleProbability;
  return ResetResult{Tensor::Scalar(state_), Info(1.0, state_)};
}

absl::StatusOr<StepResult> TaxiEnv::Step(const Tensor& action_tensor) {
  const int64_t action = action_tensor.AsInt64(0);
  const std::vector<Transition>& outcomes = model_.outcomes(state_, action);
  const Transition& taken = outcomes[CategoricalSample(outcomes, rng())];
  last_action_ = action;
  if (action < kPickup) facing_ = static_cast<int>(action);

  int64_t next = taken.next_state;
  const TaxiState before = DecodeTaxiState(state_);
  TaxiState after = DecodeTaxiState(next);
  if (fickle_passenger_ && fickle_step_ && before.passenger == kInTaxi &&
      (after.row != before.row || after.col != before.col)) {
    fickle_step_ = false;
    std::vector<int> others;
    for (int d = 0; d < 4; ++d) {
      if (d != before.destination) others.push_back(d);
    }
    // numpy's Generator.choice over three items draws integers(0, 3).
    after.destination = others[static_cast<size_t>(rng().Integers(0, 3))];
    next = EncodeTaxiState(after);
  }
  state_ = next;
  return StepResult{Tensor::Scalar(state_), taken.reward, taken.terminated, false,
                    Info(taken.probability, state_)};
}

absl::StatusOr<RenderFrame> TaxiEnv::Render() {
  if (rgb_array_) return RenderFrame(RenderTaxiFrame(DecodeTaxiState(state_), facing_));
  std::vector<std::vector<std::string>> out;
  for (absl::string_view line : kTaxiMap) {
    std::vector<std::string>& row = out.emplace_back();
    for (char c : line) row.emplace_back(1, c);
  }
  const TaxiState s = DecodeTaxiState(state_);
  std::string& taxi = out[1 + s.row][2 * s.col + 1];
  // Applied in Gymnasium's order, so cells that coincide nest their escape codes as it does.
  if (s.passenger < kInTaxi) {
    taxi = Colorize(taxi, AnsiColor::kYellow, /*bold=*/false, /*highlight=*/true);
    const auto [pi, pj] = kTaxiStands[s.passenger];
    std::string& cell = out[1 + pi][2 * pj + 1];
    cell = Colorize(cell, AnsiColor::kBlue, /*bold=*/true);
  } else {
    taxi = Colorize(taxi == " " ? "_" : taxi, AnsiColor::kGreen, /*bold=*/false,
                    /*highlight=*/true);
  }
  const auto [di, dj] = kTaxiStands[s.destination];
  std::string& destination = out[1 + di][2 * dj + 1];
  destination = Colorize(destination, AnsiColor::kMagenta);

  std::string text;
  for (const std::vector<std::string>& row : out)
    absl::StrAppend(&text, absl::StrJoin(row, ""), "\n");
  if (last_action_.has_value()) {
    absl::StrAppend(&text, "  (", kActionNames[static_cast<size_t>(*last_action_)], ")\n");
  } else {
    text += "\n";
  }
  return RenderFrame(std::move(text));
}

EnvSpec TaxiSpec() {
  return EnvSpec{
      .id = "Taxi-v3",
      .description =
          "Gymnasium's Taxi: on a 5x5 grid with walls and four coloured stands, drive to the "
          "waiting passenger, pick them up, drive to their destination stand and drop them off. "
          "Discrete(500) observations encode taxi row and column, passenger location and "
          "destination; Discrete(6) actions move South/North/East/West or Pickup/Dropoff. "
          "Rewards: -1 per step, +20 for the delivery (which ends the episode), -10 for an "
          "illegal pickup or drop-off. Optionally rainy (slippery moves) and with a fickle "
          "passenger, as in Dietterich (2000).",
      .max_episode_steps = 200,
      .reward_threshold = 8.0,
      .render_modes = {"ansi", "rgb_array"},
      .render_fps = 4.0,  // Gymnasium's Taxi-v3.
      .kwargs =
          {
              {.name = "is_rainy",
               .type = KwargType::kBool,
               .default_value = Value(false),
               .description = "moves go the intended way with probability 0.8 and to each side "
                              "with 0.1 (Gymnasium 1.2's rules)"},
              {.name = "fickle_passenger",
               .type = KwargType::kBool,
               .default_value = Value(false),
               .description = "with probability 0.3 the passenger changes destination once, on "
                              "the first move after being picked up"},
          },
  };
}

absl::StatusOr<std::unique_ptr<Env>> MakeTaxi(const Kwargs& kwargs,
                                              const std::string& render_mode) {
  return std::make_unique<TaxiEnv>(kwargs.GetBool("is_rainy"), kwargs.GetBool("fickle_passenger"),
                                   render_mode == "rgb_array");
}

}  // namespace gymrpc::envs
