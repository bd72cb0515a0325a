// What gymrpc-server holds in memory: its RSS per live environment of every kind it offers, and
// whether making and closing environments leaks. Each figure starts its own server (the memory
// figures are ratios against that server's own RSS, measured in the same run) and prints one
// JSON object on stdout (schema in bench/figure.h). Run: build/bench/server_memory_bench, or
// scripts/bench for the whole suite (bench/README.md).
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "bench/bench_server.h"
#include "bench/memory_figures.h"
#include "bench/print_figures.h"
#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"

DEFINE_int32(envs, 1000, "environments of each kind live at once");
// A Bullet world holds about 7 MB: a thousand of each kind would take 7 GB of a shared machine,
// and the elevators' thousand half a minute each.
DEFINE_int32(bullet_envs, 100, "the same for the kinds that are Bullet worlds (--bullet_kinds)");
DEFINE_string(bullet_kinds,
              "CartPole-v1,Pendulum-v1,PendulumCart-v0,Elevator-v0,ElevatorDiscrete-v0",
              "the environments that build a Bullet world, comma-separated");
DEFINE_int32(cycles, 10000, "make/close cycles of the leak check");
DEFINE_int32(first_cycles, 1000, "cycles before the leak check's first reading");
DEFINE_string(leak_env, "CartPole-v1", "the environment the leak check makes and closes");

int main(int argc, char** argv) {
  gflags::SetUsageMessage(
      "server_memory_bench [--envs=N] [--bullet_envs=N] [--cycles=N] [--first_cycles=N]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  // Room for the largest figure's environments whatever the flags (the default --max_envs,
  // 1024, would refuse --envs=2000).
  const std::string max_envs =
      absl::StrCat("--max_envs=", std::max({FLAGS_envs, FLAGS_bullet_envs, 1}) + 1);
  const gymrpc::bench::ServerStarter start_server = [&] {
    return gymrpc::bench::StartBenchServer({max_envs});
  };

  // The kinds the server offers, from a server of their own.
  std::vector<std::string> env_ids;
  {
    auto server = start_server();
    if (!server.ok()) {
      std::cerr << "cannot start gymrpc-server: " << server.status() << "\n";
      return 1;
    }
    auto specs = gymrpc::client::ListEnvs(
        grpc::CreateChannel((*server)->target(), grpc::InsecureChannelCredentials()));
    if (!specs.ok()) {
      std::cerr << "cannot list the environments: " << specs.status() << "\n";
      return 1;
    }
    for (const auto& spec : *specs) env_ids.push_back(spec.id());
  }

  // The figures, in the order they are printed.
  const std::set<std::string> bullet_kinds = absl::StrSplit(FLAGS_bullet_kinds, ',');
  const std::string bullet_note =
      absl::StrCat("a Bullet world each: ", FLAGS_bullet_envs, ", not ", FLAGS_envs);
  std::vector<gymrpc::bench::FigureFunction> figures;
  for (const std::string& id : env_ids) {
    const bool bullet = bullet_kinds.contains(id) && FLAGS_bullet_envs != FLAGS_envs;
    figures.push_back([&, id, bullet] {
      return gymrpc::bench::LiveEnvMemoryFigure(
          start_server, id, bullet ? FLAGS_bullet_envs : FLAGS_envs, bullet ? bullet_note : "");
    });
  }
  figures.push_back([&] {
    return gymrpc::bench::MakeCloseLeakFigure(start_server, FLAGS_leak_env, FLAGS_first_cycles,
                                              FLAGS_cycles);
  });
  return gymrpc::bench::PrintFigures("server_memory_bench", figures);
}
