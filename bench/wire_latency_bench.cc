// What a call to gymrpc-server costs over the wire, as ratios against a raw TCP round trip on
// loopback measured in the same run (the machine is shared; absolute times drift, ratios much
// less), what a bare gRPC echo costs, gRPC's floor, what a step costs over the server's Unix-domain
// socket (--listen=unix:PATH, against the raw TCP and Unix round trips), where a vector step's time
// goes (vector_step_account.h), and what the server's Prometheus metrics cost a step
// (metrics_figures.h). Starts the real gymrpc-server and the echo server
// (bench/grpc_echo_server_main.cc) on 127.0.0.1, port 0, each a process of its own, and prints one
// JSON object per figure on stdout (schema in bench/figure.h). Run: build/bench/wire_latency_bench,
// or scripts/bench for the whole suite (bench/README.md).
#include <stdlib.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "bench/bench_server.h"
#include "bench/echo_figures.h"
#include "bench/echo_server_process.h"
#include "bench/metrics_figures.h"
#include "bench/print_figures.h"
#include "bench/tcp_ping_pong.h"
#include "bench/vector_step_account.h"
#include "bench/wire_figures.h"
#include "gflags/gflags.h"

DEFINE_int32(samples, 20000, "timed calls of each figure's subject, and as many of its baseline");
DEFINE_int32(warmup, 1000, "untimed calls of the subject and of the baseline before timing");
DEFINE_int32(block, 500, "calls in a row of one side before switching to the other");
DEFINE_string(env, "CartPole-v1", "the environment the step figures step");
DEFINE_string(vector_envs, "CartPole-v1,Taxi-v3", "the environments of the vector_step figures");
DEFINE_string(vector_sizes, "1,16,64,256", "the copies per vector_step figure");
// Fewer than the single-step figures: a step of 256 copies takes a millisecond.
DEFINE_int32(vector_samples, 2000, "timed vector steps of each vector_step figure");
DEFINE_int32(vector_warmup, 100, "untimed vector steps (and baselines) before timing");
DEFINE_int32(vector_block, 100, "vector steps in a row before switching to the baseline");
DEFINE_string(account_sizes, "16,256",
              "the copies of the vector_step_part figures (of --vector_envs): where a vector "
              "step's time goes; empty: none");
DEFINE_int32(metrics_vector_copies, 16,
             "the copies of the vector_step_metrics_on_vs_off figure (of --env); 0: no figure");

