// What a call to gymrpc-server costs over the wire, as ratios against a raw TCP round trip on
// loopback measured in the same run (the machine is shared; absolute times drift, ratios much
// less). Starts the real gymrpc-server on 127.0.0.1, port 0, and prints one JSON object per
// figure on stdout (schema in bench/figure.h). Run: build/bench/wire_latency_bench, or
// scripts/bench for the whole suite (bench/README.md).
#include <iostream>
#include <memory>
#include <string>

#include "bench/bench_server.h"
#include "bench/print_figures.h"
#include "bench/tcp_ping_pong.h"
#include "bench/wire_figures.h"
#include "gflags/gflags.h"

DEFINE_int32(samples, 20000, "timed calls of each figure's subject, and as many of its baseline");
DEFINE_int32(warmup, 1000, "untimed calls of the subject and of the baseline before timing");
DEFINE_int32(block, 500, "calls in a row of one side before switching to the other");
DEFINE_string(env, "CartPole-v1", "the environment the step figures step");

int main(int argc, char** argv) {
  gflags::SetUsageMessage("wire_latency_bench [--samples=N] [--warmup=N] [--block=N] [--env=ID]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  auto server = gymrpc::bench::StartBenchServer();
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
  const int failed = gymrpc::bench::PrintFigures(
      "wire_latency_bench",
      {
          [&] { return gymrpc::bench::UnaryStepFigure(bench, FLAGS_env); },
          [&] { return gymrpc::bench::StreamingStepFigure(bench, FLAGS_env); },
          [&] { return gymrpc::bench::StreamingVsUnaryStepFigure(bench, FLAGS_env); },
      });
  if (failed) return failed;
  if (const absl::Status stopped = gymrpc::bench::StopBenchServer(**server); !stopped.ok()) {
    std::cerr << stopped << "\n";
    return 1;
  }
  return 0;
}
