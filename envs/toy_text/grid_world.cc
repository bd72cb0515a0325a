#include "envs/toy_text/grid_world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "common/status_macros.h"
#include "envs/render/ansi.h"
#include "envs/toy_text/categorical_sample.h"

namespace gymrpc::envs {
namespace {

constexpr char kEnvId[] = "GridWorld-v0";
constexpr int kNumActions = 4;
constexpr size_t kMaxSide = 100;
constexpr double kSlipTolerance = 1e-9;
constexpr const char* kActionNames[kNumActions] = {"Left", "Down", "Right", "Up"};
// Row and column steps of Left, Down, Right, Up.
constexpr int kRowStep[kNumActions] = {0, 1, 0, -1};
constexpr int kColStep[kNumActions] = {-1, 0, 1, 0};

struct Preset {
  const char* name;
  std::vector<std::string> map;
  double step_reward;
  double goal_reward;
  double pit_reward;
  double power_reward;
};

// Keep in step with the tables in grid_world.h.
const std::vector<Preset>& Presets() {
  static const auto* presets = new std::vector<Preset>{
      {"3x4", {"...G", ".#.P", "S..."}, 0.0, 1.0, -1.0, 0.0},
      {"3x4-pit10", {"...G", ".#.P", "S..."}, 0.0, 1.0, -10.0, 0.0},
      {"4x4", {"S...", "....", "....", "...G"}, -1.0, 10.0, -10.0, 0.0},
      {"robot", {"S.P..", ".B..P", ".P.B.", "...P.", "P...G"}, -1.0, 100.0, -100.0, 1.0},
  };
  return *presets;
}

const Preset& FindPreset(const std::string& name) {
  for (const Preset& preset : Presets()) {
    if (preset.name == name) return preset;
  }
  return Presets().front();  // Unreachable: Kwargs::Parse checked the choice.
}

bool IsTerminalCell(char c) { return c == 'G' || c == 'P'; }

absl::Status MapError(absl::string_view problem) {
  return absl::InvalidArgumentError(absl::StrCat(kEnvId, ": kwarg 'map' ", problem));
}

// Checks the shape and characters of `map` and returns the start cell (row, col).
absl::StatusOr<std::pair<int, int>> ValidateMap(const std::vector<std::string>& map) {
  if (map.empty() || map.front().empty()) {
    return MapError("must have at least one row of at least one cell");
  }
  if (map.size() > kMaxSide || map.front().size() > kMaxSide) {
    return MapError(absl::StrCat("may have at most ", kMaxSide, " rows of at most ", kMaxSide,
                                 " cells, got ", map.size(), " rows of ", map.front().size()));
  }
  std::optional<std::pair<int, int>> start;
  for (size_t r = 0; r < map.size(); ++r) {
    if (map[r].size() != map.front().size()) {
      return MapError(absl::StrCat("has ragged rows: row 0 has ", map.front().size(),
                                   " cells but row ", r, " has ", map[r].size()));
    }
    for (size_t c = 0; c < map[r].size(); ++c) {
      const char cell = map[r][c];
      if (std::string("SGPB#.").find(cell) == std::string::npos) {
        return MapError(absl::StrCat("has an unknown character '",
                                     absl::CHexEscape(std::string(1, cell)), "' at row ", r,
                                     " col ", c,
                                     "; allowed: S start, G goal, P pit, B power, # wall, "
                                     ". empty"));
      }
      if (cell != 'S') continue;
      if (start) {
        return MapError(absl::StrCat("has more than one start 'S': at row ", start->first, " col ",
                                     start->second, " and at row ", r, " col ", c));
      }
      start = {static_cast<int>(r), static_cast<int>(c)};
    }
  }
  if (!start) return MapError("has no start cell 'S'");
  return *start;
}

// Whether some G or P cell can be reached from `start` through non-wall cells. Every slip
// outcome is a move in some direction, so this is reachability under any slip.
bool TerminalReachable(const std::vector<std::string>& map, std::pair<int, int> start) {
  const int rows = static_cast<int>(map.size());
  const int cols = static_cast<int>(map.front().size());
  std::vector<bool> seen(static_cast<size_t>(rows * cols), false);
  std::queue<std::pair<int, int>> frontier;
  frontier.push(start);
  seen[static_cast<size_t>(start.first * cols + start.second)] = true;
  while (!frontier.empty()) {
    const auto [r, c] = frontier.front();
    frontier.pop();
    if (IsTerminalCell(map[r][c])) return true;
    for (int a = 0; a < kNumActions; ++a) {
      const int nr = r + kRowStep[a];
      const int nc = c + kColStep[a];
      if (nr < 0 || nr >= rows || nc < 0 || nc >= cols || map[nr][nc] == '#') continue;
      const size_t index = static_cast<size_t>(nr * cols + nc);
      if (seen[index]) continue;
      seen[index] = true;
      frontier.push({nr, nc});
    }
  }
  return false;
}

struct Config {
  std::vector<std::string> map;
  int start_row = 0;
  int start_col = 0;
  double step_reward = 0.0;
  double goal_reward = 0.0;
  double pit_reward = 0.0;
  double power_reward = 0.0;
  std::array<double, kNumActions> slip = {1.0, 0.0, 0.0, 0.0};
};

absl::StatusOr<Config> ConfigFromKwargs(const Kwargs& kwargs) {
  const Preset& preset = FindPreset(kwargs.GetString("preset"));
  Config config;
  config.map = kwargs.WasGiven("map") ? kwargs.GetStringList("map") : preset.map;
  ASSIGN_OR_RETURN(const auto start, ValidateMap(config.map));
  if (!TerminalReachable(config.map, start)) {
    return MapError("has no goal 'G' or pit 'P' cell reachable from the start 'S'");
  }
  config.start_row = start.first;
  config.start_col = start.second;
  // Reward kwargs default to null, meaning "the preset's".
  auto reward = [&](const char* name, double preset_value) {
    return kwargs.WasGiven(name) ? kwargs.GetDouble(name) : preset_value;
  };
  config.step_reward = reward("step_reward", preset.step_reward);
  config.goal_reward = reward("goal_reward", preset.goal_reward);
  config.pit_reward = reward("pit_reward", preset.pit_reward);
  config.power_reward = reward("power_reward", preset.power_reward);

  const std::vector<double> slip = kwargs.GetDoubleList("slip");
  if (slip.size() != kNumActions) {
    return absl::InvalidArgumentError(
        absl::StrCat(kEnvId, ": kwarg 'slip' must have 4 values [forward, left, right, back], got ",
                     slip.size()));
  }
  double sum = 0.0;
  for (double p : slip) sum += p;  // Each p >= 0: KwargSpec::min.
  if (std::abs(sum - 1.0) > kSlipTolerance) {
    return absl::InvalidArgumentError(absl::StrCat(kEnvId, ": kwarg 'slip' must sum to 1, got [",
                                                   absl::StrJoin(slip, ", "), "] (sum ", sum, ")"));
  }
  for (int i = 0; i < kNumActions; ++i) config.slip[i] = slip[i];
  return config;
}

class GridWorld final : public EnvBase {
 public:
  explicit GridWorld(Config config)
      : config_(std::move(config)),
        rows_(static_cast<int>(config_.map.size())),
        cols_(static_cast<int>(config_.map.front().size())),
        observation_space_(Space::Discrete(int64_t{rows_} * cols_)),
        action_space_(Space::Discrete(kNumActions)),
        model_(BuildModel()),
        state_(StartState()) {}

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  const TransitionModel* transition_model() const override { return &model_; }

  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    const int64_t a = action.AsInt64(0);
    const std::vector<Transition>& outcomes = model_.outcomes(state_, a);
    const Transition& t = outcomes[CategoricalSample(outcomes, rng())];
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

