// GridWorld-v0: one configurable grid world for the classic teaching grids: the 3x4 world, a 4x4
// Q-learning world and a robot among mines.
//
// ## Description
// An agent walks on a rectangular grid of cells towards a goal, avoiding pits (mines) and walls
// and picking up power (battery) cells on the way. The grid is a list of strings, one per row,
// top row first, one character per cell:
//   S start (exactly one)   G goal (terminal)   P pit / mine (terminal)
//   B power / battery       # wall              . empty
// Four presets: "3x4", the 4x3 world of Russell and Norvig's *Artificial Intelligence: A Modern
// Approach*, whose value table with gamma 0.9 and no slip is V = 0.81 0.9 1 / 0.73 _ 0.9 /
// 0.66 0.73 0.81 0.73, as in the lecture slides *Embedded AI – DRL for intelligent robotics*;
// "3x4-pit10", the same with a -10 pit; "4x4", a Q-learning example; and "robot", a robot among
// mines that may recharge on power cells:
//   "3x4"         "4x4"      "robot" (5x5)
//   ...G          S...       S.P..
//   .#.P          ....       .B..P
//   S...          ....       .P.B.
//                 ...G       ...P.
//                            P...G
// The robot pays -1 a step, -100 a mine, +1 a power cell and gets +100 at the goal; its five
// mines and two power cells are placed so that collecting power is worth a detour: the best
// path (Down, Right, Right, Down, Right, Right, Down, Down) takes both power cells and returns 97
// in 8 steps, against 93 for the best path that skips them.
//
// A move may slip: with probabilities slip = [forward, left, right, back] the agent moves in the
// intended direction, 90 degrees to its left, 90 degrees to its right, or backwards (left and
// right as seen by an agent heading in the intended direction). A move into a wall or off the
// grid leaves the agent where it is.
//
// ## Action Space
// Discrete(4), in the order of Gymnasium's FrozenLake: 0 Left, 1 Down, 2 Right, 3 Up.
//
// ## Observation Space
// Discrete(rows * cols): the agent's cell as row * cols + col, row 0 at the top. Wall cells are
// states that are never occupied (in the transition model they are zero-reward self-loops).
//
// ## Rewards
// A reward is given for the cell a move ends on, when it is entered from another cell:
// goal_reward for G, pit_reward for P, power_reward for B, step_reward (the living penalty) for
// . and S. A move that bumps into a wall or the border earns step_reward. Power is not used up:
// the state is just the cell, so entering a B cell pays power_reward every time (with a
// power_reward larger than -step_reward an agent may learn to pace in and out of it).
//
// ## Starting State
// The S cell. Reset draws nothing from the generator; each Step draws one Uniform() and picks
// the outcome as Gymnasium's categorical_sample does.
//
// ## Episode End
// Termination: entering a G or P cell. In the transition model, G and P cells are absorbing:
// every action is a self-loop with reward 0 and terminated true, as in FrozenLake.
// Truncation: 100 steps (the registered TimeLimit).
// Info: {"prob": p}, the probability of the outcome that happened (1 on reset).
//
// ## Arguments
// Defaults by preset (3x4 / 3x4-pit10 / 4x4 / robot); a reward kwarg left out (null) takes its
// preset's value, also for a custom map.
// | kwarg        | type           | default                                              |
// |--------------|----------------|------------------------------------------------------|
// | preset       | string         | "3x4"                                                |
// | map          | list of string | the preset's map; replaces it when given             |
// | step_reward  | double         | 0 / 0 / -1 / -1                                      |
// | goal_reward  | double         | 1 / 1 / 10 / 100                                     |
// | pit_reward   | double         | -1 / -10 / -10 / -100                                |
// | power_reward | double         | 0 / 0 / 0 / 1                                        |
// | slip         | list of double | [1, 0, 0, 0]; noisy 4x3 world: [0.8, 0.1, 0.1, 0]    |
// A custom map has equal-length rows of at most 100 cells, at most 100 rows, only the
// characters above, exactly one S, and a G or P cell reachable from S. slip has four values
// >= 0 that sum to 1 (within 1e-9). Reset takes no options. Render mode: "ansi" (the grid,
// the agent's cell highlighted in red, then a line with the last action as "  (Left)", empty
// before the first step).
//
// ## Version History
// v0: initial version.
#ifndef GYMRPC_ENVS_TOY_TEXT_GRID_WORLD_H_
#define GYMRPC_ENVS_TOY_TEXT_GRID_WORLD_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "envs/env.h"
#include "envs/kwargs.h"
#include "envs/registry.h"

namespace gymrpc::envs {

// The registry entry of GridWorld-v0: kwargs, max_episode_steps 100, render mode "ansi".
EnvSpec GridWorldSpec();

// Builds GridWorld-v0 from kwargs parsed against GridWorldSpec().kwargs; InvalidArgument naming
// the kwarg for a bad map or slip.
absl::StatusOr<std::unique_ptr<Env>> MakeGridWorld(const Kwargs& kwargs);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_TOY_TEXT_GRID_WORLD_H_
