// The built-in PID controller's return, the baseline that *Reinforcement Learning for Control of
// Mechatronic Systems* (master's thesis, Università Politecnica delle Marche, with Siemens Digital
// Industries Software), section 3.1.3, compares its agents against (the "PID only" case): make an
// environment with mode=pid, play one episode per seed (the action is ignored in that mode, so any
// valid action will do) and print each return and the mean. Start a server first (scripts/run),
// then:
//   build/examples/pid_baseline [--env=PendulumCart-v0] [--seeds=10]
#include <iostream>
#include <vector>

#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"

DEFINE_string(target, "127.0.0.1:50051", "the gymrpc-server to use");
DEFINE_string(env, "PendulumCart-v0", "an environment with a `mode` kwarg that accepts pid");
DEFINE_int32(seeds, 10, "episodes to play, with seeds 0, 1, ...");

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  auto env = gymrpc::client::RemoteEnv::Make(FLAGS_target, FLAGS_env, {{"mode", "pid"}});
  if (!env.ok()) {
    std::cerr << "cannot make " << FLAGS_env << " on " << FLAGS_target << ": " << env.status()
              << "\n";
    return 1;
  }
  // Zero force / torque: inside every Box action space the PID modes use.
  const std::vector<int64_t>& shape = (*env)->action_space().shape();
  const gymrpc::Tensor idle(gymrpc::DType::kFloat32, shape,
                            std::vector<float>(gymrpc::NumElements(shape), 0.0f));
  double total = 0.0;
  for (int seed = 0; seed < FLAGS_seeds; ++seed) {
    if (auto reset = (*env)->Reset(seed); !reset.ok()) {
      std::cerr << "reset failed: " << reset.status() << "\n";
      return 1;
    }
    double episode_return = 0.0;
    int steps = 0;
    for (bool done = false; !done; ++steps) {
      auto step = (*env)->Step(idle);
      if (!step.ok()) {
        std::cerr << "step failed: " << step.status() << "\n";
        return 1;
      }
      episode_return += step->reward;
      done = step->terminated || step->truncated;
    }
    std::cout << "seed " << seed << ": return " << episode_return << " in " << steps << " steps\n";
    total += episode_return;
  }
  std::cout << FLAGS_env << " mode=pid: mean return " << total / FLAGS_seeds << " over "
            << FLAGS_seeds << " seeds\n";
  return 0;
}
