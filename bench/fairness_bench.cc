// Whether one client's expensive calls slow another client's cheap ones (bench/README.md,
// "fairness_bench"): starts gymrpc-server on its default flags on 127.0.0.1, port 0, and prints
// the noisy_neighbour figure as one JSON line (bench/figure.h). Run:
// build/bench/fairness_bench, or scripts/bench for the whole suite.
#include <iostream>

#include "bench/bench_server.h"
#include "bench/noisy_neighbour_figure.h"
#include "bench/print_figures.h"
#include "gflags/gflags.h"

DEFINE_int32(samples, 10000, "timed steps with the neighbour running, and as many without");
DEFINE_int32(warmup, 500, "untimed steps of each side before timing");
DEFINE_int32(block, 500, "steps in a row of one side before switching to the other");

int main(int argc, char** argv) {
  gflags::SetUsageMessage("fairness_bench [--samples=N] [--warmup=N] [--block=N]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  auto server = gymrpc::bench::StartBenchServer();
  if (!server.ok()) {
    std::cerr << "cannot start gymrpc-server: " << server.status() << "\n";
    return 1;
  }
  const gymrpc::bench::InterleaveOptions options{
      .warmup = FLAGS_warmup, .samples = FLAGS_samples, .block = FLAGS_block};
  const int failed = gymrpc::bench::PrintFigures(
      "fairness_bench",
      {[&] { return gymrpc::bench::NoisyNeighbourFigure((*server)->target(), options); }});
  if (failed) return failed;
  if (absl::Status stopped = gymrpc::bench::StopBenchServer(**server); !stopped.ok()) {
    std::cerr << stopped << "\n";
    return 1;
  }
  return 0;
}