namespace {

// The counts of a comma-separated `flag`, each at least 1; nullopt, said on stderr, otherwise.
std::optional<std::vector<int>> PositiveCounts(const char* flag, const std::string& text) {
  std::vector<int> counts;
  for (const absl::string_view entry : absl::StrSplit(text, ',', absl::SkipEmpty())) {
    int count = 0;
    if (!absl::SimpleAtoi(entry, &count) || count < 1) {
      std::cerr << flag << ": not a positive count: " << entry << "\n";
      return std::nullopt;
    }
    counts.push_back(count);
  }
  return counts;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage(
      "wire_latency_bench [--samples=N] [--warmup=N] [--block=N] [--env=ID] "
      "[--vector_envs=ID,...] [--vector_sizes=N,...] [--vector_samples=N]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  // The Unix sockets' directory, removed at the end.
  char socket_dir_template[] = "/tmp/gymrpc-wire-bench.XXXXXX";
  if (mkdtemp(socket_dir_template) == nullptr) {
    std::cerr << "cannot make a directory for the Unix sockets\n";
    return 1;
  }
  const std::filesystem::path socket_dir = socket_dir_template;
  struct RemoveDir {
    std::filesystem::path dir;
    ~RemoveDir() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } remove_socket_dir{socket_dir};
  const std::string unix_target = "unix:" + (socket_dir / "gymrpc.sock").string();
  auto server = gymrpc::bench::StartBenchServer({"--listen=" + unix_target});
  if (!server.ok()) {
    std::cerr << "cannot start gymrpc-server: " << server.status() << "\n";
    return 1;
  }
  // The same server counting for Prometheus, for the metrics figures.
  auto metrics_server = gymrpc::bench::StartBenchServer({"--metrics_address=127.0.0.1:0"});
  if (!metrics_server.ok()) {
    std::cerr << "cannot start gymrpc-server with --metrics_address: " << metrics_server.status()
              << "\n";
    return 1;
  }
  auto echo_server = gymrpc::bench::EchoServerProcess::Start();
  if (!echo_server.ok()) {
    std::cerr << "cannot start the gRPC echo server: " << echo_server.status() << "\n";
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
  const std::string unix_ping_pong_path = (socket_dir / "ping-pong.sock").string();
  auto unix_ping_pong_server = gymrpc::bench::PingPongServer::StartUnix(unix_ping_pong_path);
  if (!unix_ping_pong_server.ok()) {
    std::cerr << "cannot start the Unix ping-pong server: " << unix_ping_pong_server.status()
              << "\n";
    return 1;
  }
  auto unix_ping_pong = gymrpc::bench::PingPongClient::ConnectUnix(unix_ping_pong_path);
  if (!unix_ping_pong.ok()) {
    std::cerr << "cannot connect to the Unix ping-pong server: " << unix_ping_pong.status() << "\n";
    return 1;
  }
  const gymrpc::bench::WireBench bench{
      .server_target = (*server)->target(),
      .ping_pong = ping_pong->get(),
      .unix_server_target = unix_target,
      .unix_ping_pong = unix_ping_pong->get(),
      .echo_target = (*echo_server)->target(),
      .options = {.warmup = FLAGS_warmup, .samples = FLAGS_samples, .block = FLAGS_block},
  };

  // The figures, in the order they are printed.
  std::vector<gymrpc::bench::FigureFunction> figures = {
      [&] { return gymrpc::bench::UnaryStepFigure(bench, FLAGS_env); },
      [&] { return gymrpc::bench::StreamingStepFigure(bench, FLAGS_env); },
      [&] { return gymrpc::bench::StreamingVsUnaryStepFigure(bench, FLAGS_env); },
      [&] { return gymrpc::bench::UnixStreamingStepFigure(bench, FLAGS_env); },
      [&] { return gymrpc::bench::UnixStreamingStepVsUnixRoundTripFigure(bench, FLAGS_env); },
      [&] { return gymrpc::bench::UnixVsTcpStreamingStepFigure(bench, FLAGS_env); },
      [&] { return gymrpc::bench::GrpcEchoUnaryFigure(bench, FLAGS_env); },
      [&] { return gymrpc::bench::GrpcEchoStreamFigure(bench, FLAGS_env); },
      [&] { return gymrpc::bench::StreamingStepVsGrpcEchoFigure(bench, FLAGS_env); },
  };
  const gymrpc::bench::MetricsBench metrics_bench{
      .metrics_on_target = (*metrics_server)->target(),
      .metrics_off_target = (*server)->target(),
      .options = bench.options,
  };
  figures.push_back(
      [&] { return gymrpc::bench::StreamingStepMetricsFigure(metrics_bench, FLAGS_env); });
  const gymrpc::bench::InterleaveOptions vector_options{
      .warmup = FLAGS_vector_warmup, .samples = FLAGS_vector_samples, .block = FLAGS_vector_block};
  if (FLAGS_metrics_vector_copies > 0) {
    figures.push_back([&] {
      return gymrpc::bench::VectorStepMetricsFigure(metrics_bench, FLAGS_env,
                                                    FLAGS_metrics_vector_copies, vector_options);
    });
  }
  const std::vector<std::string> vector_envs =
      absl::StrSplit(FLAGS_vector_envs, ',', absl::SkipEmpty());
  const std::optional<std::vector<int>> vector_sizes =
      PositiveCounts("--vector_sizes", FLAGS_vector_sizes);
  const std::optional<std::vector<int>> account_sizes =
      PositiveCounts("--account_sizes", FLAGS_account_sizes);
  if (!vector_sizes || !account_sizes) return 1;
  for (const std::string& env_id : vector_envs) {
    for (const int num_envs : *vector_sizes) {
      figures.push_back([&bench, &vector_options, env_id, num_envs] {
        return gymrpc::bench::VectorStepFigure(bench, env_id, num_envs, vector_options);
      });
    }
  }
  for (const std::string& env_id : vector_envs) {
    for (const int num_envs : *account_sizes) {
      for (gymrpc::bench::FigureFunction& part :
           gymrpc::bench::VectorStepAccountFigures(bench, env_id, num_envs, vector_options)) {
        figures.push_back(std::move(part));
      }
    }
  }
  const int failed = gymrpc::bench::PrintFigures("wire_latency_bench", figures);
  if (failed) return failed;
  for (const absl::Status& stopped :
       {gymrpc::bench::StopBenchServer(**server), gymrpc::bench::StopBenchServer(**metrics_server),
        (*echo_server)->Stop()}) {
    if (!stopped.ok()) {
      std::cerr << stopped << "\n";
      return 1;
    }
  }
  return 0;
}
