#include "envs/toy_text/grid_world.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "envs/render/ansi.h"
#include "envs/toy_text/categorical_sample.h"
#include "envs/toy_text/grid_world_config.h"

namespace gymrpc::envs {
namespace {

constexpr char kEnvId[] = "GridWorld-v0";
constexpr int kNumActions = kGridWorldActions;
constexpr const char* kActionNames[kNumActions] = {"Left", "Down", "Right", "Up"};
// Row and column steps of Left, Down, Right, Up.
constexpr int kRowStep[kNumActions] = {0, 1, 0, -1};
constexpr int kColStep[kNumActions] = {-1, 0, 1, 0};

class GridWorld final : public EnvBase {
 public:
  explicit GridWorld(GridWorldConfig config)
      : config_(std::move(config)),
        rows_(static_cast<int>(config_.map.size())),
        cols_(static_cast<int>(config_.map.front().size())),
        observation_space_(Space::Discrete(int64_t{rows_} * cols_)),
        action_space_(Space::Discrete(kNumActions)),
        state_(StartState()) {}

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  // Built at the first call: a 100x100 map with four-way slip has a model of 6.6 MB that takes
  // 44 ms to build, which most clients never ask for.
  const TransitionModel* transition_model() const override {
    if (!model_) model_ = BuildModel();
    return &*model_;
  }
  bool has_transition_model() const override { return true; }

  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    const int64_t a = action.AsInt64(0);
    // The model's outcomes of (state, a), whether or not the model was built.
    step_outcomes_.clear();
    AddOutcomes(state_, static_cast<int>(a), step_outcomes_);
    const Transition& t = step_outcomes_[CategoricalSample(step_outcomes_, rng())];
    state_ = t.next_state;
    last_action_ = static_cast<int>(a);
    return StepResult{Tensor::Scalar(t.next_state), t.reward, t.terminated, false,
                      Struct{{"prob", t.probability}}};
  }

  absl::StatusOr<RenderFrame> Render() override {
    std::string out;
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        const std::string cell(1, config_.map[r][c]);
        out += int64_t{r} * cols_ + c == state_
                   ? Colorize(cell, AnsiColor::kRed, /*bold=*/false, /*highlight=*/true)
                   : cell;
      }
      out += '\n';
    }
    absl::StrAppend(&out,
                    last_action_ ? absl::StrCat("  (", kActionNames[*last_action_], ")\n") : "\n");
    return RenderFrame(std::move(out));
  }

 private:
  ResetResult StartEpisode(const Kwargs&) override {
    state_ = StartState();
    last_action_.reset();
    return ResetResult{Tensor::Scalar(state_), Struct{{"prob", 1.0}}};
  }

  int64_t StartState() const { return int64_t{config_.start_row} * cols_ + config_.start_col; }

  char Cell(int64_t state) const { return config_.map[state / cols_][state % cols_]; }

  // Where a move in `direction` from `state` ends: the neighbour, or `state` itself when the
  // neighbour is a wall or off the grid.
  int64_t Move(int64_t state, int direction) const {
    const int r = static_cast<int>(state / cols_) + kRowStep[direction];
    const int c = static_cast<int>(state % cols_) + kColStep[direction];
    if (r < 0 || r >= rows_ || c < 0 || c >= cols_ || config_.map[r][c] == '#') return state;
    return int64_t{r} * cols_ + c;
  }

  // The reward of a move from `from` that ends on `to`: paid for entering a cell, so staying
  // put (a bump) is just a step.
  double Reward(int64_t from, int64_t to) const {
    if (to == from) return config_.step_reward;
    switch (Cell(to)) {
      case 'G':
        return config_.goal_reward;
      case 'P':
        return config_.pit_reward;
      case 'B':
        return config_.power_reward;
      default:
        return config_.step_reward;
    }
  }

  // Appends the outcomes of taking `action` in `state` to `outcomes`, merged by next state in
  // the order of `slip`'s first mention of each.
  void AddOutcomes(int64_t state, int action, std::vector<Transition>& outcomes) const {
    const char cell = Cell(state);
    if (IsGridWorldTerminalCell(cell) || cell == '#') {
      outcomes.push_back({1.0, state, 0.0, IsGridWorldTerminalCell(cell)});
      return;
    }
    // Directions of forward, left turn, right turn and back, in the order of `slip`.
    const int directions[kNumActions] = {action, (action + 1) % 4, (action + 3) % 4,
                                         (action + 2) % 4};
    for (int k = 0; k < kNumActions; ++k) {
      if (config_.slip[k] == 0.0) continue;
      const int64_t next = Move(state, directions[k]);
      auto same = std::find_if(outcomes.begin(), outcomes.end(),
                               [&](const Transition& t) { return t.next_state == next; });
      // The reward and termination depend only on (state, next), so outcomes merge cleanly.
      if (same != outcomes.end()) {
        same->probability += config_.slip[k];
      } else {
        outcomes.push_back(
            {config_.slip[k], next, Reward(state, next), IsGridWorldTerminalCell(Cell(next))});
      }
    }
  }

  TransitionModel BuildModel() const {
    TransitionModel model(int64_t{rows_} * cols_, kNumActions);
    for (int64_t s = 0; s < model.num_states(); ++s) {
      for (int a = 0; a < kNumActions; ++a) AddOutcomes(s, a, model.mutable_outcomes(s, a));
    }
    return model;
  }

  GridWorldConfig config_;
  int rows_;
  int cols_;
  Space observation_space_;
  Space action_space_;
  mutable std::optional<TransitionModel> model_;
  std::vector<Transition> step_outcomes_;  // Step's, kept to allocate once
  int64_t state_;
  std::optional<int> last_action_;
};

}  // namespace

EnvSpec GridWorldSpec() {
  return EnvSpec{
      .id = std::string(kEnvId),
      .description =
          "A configurable grid world (start S, goal G, pits P, power B, walls #) with optional "
          "slip; presets for the classic 3x4 world, a 4x4 world and a robot among mines.",
      .max_episode_steps = 100,
      .reward_threshold = std::nullopt,
      .render_modes = {"ansi"},
      .render_fps = 4.0,  // Gymnasium's FrozenLake.
      .kwargs = GridWorldKwargs(),
      .held_bytes = GridWorldHeldBytes,
  };
}

absl::StatusOr<std::unique_ptr<Env>> MakeGridWorld(const Kwargs& kwargs) {
  ASSIGN_OR_RETURN(GridWorldConfig config, GridWorldConfigFromKwargs(kwargs));
  return std::make_unique<GridWorld>(std::move(config));
}

}  // namespace gymrpc::envs
