// The figures of training_throughput_bench: how fast an agent trains over the wire, against the
// same training with the environment in-process (no server, no network) in the same run.
#ifndef GYMRPC_BENCH_TRAINING_FIGURES_H_
#define GYMRPC_BENCH_TRAINING_FIGURES_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "bench/figure.h"

namespace gymrpc::bench {

struct TrainingBench {
  // The gymrpc-server the wire side trains against, "127.0.0.1:PORT".
  std::string server_target;
  // The step budget of each training run.
  int64_t steps = 10000;
  // Timed runs of each side, interleaved (wire, in-process, in-process, wire, ...).
  int runs = 3;
  // > 0: the wire side trains on a vector environment of this many copies (TrainVector,
  // SAME_STEP autoreset), one VectorStep carrying a step of each.
  int num_envs = 0;
};

// DQN with the settings of tests/integration/learning_test.cc's CartPole test, seed 0, trained
// by train::Train for `bench.steps` steps with no evaluation during training and a final
// evaluation of one episode, each run with a fresh agent made untimed. Over the wire through
// RemoteEnv (unary calls) against in-process. In env-steps per second (the final evaluation's
// steps included): p50 at the median run's time per step, p99 at the 99th-percentile (slow)
// one. With bench.num_envs the wire side collects from that many copies at once. Target: ratio
// at least 0.8.
absl::StatusOr<Figure> DqnTrainingThroughputFigure(const TrainingBench& bench,
                                                   const std::string& env_id);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_TRAINING_FIGURES_H_
