// How fast an agent trains over the wire, as a ratio against the same training with the
// environment in-process, measured in the same run. Starts the real gymrpc-server on
// 127.0.0.1, port 0, and prints one JSON object per figure on stdout (schema in
// bench/figure.h). Run: build/bench/training_throughput_bench, or scripts/bench for the whole
// suite (bench/README.md).
#include <functional>
#include <iostream>
#include <memory>
#include <vector>

#include "bench/bench_server.h"
#include "bench/print_figures.h"
#include "bench/training_figures.h"
#include "gflags/gflags.h"

DEFINE_int64(steps, 10000, "the step budget of each training run");
DEFINE_int32(runs, 3, "timed training runs of each side, interleaved");
DEFINE_string(env, "CartPole-v1", "the environment trained on");
DEFINE_int32(num_envs, 16, "copies of the vector-environment figure (0: leave it out)");

int main(int argc, char** argv) {
  gflags::SetUsageMessage(
      "training_throughput_bench [--steps=N] [--runs=N] [--env=ID] [--num_envs=N]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  auto server = gymrpc::bench::StartBenchServer();
  if (!server.ok()) {
    std::cerr << "cannot start gymrpc-server: " << server.status() << "\n";
    return 1;
  }
  const gymrpc::bench::TrainingBench bench{
      .server_target = (*server)->target(), .steps = FLAGS_steps, .runs = FLAGS_runs};
  gymrpc::bench::TrainingBench vector_bench = bench;
  vector_bench.num_envs = FLAGS_num_envs;
  std::vector<std::function<absl::StatusOr<gymrpc::bench::Figure>()>> figures = {
      [&] { return gymrpc::bench::DqnTrainingThroughputFigure(bench, FLAGS_env); }};
  if (FLAGS_num_envs > 0) {
    figures.push_back(
        [&] { return gymrpc::bench::DqnTrainingThroughputFigure(vector_bench, FLAGS_env); });
  }
  const int failed = gymrpc::bench::PrintFigures("training_throughput_bench", figures);
  if (failed) return failed;
  if (const absl::Status stopped = gymrpc::bench::StopBenchServer(**server); !stopped.ok()) {
    std::cerr << stopped << "\n";
    return 1;
  }
  return 0;
}