  TransitionModel BuildModel() const {
    TransitionModel model(int64_t{rows_} * cols_, kNumActions);
    for (int64_t s = 0; s < model.num_states(); ++s) {
      const char cell = Cell(s);
      for (int a = 0; a < kNumActions; ++a) {
        std::vector<Transition>& outcomes = model.mutable_outcomes(s, a);
        if (IsTerminalCell(cell) || cell == '#') {
          outcomes.push_back({1.0, s, 0.0, IsTerminalCell(cell)});
          continue;
        }
        // Directions of forward, left turn, right turn and back, in the order of `slip`.
        const int directions[kNumActions] = {a, (a + 1) % 4, (a + 3) % 4, (a + 2) % 4};
        for (int k = 0; k < kNumActions; ++k) {
          if (config_.slip[k] == 0.0) continue;
          const int64_t next = Move(s, directions[k]);
          auto same = std::find_if(outcomes.begin(), outcomes.end(),
                                   [&](const Transition& t) { return t.next_state == next; });
          // The reward and termination depend only on (s, next), so outcomes merge cleanly.
          if (same != outcomes.end()) {
            same->probability += config_.slip[k];
          } else {
            outcomes.push_back(
                {config_.slip[k], next, Reward(s, next), IsTerminalCell(Cell(next))});
          }
        }
      }
    }
    return model;
  }

