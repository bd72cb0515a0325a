// The anchors training_speed_bench holds gymrpc's trainings against, run in the same bench on the
// same machine: RLtools' TD3 on Pendulum-v1 (C++, in-process, OpenBLAS on one thread) and
// Stable-Baselines3's DQN on CartPole-v1 (Python, in-process, Torch on one thread), through the
// scripts of an anchors folder (a checkout keeps one at <repo>/../shared/anchors, which
// scripts/bench passes; a user's clone has none, and the bench then says "anchor not measured").
// Each run is a child process; its stdout is one JSON line, which this reads.
#ifndef GYMRPC_BENCH_ANCHOR_RUNS_H_
#define GYMRPC_BENCH_ANCHOR_RUNS_H_

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/statusor.h"

namespace gymrpc::bench {

// What one seed of an anchor gave.
struct AnchorRun {
  // Whether it reached the result: a final mean return of at least -200 for TD3, a greedy
  // evaluation of 475 within the step budget for DQN.
  bool reached = false;
  // TD3: the wall time of its 20,000 steps (its 21 in-process evaluations of 10 episodes
  // included, about 1% of it). DQN: the training time to 475 without the evaluations, or of the
  // whole budget when it did not get there.
  double seconds = 0;
  // TD3: the final mean return; DQN: the steps to 475 (the budget when it did not get there).
  double result = 0;
};

class Anchors {
 public:
  // `folder`: the anchors folder, empty for none; `python`: the interpreter that has Torch and
  // pandas (Debian's).
  Anchors(std::string folder, std::string python);

  // Whether the folder has both anchors' scripts; otherwise why not, for the report.
  bool available() const { return missing_.empty(); }
  const std::string& missing() const { return missing_; }

  // RLtools 9acdf5c8's own TD3 example (64-64 networks, 20,000 steps), seeded; its script builds
  // it once, into $RLTOOLS_BUILD_DIR, before it starts the clock.
  absl::StatusOr<AnchorRun> RltoolsTd3Pendulum(int seed) const;
  // Stable-Baselines3 2.7.1's DQN with rl-zoo's settings for up to `max_steps` steps, seeded.
  absl::StatusOr<AnchorRun> Sb3DqnCartPole(int seed, int64_t max_steps) const;

  static constexpr char kRltoolsName[] = "RLtools 9acdf5c8 TD3, C++ in-process, OpenBLAS 1 thread";
  static constexpr char kSb3Name[] =
      "Stable-Baselines3 2.7.1 DQN (rl-zoo settings), Python in-process, Torch 1 thread";

 private:
  std::string folder_;
  std::string python_;
  std::string missing_;
};

// The number after "key": in a JSON line; nullopt when it is absent or null.
std::optional<double> JsonNumber(const std::string& line, const std::string& key);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_ANCHOR_RUNS_H_
