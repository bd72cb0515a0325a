// Taxi-v3: Gymnasium's Taxi (gymnasium/envs/toy_text/taxi.py, 1.2), transition for transition.
//
// ## Description
// A taxi drives on a 5x5 grid with four coloured stands, R(ed) (0,0), G(reen) (0,4), Y(ellow)
// (4,0) and B(lue) (4,3). A passenger waits at one stand and wants to go to another; the taxi
// must drive to the passenger, pick them up, drive to the destination and drop them off, which
// ends the episode. From Dietterich, "Hierarchical Reinforcement Learning with the MAXQ Value
// Function Decomposition", JAIR 13 (2000). The map ('|' is a wall, ':' is open):
//
//     +---------+
//     |R: | : :G|
//     | : | : : |
//     | : : : : |
//     | | : | : |
//     |Y| : |B: |
//     +---------+
//
// ## Action space
// Discrete(6): 0 South, 1 North, 2 East, 3 West, 4 Pickup, 5 Dropoff.
//
// ## Observation space
// Discrete(500), an int64 scalar ((row * 5 + col) * 5 + passenger) * 4 + destination, where
// passenger is 0-3 (R, G, Y, B) or 4 (in the taxi) and destination is 0-3. 404 states occur in
// episodes: the 400 with the passenger away from their destination, and the 4 right after a
// successful drop-off.
//
// ## Rewards
// -1 per step, including moves into a wall or the edge (no-ops); +20 for dropping the passenger
// off at their destination; -10 for a pick-up where the passenger is not, or a drop-off with no
// passenger or away from every stand. Dropping the passenger at a stand that is not their
// destination costs the -1 and leaves them waiting there.
//
// ## Starting state
// Uniform over the 300 states with the taxi anywhere, the passenger at a stand and the
// destination another stand.
//
// ## Episode end
// Terminated by a successful drop-off; truncated after 200 steps (the registry's TimeLimit).
//
// ## Information
// reset() and step() return {"prob": the probability of the transition taken (1.0 on reset),
// "action_mask": six 0/1 numbers, 1 where the action changes the state (South unless in the
// bottom row, East unless a wall or the edge, Pickup at the waiting passenger, Dropoff with the
// passenger aboard at any stand)}.
//
// ## Arguments
// - is_rainy (bool, false): moves go the intended way with probability 0.8 and to each side
//   with 0.1. As in Gymnasium 1.2 (its issues #1509/#1510 report these): an East/West move into
//   a wall never slips; a North/South move into the edge still may; a sideways slip north or
//   south is refused when the cell it lands on has a wall on one side (East/West's first slip,
//   south, checks the landing cell's east side; the second, north, its west side). Every move
//   costs -1.
// - fickle_passenger (bool, false): at reset the passenger turns fickle with probability 0.3;
//   a fickle passenger, on the first step that moves the taxi with them aboard, picks one of
//   the other three destinations uniformly, once per episode. The change happens outside the
//   transition model, as in Gymnasium.
// Render modes, as Gymnasium's: "ansi", its text frame (taxi yellow, green with '_' when
// carrying, passenger blue and bold, destination magenta, then the last action); "rgb_array",
// its 550x350 picture (taxi_render.h).
//
// ## Version history
// - v3: map correction, cleaner description; action_mask in info (Gymnasium 0.25); is_rainy
//   and fickle_passenger (Gymnasium 1.2).
// - v2: the taxi never starts at the destination; reward threshold updated.
// - v1: (3,2) removed from the stands; pass_idx < 4 check.
// - v0: initial version.
#ifndef GYMRPC_ENVS_TOY_TEXT_TAXI_H_
#define GYMRPC_ENVS_TOY_TEXT_TAXI_H_

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "envs/env.h"
#include "envs/kwargs.h"
#include "envs/registry.h"

namespace gymrpc::envs {

EnvSpec TaxiSpec();
// `render_mode` is "", "ansi" or "rgb_array" (the registry has checked it).
absl::StatusOr<std::unique_ptr<Env>> MakeTaxi(const Kwargs& kwargs, const std::string& render_mode);

// Gymnasium's MAP. Cell (row, col) is at map[1 + row][2 * col + 1]; the characters at
// 2 * col and 2 * col + 2 are its west and east sides, ':' where the taxi may pass.
inline constexpr std::array<absl::string_view, 7> kTaxiMap = {
    "+---------+", "|R: | : :G|", "| : | : : |", "| : : : : |",
    "| | : | : |", "|Y| : |B: |", "+---------+",
};
// The (row, col) of the stands R, G, Y and B, in the passenger's and destination's numbering.
inline constexpr std::array<std::pair<int, int>, 4> kTaxiStands = {
    {{0, 0}, {0, 4}, {4, 0}, {4, 3}}};

// A decoded observation: taxi row and column (0-4), passenger (0-3 a stand, 4 in the taxi) and
// destination (0-3).
struct TaxiState {
  int row = 0;
  int col = 0;
  int passenger = 0;
  int destination = 0;

  friend bool operator==(const TaxiState&, const TaxiState&) = default;
};

int64_t EncodeTaxiState(const TaxiState& state);
TaxiState DecodeTaxiState(int64_t observation);

// Gymnasium's TaxiEnv.action_mask(state).
std::array<int, 6> TaxiActionMask(int64_t observation);

class TaxiEnv final : public EnvBase {
 public:
  // `rgb_array`: Render draws the picture rather than the text.
  TaxiEnv(bool is_rainy, bool fickle_passenger, bool rgb_array = false);

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override;
  const TransitionModel* transition_model() const override { return &model_; }

  // Gymnasium's `env.unwrapped.s`: read, or overwrite to put the taxi in any state (for tests
  // and planners). Requires 0 <= observation < 500.
  int64_t state() const { return state_; }
  void set_state(int64_t observation) { state_ = observation; }

 private:
  ResetResult StartEpisode(const Kwargs& options) override;

  Space observation_space_;
  Space action_space_;
  TransitionModel model_;
  std::vector<double> initial_distribution_;
  bool fickle_passenger_;
  bool fickle_step_ = false;  // Whether this episode's passenger will still change their mind.
  bool rgb_array_;
  int64_t state_ = 0;
  std::optional<int64_t> last_action_;
  // The direction the taxi faces in the picture: its last move (0-3), South after reset, as
  // Gymnasium's taxi_orientation.
  int facing_ = 0;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_TOY_TEXT_TAXI_H_