  Config config_;
  int rows_;
  int cols_;
  Space observation_space_;
  Space action_space_;
  TransitionModel model_;
  int64_t state_;
  std::optional<int> last_action_;
};

}  // namespace

EnvSpec GridWorldSpec() {
  std::vector<std::string> preset_names;
  for (const Preset& preset : Presets()) preset_names.emplace_back(preset.name);
  return EnvSpec{
      .id = std::string(kEnvId),
      .description =
          "A configurable grid world (start S, goal G, pits P, power B, walls #) with optional "
          "slip; presets for the classic 3x4 world, a 4x4 world and a robot among mines.",
      .max_episode_steps = 100,
      .reward_threshold = std::nullopt,
      .render_modes = {"ansi"},
      .kwargs =
          {
              {.name = "preset",
               .type = KwargType::kString,
               .default_value = "3x4",
               .description = "The world whose map and rewards are the defaults: 3x4 (goal +1, "
                              "pit -1), 3x4-pit10 (pit -10), 4x4 (goal +10, -1 a step) or robot "
                              "(5x5, mines -100, power +1, goal +100, -1 a step).",
               .choices = preset_names},
              {.name = "map",
               .type = KwargType::kStringList,
               .default_value = Value(),
               .description = "Rows of cells, top first: S start, G goal, P pit, B power, # "
                              "wall, . empty. Default (null): the preset's map."},
              {.name = "step_reward",
               .type = KwargType::kDouble,
               .default_value = Value(),
               .description = "Living penalty: reward for ending a move on an empty or start "
                              "cell, or for bumping into a wall or the border. Default (null): "
                              "the preset's (0 for 3x4, -1 for 4x4 and robot)."},
              {.name = "goal_reward",
               .type = KwargType::kDouble,
               .default_value = Value(),
               .description = "Reward for entering G. Default (null): the preset's (1, 1, 10, "
                              "100)."},
              {.name = "pit_reward",
               .type = KwargType::kDouble,
               .default_value = Value(),
               .description = "Reward for entering P. Default (null): the preset's (-1, -10, "
                              "-10, -100)."},
              {.name = "power_reward",
               .type = KwargType::kDouble,
               .default_value = Value(),
               .description = "Reward for entering B from another cell; power is never used up. "
                              "Default (null): the preset's (0, 0, 0, 1)."},
              {.name = "slip",
               .type = KwargType::kDoubleList,
               .default_value = List{1.0, 0.0, 0.0, 0.0},
               .description = "Probabilities of moving forward, to the left, to the right and "
                              "backwards of the intended direction; 4 values summing to 1, e.g. "
                              "[0.8, 0.1, 0.1, 0].",
               .min = 0.0,
               .max = 1.0},
          },
  };
}

absl::StatusOr<std::unique_ptr<Env>> MakeGridWorld(const Kwargs& kwargs) {
  ASSIGN_OR_RETURN(Config config, ConfigFromKwargs(kwargs));
  return std::make_unique<GridWorld>(std::move(config));
}

}  // namespace gymrpc::envs
