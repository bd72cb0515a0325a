// Value iteration on GridWorld-v0: plan on the model the server publishes, then act on the server.
// A planner needs no episodes: GetTransitionModel() sends Gymnasium's env.unwrapped.P once, and
// the values and the greedy policy follow from it alone. Start a server first (scripts/run), then:
//   build/examples/value_iteration_grid_world [--target=127.0.0.1:50051] [--preset=3x4] [--slip]
//       [--discount=0.9] [--seed=0]
#include <iomanip>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"
#include "rl/agents/planning.h"

DEFINE_string(target, "127.0.0.1:50051", "the gymrpc-server to use");
DEFINE_string(preset, "3x4", "the GridWorld-v0 preset: 3x4, 3x4-pit10, 4x4 or robot");
DEFINE_bool(slip, false, "moves slip: 0.8 as intended, 0.1 to either side (the noisy world)");
DEFINE_double(discount, 0.9, "the discount of future rewards, in [0, 1]");
DEFINE_uint64(seed, 0, "seeds the greedy episode (only slips draw from it)");

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  gymrpc::Struct kwargs = {{"preset", FLAGS_preset}};
  if (FLAGS_slip) kwargs["slip"] = gymrpc::List{0.8, 0.1, 0.1, 0.0};
  // "ansi" rendering, because the model only numbers the states: the frame shows the grid.
  auto env = gymrpc::client::RemoteEnv::Make(FLAGS_target, "GridWorld-v0", kwargs,
                                             {.render_mode = "ansi"});
  if (!env.ok()) {
    std::cerr << "cannot make GridWorld-v0 on " << FLAGS_target << ": " << env.status() << "\n";
    return 1;
  }
  auto model = (*env)->GetTransitionModel();
  auto plan = model.ok() ? gymrpc::agents::ValueIteration(*model, {.discount = FLAGS_discount})
                         : model.status();
  auto reset = (*env)->Reset(FLAGS_seed);
  auto frame = reset.ok() ? (*env)->Render() : reset.status();
  if (!plan.ok() || !frame.ok()) {
    std::cerr << (plan.ok() ? frame.status() : plan.status()) << "\n";
    return 1;
  }

  // State s is the cell (s / cols, s % cols), row 0 at the top. Without the colour codes that
  // highlight the agent, the frame is the map: # wall, G goal, P pit (both terminal).
  const std::string text =
      std::regex_replace(std::get<std::string>(*frame), std::regex("\x1b\\[[0-9;]*m"), "");
  const std::vector<std::string> map = absl::StrSplit(text, '\n', absl::SkipEmpty());
  const auto cols = static_cast<int64_t>(map.front().size());
  const auto cell = [&](int64_t s) { return map[s / cols][s % cols]; };
  // Walls are never occupied and terminal cells end the episode on entry, so their values (0)
  // mean nothing: show what they are instead.
  const auto special = [&](int64_t s) {
    return cell(s) == '#' || cell(s) == 'G' || cell(s) == 'P';
  };

  std::cout << "GridWorld-v0 " << FLAGS_preset << (FLAGS_slip ? " with slip" : "")
            << ": value iteration converged in " << plan->iterations << " sweeps\nvalues (discount "
            << FLAGS_discount << "):\n"
            << std::fixed << std::setprecision(2);
  for (int64_t s = 0; s < model->num_states(); ++s) {
    std::cout << std::setw(7);
    if (special(s)) {
      std::cout << cell(s);
    } else {
      std::cout << plan->values[s];
    }
    if (s % cols == cols - 1) std::cout << "\n";
  }
  std::cout << "greedy policy:\n";
  for (int64_t s = 0; s < model->num_states(); ++s) {
    // Actions 0-3 are Left, Down, Right, Up (FrozenLake's order).
    std::cout << std::setw(3) << (special(s) ? cell(s) : "<v>^"[plan->policy[s]]);
    if (s % cols == cols - 1) std::cout << "\n";
  }
  std::cout << std::defaultfloat;

  // The plan, played for real: on the server, from the reset above.
  int64_t state = reset->observation.AsInt64(0);
  double episode_return = 0.0;
  int steps = 0;
  for (bool done = false; !done; ++steps) {
    auto step = (*env)->Step(plan->policy[state]);
    if (!step.ok()) {
      std::cerr << "step failed: " << step.status() << "\n";
      return 1;
    }
    episode_return += step->reward;
    state = step->observation.AsInt64(0);
    done = step->terminated || step->truncated;
  }
  std::cout << "greedy episode (seed " << FLAGS_seed << "): return " << episode_return << " in "
            << steps << " steps\n";
  return 0;
}
