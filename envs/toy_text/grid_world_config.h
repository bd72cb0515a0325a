// The keyword arguments of GridWorld-v0 (declared with type, default and meaning; the presets
// give the defaults) and their translation into a validated GridWorldConfig: a rectangular map of
// known characters with one start and a reachable goal or pit, and slip probabilities that sum
// to 1.
#ifndef GYMRPC_ENVS_TOY_TEXT_GRID_WORLD_CONFIG_H_
#define GYMRPC_ENVS_TOY_TEXT_GRID_WORLD_CONFIG_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/env_spec.h"
#include "envs/kwargs.h"

namespace gymrpc::envs {

// Left, Down, Right, Up; slip has one probability per turn of the intended direction.
inline constexpr int kGridWorldActions = 4;

// G (goal) and P (pit) end the episode.
inline bool IsGridWorldTerminalCell(char cell) { return cell == 'G' || cell == 'P'; }

struct GridWorldConfig {
  std::vector<std::string> map;  // Rows, top first.
  int start_row = 0;
  int start_col = 0;
  double step_reward = 0.0;
  double goal_reward = 0.0;
  double pit_reward = 0.0;
  double power_reward = 0.0;
  std::array<double, kGridWorldActions> slip = {1.0, 0.0, 0.0, 0.0};  // Forward, left, right, back.
};

// The declared kwargs; the reward kwargs and map default to null, meaning the preset's.
std::vector<KwargSpec> GridWorldKwargs();

// The config of parsed kwargs; InvalidArgument naming 'map' or 'slip' for a map or slip that
// breaks the rules above.
absl::StatusOr<GridWorldConfig> GridWorldConfigFromKwargs(const Kwargs& kwargs);

// EnvSpec::held_bytes of GridWorld-v0: what an environment made with `kwargs` (validated,
// defaults filled in) holds at most, its transition model included: 4.6 KB for the 3x4
// preset, 6.7 MB for a 100x100 map with four-way slip (within 1% of the resident set it adds
// to the server once its model is built).
int64_t GridWorldHeldBytes(const Struct& kwargs);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_TOY_TEXT_GRID_WORLD_CONFIG_H_
