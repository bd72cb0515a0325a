// What a call to gymrpc-server costs over the wire, as ratios against a raw TCP round trip on
// loopback measured in the same run (the machine is shared; absolute times drift, ratios much
// less). Starts the real gymrpc-server on 127.0.0.1, port 0, and prints one JSON object per
// figure on stdout (schema in bench/figure.h). Run: build/bench/wire_latency_bench, or
// scripts/bench for the whole suite (bench/README.md).
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/figure.h"
#include "bench/tcp_ping_pong.h"
#include "bench/wire_figures.h"
#include "gflags/gflags.h"
#include "tests/integration/server_process.h"

DEFINE_int32(samples, 20000, "timed calls of each figure's subject, and as many of its baseline");
DEFINE_int32(warmup, 1000, "untimed calls of the subject and of the baseline before timing");
DEFINE_int32(block, 500, "calls in a row of one side before switching to the other");
DEFINE_string(env, "CartPole-v1", "the environment the step figures step");

int main(int argc, char** argv) {
  gflags::SetUsageMessage("wire_latency_bench [--samples=N] [--warmup=N] [--block=N] [--env=ID]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  using gymrpc::bench::Figure;

  // No drain: nothing is in flight at the end, and the run should not wait a second for nothing.
  auto server = gymrpc::testing::ServerProcess::Start({"--drain_seconds=0"});
  if (!server.ok()) {
    std::cerr << "cannot start gymrpc-server: " << server.status() << "\n";
    return 1;
  }
  auto ping_pong_server = gymrpc::bench::PingPongServer::Start();
  if (!ping_pong_server.ok()) {
    std::cerr << "cannot start the ping-pong server: " << ping_pong_server.status() << "\n";
    return 1;
  }
  auto ping_pong = gymrpc::bench::PingPongClient::Connect((*ping_pong_server)->port());
  if (!ping_pong.ok()) {
    std::cerr << "cannot connect to the ping-pong server: " << ping_pong.status() << "\n";
    return 1;
  }
  const gymrpc::bench::WireBench bench{
      .server_target = (*server)->target(),
      .ping_pong = ping_pong->get(),
      .options = {.warmup = FLAGS_warmup, .samples = FLAGS_samples, .block = FLAGS_block},
  };

  // The figures, in the order they are printed.
  const std::vector<std::function<absl::StatusOr<Figure>()>> figures = {
      [&] { return gymrpc::bench::UnaryStepFigure(bench, FLAGS_env); },
  };
  for (const auto& compute : figures) {
    absl::StatusOr<Figure> figure = compute();
    if (!figure.ok()) {
      std::cerr << "wire_latency_bench: " << figure.status() << "\n";
      return 1;
    }
    std::cout << gymrpc::bench::FigureToJson(*figure) << std::endl;
  }
  // A clean stop, so that a server that fails to drain shows as an error.
  if (const int code = (*server)->Stop(); code != 0) {
    std::cerr << "gymrpc-server exited with " << code << "\n";
    return 1;
  }
  return 0;
}
