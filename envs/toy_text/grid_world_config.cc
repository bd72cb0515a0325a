#include "envs/toy_text/grid_world_config.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <queue>
#include <string>
#include <utility>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "common/gym_types.h"
#include "common/status_macros.h"

namespace gymrpc::envs {
namespace {

constexpr char kEnvId[] = "GridWorld-v0";
constexpr int64_t kMaxSide = 100;
constexpr double kSlipTolerance = 1e-9;
// The four neighbours of a cell, as (row, col) steps.
constexpr std::array<std::pair<int, int>, 4> kNeighbours = {{{0, -1}, {1, 0}, {0, 1}, {-1, 0}}};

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

absl::Status MapError(absl::string_view problem) {
  return absl::InvalidArgumentError(absl::StrCat(kEnvId, ": kwarg 'map' ", problem));
}

// Checks the shape and characters of `map` and returns the start cell (row, col).
absl::StatusOr<std::pair<int, int>> ValidateMap(const std::vector<std::string>& map) {
  if (map.empty() || map.front().empty()) {
    return MapError("must have at least one row of at least one cell");
  }
  if (map.size() > size_t{kMaxSide} || map.front().size() > size_t{kMaxSide}) {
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
    if (IsGridWorldTerminalCell(map[r][c])) return true;
    for (const auto& [row_step, col_step] : kNeighbours) {
      const int nr = r + row_step;
      const int nc = c + col_step;
      if (nr < 0 || nr >= rows || nc < 0 || nc >= cols || map[nr][nc] == '#') continue;
      const size_t index = static_cast<size_t>(nr * cols + nc);
      if (seen[index]) continue;
      seen[index] = true;
      frontier.push({nr, nc});
    }
  }
  return false;
}

}  // namespace

std::vector<KwargSpec> GridWorldKwargs() {
  std::vector<std::string> preset_names;
  for (const Preset& preset : Presets()) preset_names.emplace_back(preset.name);
  return {
      {.name = "preset",
       .type = KwargType::kString,
       .default_value = "3x4",
       .description = "The world whose map and rewards are the defaults: 3x4 (goal +1, pit -1), "
                      "3x4-pit10 (pit -10), 4x4 (goal +10, -1 a step) or robot (5x5, mines -100, "
                      "power +1, goal +100, -1 a step).",
       .choices = preset_names},
      {.name = "map",
       .type = KwargType::kStringList,
       .default_value = Value(),
       .description = "Rows of cells, top first: S start, G goal, P pit, B power, # wall, . "
                      "empty; at most 100 rows of at most 100 cells. Default (null): the "
                      "preset's map.",
       .max_items = kMaxSide,
       .max_string_bytes = kMaxSide},
      {.name = "step_reward",
       .type = KwargType::kDouble,
       .default_value = Value(),
       .description = "Living penalty: reward for ending a move on an empty or start cell, or for "
                      "bumping into a wall or the border. Default (null): the preset's (0 for "
                      "3x4, -1 for 4x4 and robot)."},
      {.name = "goal_reward",
       .type = KwargType::kDouble,
       .default_value = Value(),
       .description = "Reward for entering G. Default (null): the preset's (1, 1, 10, 100)."},
      {.name = "pit_reward",
       .type = KwargType::kDouble,
       .default_value = Value(),
       .description = "Reward for entering P. Default (null): the preset's (-1, -10, -10, -100)."},
      {.name = "power_reward",
       .type = KwargType::kDouble,
       .default_value = Value(),
       .description = "Reward for entering B from another cell; power is never used up. Default "
                      "(null): the preset's (0, 0, 0, 1)."},
      {.name = "slip",
       .type = KwargType::kDoubleList,
       .default_value = List{1.0, 0.0, 0.0, 0.0},
       .description = "Probabilities of moving forward, to the left, to the right and backwards "
                      "of the intended direction; 4 values summing to 1, e.g. [0.8, 0.1, 0.1, 0].",
       .min = 0.0,
       .max = 1.0,
       .max_items = kGridWorldActions},
  };
}

absl::StatusOr<GridWorldConfig> GridWorldConfigFromKwargs(const Kwargs& kwargs) {
  const Preset& preset = FindPreset(kwargs.GetString("preset"));
  GridWorldConfig config;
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
  if (slip.size() != kGridWorldActions) {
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
  for (size_t i = 0; i < slip.size(); ++i) config.slip[i] = slip[i];
  return config;
}

int64_t GridWorldHeldBytes(const Struct& kwargs) {
  // What the environment object, its spaces and its wrappers take besides the map and model.
  constexpr int64_t kFixedBytes = 1024;
  // A std::string (longer rows spill to the heap), a std::vector of outcomes, a Transition,
  // and what malloc adds to each allocation.
  constexpr int64_t kStringBytes = sizeof(std::string);
  constexpr int64_t kVectorBytes = sizeof(std::vector<Transition>);
  constexpr int64_t kTransitionBytes = sizeof(Transition);
  constexpr int64_t kAllocationBytes = 16;
  int64_t rows = 0;
  int64_t cols = 0;
  const Value& map = kwargs.at("map");
  if (map.is_list()) {
    for (const Value& row : map.list_value()) {
      cols = std::max(cols, static_cast<int64_t>(row.string_value().size()));
    }
    rows = static_cast<int64_t>(map.list_value().size());
  } else {
    const std::vector<std::string>& preset = FindPreset(kwargs.at("preset").string_value()).map;
    rows = static_cast<int64_t>(preset.size());
    cols = static_cast<int64_t>(preset.front().size());
  }
  // Each (state, action) has at most one outcome per nonzero slip probability, in a vector
  // grown by doubling.
  int64_t outcomes = 0;
  for (const Value& p : kwargs.at("slip").list_value()) outcomes += p.number_value() != 0.0;
  int64_t capacity = 1;
  while (capacity < outcomes) capacity *= 2;
  const int64_t row_bytes = kStringBytes + (cols > 15 ? cols + 1 + kAllocationBytes : 0);
  const int64_t model_bytes = rows * cols * kGridWorldActions *
                              (kVectorBytes + capacity * kTransitionBytes + kAllocationBytes);
  return kFixedBytes + rows * row_bytes + model_bytes;
}

}  // namespace gymrpc::envs
